// Speed of the guidance core and the reference simulator (issue targets in brackets):
//   BM_AgentStep        ns per agent-step of the full guidance + dynamics update  [≤ 1 µs]
//   BM_PaperScenario    the 90 s five-UAV scenario at 100 Hz, wall time           [≤ 50 ms]
//   BM_MonteCarloRun    one random encounter                                      [10,000 ≤ 60 s]
//   BM_ScaleScenario    the shipped scale scenarios (64, 128 and 256 UAVs) through Simulator::run,
//                       without recording: simulated seconds per wall second  [256 UAVs ≥ 100×]
//                       (32x8_scan: the 256 without guidance::SeparationIndex, for the ratio)
// Run: ./skein bench   (or build/release/bin/bench_guidance)
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "skein/guidance/sensing.hpp"
#include "skein/guidance/swarm_guidance.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/sim/montecarlo.hpp"
#include "skein/sim/simulator.hpp"

namespace {

using skein::scenario::Scenario;

Scenario paper(const char* name, std::vector<std::string> sets = {}) {
  sets.emplace_back("time.duration_s=90");
  sets.emplace_back("time.stop_when_arrived=false");
  return skein::scenario::load_scenario(std::string(SKEIN_SCENARIO_DIR) + "/" + name + ".yaml",
                                        sets);
}

// One tick of the whole swarm as the simulator does it (radar, replicated group update, group
// commands, agent commands, vehicle step), from states taken in the avoidance manoeuvre.
void BM_AgentStep(benchmark::State& state) {
  const Scenario s = paper("paper_split");
  const skein::sim::Simulator sim(s);
  const skein::guidance::SwarmGuidance& g = sim.guidance();
  const skein::guidance::RadarModel radar = skein::scenario::radar_model(s);
  // Fly to t = 30 s (both subgroups avoiding) and keep that snapshot.
  std::vector<skein::guidance::AgentSnapshot> agents;
  skein::guidance::GroupTable table;
  std::vector<skein::guidance::AgentSnapshot> snap0;
  skein::guidance::GroupTable table0;
  (void)sim.run(skein::sim::SimOptions{false}, [&](const skein::sim::TickView& v) {
    if (v.tick == 3000) {
      snap0 = *v.agents;
      table0 = *v.groups;
      *v.stop = true;
    }
  });
  const std::size_t n = snap0.size();
  std::vector<skein::guidance::TrackSet> tracks(n);
  std::vector<skein::guidance::GroupCommand> gcs;
  std::uint64_t k = 3000;
  agents = snap0;
  table = table0;
  for (auto _ : state) {
    const double t = static_cast<double>(k) * s.dt;
    for (std::size_t i = 0; i < n; ++i) {
      skein::guidance::radar_tracks_into(radar, agents[i].id, agents[i].state, s.obstacles, k, t,
                                         tracks[i]);
    }
    const skein::guidance::StepInput in{k, t, agents, tracks};
    table = g.update_groups(table, in, nullptr);
    gcs.resize(table.groups.size());
    for (std::size_t j = 0; j < table.groups.size(); ++j) {
      gcs[j] = g.group_command(table.groups[j], in);
    }
    for (std::size_t j = 0; j < table.groups.size(); ++j) {
      for (skein::guidance::AgentId id : table.groups[j].members) {
        const auto i = static_cast<std::size_t>(g.index_of(id));
        const skein::guidance::AgentOutput o = g.agent_command(id, table.groups[j], gcs[j], in);
        agents[i].state = g.model(i).step(agents[i].state, o.command);
      }
    }
    ++k;
    if (k == 3500) {  // stay inside the manoeuvre
      k = 3000;
      agents = snap0;
      table = table0;
    }
    benchmark::DoNotOptimize(agents.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["ns_per_agent_step"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(n),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
}
BENCHMARK(BM_AgentStep);

// The 90 s five-UAV paper scenario at 100 Hz through Simulator::run.
void BM_PaperScenario(benchmark::State& state) {
  const bool record = state.range(0) != 0;
  const Scenario s = paper("paper_preserved");
  const skein::sim::Simulator sim(s);
  std::uint64_t ticks = 0;
  for (auto _ : state) {
    const skein::sim::RunRecord r = sim.run(skein::sim::SimOptions{record});
    ticks = r.ticks;
    benchmark::DoNotOptimize(r.ticks);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(ticks * s.agents.size()));
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * s.duration, benchmark::Counter::kIsRate);
  state.SetLabel(record ? "recording states, separations, events" : "no recording");
}
BENCHMARK(BM_PaperScenario)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// A shipped scale scenario flown whole (until every UAV has arrived) through Simulator::run, no
// recording: sim_s_per_wall_s is the speed against real time.
void BM_ScaleScenario(benchmark::State& state, const char* name, bool index) {
  const Scenario s =
      skein::scenario::load_scenario(std::string(SKEIN_SCENARIO_DIR) + "/" + name + ".yaml");
  const skein::sim::Simulator sim(s);
  double flown_s = 0.0;
  std::uint64_t ticks = 0;
  for (auto _ : state) {
    const skein::sim::RunRecord r = sim.run(skein::sim::SimOptions{false, index});
    flown_s = r.end_time;
    ticks = r.ticks;
    benchmark::DoNotOptimize(r.ticks);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(ticks * s.agents.size()));
  state.counters["agents"] = static_cast<double>(s.agents.size());
  state.SetLabel(index ? "separation index" : "separation by scanning all agents");
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * flown_s, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_ScaleScenario, v64, "scale_v64", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScaleScenario, 16x8, "scale_16x8", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScaleScenario, 32x8, "scale_32x8", true)->Unit(benchmark::kMillisecond);
// The same without the index, for the ratio.
BENCHMARK_CAPTURE(BM_ScaleScenario, 32x8_scan, "scale_32x8", false)->Unit(benchmark::kMillisecond);

// One Monte-Carlo encounter (the mix of geometries of `skein montecarlo`).
void BM_MonteCarloRun(benchmark::State& state) {
  const Scenario base =
      skein::scenario::load_scenario(std::string(SKEIN_SCENARIO_DIR) + "/paper_preserved.yaml");
  skein::sim::MonteCarloConfig cfg;
  int run = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(skein::sim::fly_encounter(base, cfg, run++ % 1000).min_distance);
  }
  state.counters["runs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["s_per_10000_runs"] =
      benchmark::Counter(static_cast<double>(state.iterations()) / 10000.0,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MonteCarloRun)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
