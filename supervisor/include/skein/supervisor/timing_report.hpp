// The supervisor's timing report of a distributed run (summary.json "timing"), without DDS.
//
// Every AgentState sample carries the timing of the tick whose command it holds: the age
// (publish → use) of every peer state and of the agent's own radar tracks used, how many of
// those states were older than the tick, how late the tick began (real time) and whether its
// deadline was missed. The report gives p50/p99/max over all of them, per agent and overall,
// plus the run's pace: launch → first tick, wall time and ticks per second.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "skein/guidance/types.hpp"
#include "skein/membership/peer_state.hpp"

namespace skein::supervisor {

struct TimingSetup {
  std::string mode = "lockstep";  // "lockstep" | "realtime"
  double dt_s = 0.01;
  double speedup = 1.0;
  std::int64_t launched_at_ns = 0;  // 0: unknown (no launch → first tick)
};

// p50, p99, max (nearest rank) of values; {0,0,0} when empty.
struct Percentiles {
  double p50 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};
Percentiles percentiles(std::vector<double> values);

// A distribution of whole microseconds kept as a count per distinct value, so that a long or
// large run holds as many entries as there are distinct ages, not one per sample: a state age
// per peer and tick grows as N² × ticks (64 agents at 20 Hz for 10 minutes: 48 million). The
// percentiles are those of percentiles() over the same values in milliseconds, exactly. Values
// are appended to a batch, and a batch as long as the counts (at least kMinBatch) is sorted and
// merged into them: a std::map of the counts made the supervisor of 16 agents spend a fifth
// more CPU, a tree walk and often a node per value.
class MicrosCounts {
 public:
  void add(std::int64_t us);
  void merge(const MicrosCounts& other);
  Percentiles percentiles() const;  // in ms
  std::size_t count() const { return count_; }
  std::size_t distinct() const;

 private:
  static constexpr std::size_t kMinBatch = 1024;
  using Counts = std::vector<std::pair<std::int64_t, std::size_t>>;  // by value, ascending
  // Sorts the batch into the counts.
  void flush() const;
  static void merge_into(Counts& into, const Counts& from);
  mutable Counts counts_;
  mutable std::vector<std::int64_t> batch_;
  std::size_t count_ = 0;
};

class TimingReport {
 public:
  explicit TimingReport(TimingSetup setup) : setup_(std::move(setup)) {}

  // The timing a sample carries (tick ≥ 1 describes tick − 1). Each (agent, tick) counts once;
  // repeats are ignored.
  void add(const membership::PeerState& p);
  void count_group_decision() { ++group_decisions_; }

  nlohmann::json report() const;

 private:
  struct PerAgent {
    MicrosCounts state_age;
    MicrosCounts track_age;
    MicrosCounts lateness;
    std::size_t ticks = 0;
    std::size_t stale = 0;
    std::size_t missed = 0;
    std::uint32_t mismatches = 0;
    std::vector<bool> seen;  // by tick
  };
  TimingSetup setup_;
  std::map<guidance::AgentId, PerAgent> agents_;
  std::map<guidance::AgentId, std::int64_t> first_step_ns_;  // publish of sample 1
  std::int64_t last_publish_ns_ = 0;
  std::uint64_t last_tick_ = 0;
  std::size_t group_decisions_ = 0;
};

}  // namespace skein::supervisor
