// The fuzz targets' bodies, as plain functions: the libFuzzer executables of the fuzz preset call
// them from LLVMFuzzerTestOneInput (fuzz/main_*.cpp), and the unit test
// tests/unit/fuzz/regression_test.cpp feeds every input under tests/fuzz_regressions/<target>/
// through the same function in the ordinary (gcc, no libFuzzer) build.
//
// Each returns 0 when the input was handled correctly: refused with the documented error, or
// accepted and consistent. A broken invariant (an exception of an undocumented type, a scenario
// that does not survive its canonical form, a value past its documented bound) aborts with a
// message on stderr, which libFuzzer records as a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace skein::fuzz {

// A scenario file: YAML text; the lines after a line "#%set" are --set overrides, one a line.
int scenario_loader_one(const std::uint8_t* data, std::size_t size);
// --set and fault-plan text: each line "set KEY=VALUE" is applied to a small built-in scenario,
// each line "fault TEXT" is parsed as a fault plan item (and the whole plan checked).
int set_and_faults_one(const std::uint8_t* data, std::size_t size);
// A journal file (transport/src/journal.cpp) read back with read_journal.
int journal_one(const std::uint8_t* data, std::size_t size);
// Records [type byte][u16 length, little-endian][CDR payload of that length]: each decoded as
// AgentState, RadarTrack, GroupDecision or Event (type byte % 4; bit 2 set: the version and the
// scenario hash are replaced by ours, so the gate's deeper checks are reached) and given to one
// transport::ReceiveGate, then released.
int wire_gate_one(const std::uint8_t* data, std::size_t size);

using TargetFunction = int (*)(const std::uint8_t*, std::size_t);
struct Target {
  std::string_view name;  // the folder name under tests/fuzz_regressions/ and fuzz/corpus/
  TargetFunction one;
};
// Every target, in a fixed order.
const std::vector<Target>& targets();

}  // namespace skein::fuzz
