// The exit codes of every skein command and process, in one place (docs/distributed.md lists
// them for users).
#pragma once

namespace skein::app {

enum ExitCode : int {
  kExitOk = 0,           // success, no violation
  kExitInternal = 1,     // a failure: a stall, a peer that never came, a write that failed
  kExitBadInput = 2,     // bad usage or bad input; nothing was written
  kExitViolation = 3,    // the flight had a violation (closer than R_p; Monte-Carlo envelope)
  kExitDifferent = 4,    // compare found differences
  kExitLeftBehind = 5,   // an agent declared lost that asked to rejoin and got no answer
  kExitSignalBase = 128  // + N: stopped by signal N (130: Ctrl-C; the run folder is written)
};

}  // namespace skein::app
