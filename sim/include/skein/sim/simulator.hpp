// The single-process reference simulator: flies a scenario with the guidance core, the radar
// model and the vehicle model, in the same order of computation as the distributed lockstep
// mode (tick k uses the states of tick k and the radar tracks computed from them).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "skein/guidance/sensing.hpp"
#include "skein/guidance/swarm_guidance.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/sim/run_record.hpp"

namespace skein::sim {

struct SimOptions {
  bool record = true;  // keep states, separations and events (off for benchmarks)
  // Agent-to-agent separation through guidance::SeparationIndex (the agents near each one) rather
  // than a scan of all agents per agent: the same flight, bit for bit; off only to test that.
  bool separation_index = true;
};

// Per-tick hook for tests: called after commands are computed, before integration.
struct TickView {
  std::uint64_t tick = 0;
  double t = 0.0;
  const std::vector<guidance::AgentSnapshot>* agents = nullptr;
  const std::vector<guidance::TrackSet>* tracks = nullptr;
  const guidance::GroupTable* groups = nullptr;
  const std::vector<guidance::GroupCommand>* group_commands = nullptr;
  const std::vector<guidance::AgentOutput>* outputs = nullptr;
  const std::vector<guidance::GuidanceEvent>* events = nullptr;
  bool* stop = nullptr;  // the observer may set *stop = true to end the run after this tick
};
using TickObserver = std::function<void(const TickView&)>;

class Simulator {
 public:
  explicit Simulator(const scenario::Scenario& s);  // throws std::invalid_argument

  RunRecord run(const SimOptions& options = {}, const TickObserver& observer = {}) const;

  const guidance::SwarmGuidance& guidance() const { return guidance_; }

 private:
  scenario::Scenario scenario_;
  guidance::SwarmGuidance guidance_;
  guidance::RadarModel radar_;
};

}  // namespace skein::sim
