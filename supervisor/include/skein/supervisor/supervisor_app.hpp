// `skein supervisor --scenario FILE --out DIR …`: reads every agent's states and group events,
// prints live status, flags violations as they happen, and writes the same run folder as
// `skein sim` (RecordAssembler + sim::write_run_folder). It can be killed and restarted with
// --resume: see SupervisorOptions::resume.
#pragma once

#include <cstdint>
#include <string>

#include "skein/app/options.hpp"

namespace skein::supervisor {

struct SupervisorOptions {
  app::CommonOptions common;
  std::string out;     // run folder
  bool force = false;  // replace an existing run folder
  bool plots = true;
  bool quiet = false;  // no live status
  std::int64_t launched_at_ns =
      0;  // when the launcher started the run (CLOCK_REALTIME; 0: unknown)
  // Carry on from the journal (journal_path(out)) of a supervisor that was killed: the ticks
  // flown while none ran are named in the run folder (summary.json "missing", a supervisor_gap
  // event), everything else is complete.
  bool resume = false;
};

// Every sample the supervisor logs goes first to this journal beside the run folder ("DIR" →
// "DIR.journal"); it is removed once the run folder is written.
std::string journal_path(const std::string& out);

// Checks before any work that a supervisor may write the run folder `out` and its journal
// (sim::prepare_output_folder(), and the journal rules of --resume and --force); creates the
// missing parent folders. Throws sim::OutputError naming the path. skein run calls it before it
// starts a process.
void prepare_output(const std::string& out, bool force, bool resume,
                    const std::string& scenario_path);

// 0 ok, 3 a violation was logged, 2 bad input, 1 failure (the record is incomplete, and its
// folder says why), 128 + the signal when stopped by SIGINT or SIGTERM (the folder is written
// with what was logged, marked incomplete).
int run_supervisor(const SupervisorOptions& o);

}  // namespace skein::supervisor
