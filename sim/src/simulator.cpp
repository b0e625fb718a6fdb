#include "skein/sim/simulator.hpp"

#include <algorithm>

#include "skein/guidance/sensing.hpp"
#include "skein/guidance/separation.hpp"
#include "skein/sim/separations.hpp"

namespace skein::sim {

Simulator::Simulator(const scenario::Scenario& s)
    : scenario_(s), guidance_(scenario::to_swarm_spec(s)), radar_(scenario::radar_model(s)) {}

RunRecord Simulator::run(const SimOptions& options, const TickObserver& observer) const {
  using guidance::AgentSnapshot;
  RunRecord rec;
  rec.scenario = scenario_;
  rec.producer = "sim";
  std::vector<AgentSnapshot> agents = scenario::initial_snapshot(scenario_);
  const std::size_t n = agents.size();
  guidance::GroupTable table = guidance_.initial_groups();
  std::vector<guidance::TrackSet> tracks(n);
  std::vector<guidance::GroupCommand> group_cmds;
  std::vector<guidance::AgentOutput> outputs(n);
  std::vector<guidance::GuidanceEvent> events;
  std::vector<std::size_t> group_of(n, 0);
  ViolationMonitor monitor(scenario_);
  guidance::SeparationIndex separation;
  const guidance::GuidanceParams& params = guidance_.spec().params;
  const bool index = options.separation_index && params.separation.enabled;

  const double dt = scenario_.dt;
  const std::uint64_t last_tick = scenario::last_tick(scenario_);
  if (options.record) {
    // A flight usually ends long before last_tick (stop_when_arrived): reserve what a typical
    // run needs, not what the longest one allowed would (10^7 ticks × 256 agents).
    constexpr std::uint64_t kReserveRows = 1U << 20;
    rec.states.reserve(std::min<std::uint64_t>(n * (last_tick + 1), kReserveRows));
    rec.separations.reserve(std::min<std::uint64_t>(last_tick + 1, kReserveRows));
  }
  std::uint64_t k = 0;
  for (;; ++k) {
    const double t = static_cast<double>(k) * dt;
    for (std::size_t i = 0; i < n; ++i) {
      if (agents[i].alive) {
        guidance::radar_tracks_into(radar_, agents[i].id, agents[i].state, scenario_.obstacles, k,
                                    t, tracks[i]);
      } else {
        tracks[i].agent_id = agents[i].id;
        tracks[i].tracks.clear();
      }
    }
    if (index) {
      separation.build(agents, params.separation, params.avoidance);
    }
    const guidance::StepInput in{k, t, agents, tracks, index ? &separation : nullptr};
    events.clear();
    table = guidance_.update_groups(table, in, &events);
    group_cmds.resize(table.groups.size());
    for (std::size_t g = 0; g < table.groups.size(); ++g) {
      group_cmds[g] = guidance_.group_command(table.groups[g], in);
      for (guidance::AgentId m : table.groups[g].members) {
        const int idx = guidance_.index_of(m);
        if (idx >= 0) {
          group_of[static_cast<std::size_t>(idx)] = g;
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!agents[i].alive) {
        outputs[i] = guidance::AgentOutput{};
        continue;
      }
      const std::size_t g = group_of[i];
      outputs[i] = guidance_.agent_command(agents[i].id, table.groups[g], group_cmds[g], in);
    }
    bool stop = false;
    if (observer) {
      observer(TickView{k, t, &agents, &tracks, &table, &group_cmds, &outputs, &events, &stop});
    }
    if (options.record) {
      for (const guidance::GuidanceEvent& e : events) {
        rec.events.push_back(to_record(e, k));
      }
      for (std::size_t i = 0; i < n; ++i) {
        AgentTickRecord r;
        r.tick = k;
        r.t = t;
        r.id = agents[i].id;
        r.state = agents[i].state;
        r.command = outputs[i].command;
        r.mode = agents[i].arrived ? guidance::GroupMode::kArrived : outputs[i].mode;
        r.group = outputs[i].group;
        r.leader = outputs[i].leader;
        r.omega_cmd = outputs[i].omega_cmd;
        r.alive = agents[i].alive;
        r.arrived = agents[i].arrived;
        rec.states.push_back(r);
      }
      rec.separations.push_back(measure_separations(k, t, agents, scenario_.obstacles));
      for (EventRecord& e : monitor.update(rec.separations.back())) {
        rec.events.push_back(std::move(e));
      }
    }
    const bool all_arrived = std::all_of(
        agents.begin(), agents.end(), [](const AgentSnapshot& a) { return a.arrived || !a.alive; });
    if (stop || k >= last_tick || (scenario_.stop_when_arrived && all_arrived)) {
      break;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!agents[i].alive || agents[i].arrived) {
        continue;
      }
      agents[i].state = guidance_.model(i).step(agents[i].state, outputs[i].command);
      agents[i].arrived = outputs[i].at_goal;
    }
  }
  rec.final_groups = table;
  rec.ticks = k + 1;
  rec.end_time = static_cast<double>(k) * dt;
  return rec;
}

}  // namespace skein::sim
