// The shipped scenario files keep their scenario_hash: the canonical form of a file written
// before the formations: list existed is the one it had then (pinned from the build before it).
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sim_support.hpp"

namespace skein::sim::test {
namespace {

TEST(ShippedScenarios, KeepTheirHashes) {
  const std::vector<std::pair<std::string, std::string>> kPinned = {
      {"crossing_groups", "be936ff4c3f9ae77"},   {"moving_obstacle", "b821e1f754744816"},
      {"paper_preserved", "f4ffee36cff71b40"},   {"paper_split", "efdc3bb38ce1d503"},
      {"paper_split_lossy", "4626744bb850a871"}, {"paper_split_mirror", "35f44ebc39e70ef0"},
      {"sphere_3d", "ad808febce6ed76a"},         {"split_needed", "86680b4e6f5dbea1"},
      {"two_obstacles", "7f711a3422ee3934"},     {"v9", "3e81ea10fd942ca4"},
  };
  for (const auto& [name, hash] : kPinned) {
    EXPECT_EQ(scenario::scenario_hash(load(name)), hash) << name;
  }
}

// Sixteen formations whose paths cross: each its own group to its own goal, the splits inside a
// formation, agent-to-agent separation keeping the groups apart (GUIDANCE.md §6, §7).
TEST(ShippedScenarios, SixteenCrossingFormationsKeepTheirSeparation) {
  const scenario::Scenario s = load("scale_16x8");
  ASSERT_EQ(s.formations.size(), 16U);
  ASSERT_EQ(s.agents.size(), 128U);
  const Flight f = fly(s);
  const nlohmann::json& o = f.summary.at("overall");
  EXPECT_EQ(o.at("violations").get<int>(), 0);
  EXPECT_EQ(o.at("separation_violations").get<int>(), 0);
  EXPECT_GT(o.at("min_inter_agent_distance_m").get<double>(), s.min_inter_agent);
  EXPECT_TRUE(o.at("all_reached_goal").get<bool>());
  EXPECT_GE(events_of(f.record, "split").size(), 2U);
  // Every final group lies within one formation (8 consecutive ids), and every agent ended
  // within the arrival radius of its formation's goal plus its slot offset.
  const std::vector<scenario::ResolvedFormation> formations = scenario::formations_of(s);
  for (const guidance::Group& g : f.record.final_groups.groups) {
    const std::size_t of = (g.leader - 1) / 8;
    for (guidance::AgentId m : g.members) EXPECT_EQ((m - 1) / 8, of) << "group " << g.id;
  }
  std::vector<guidance::AgentSnapshot> start = scenario::initial_snapshot(s);
  std::vector<Eigen::Vector3d> last(s.agents.size(), Eigen::Vector3d::Zero());
  for (const AgentTickRecord& r : f.record.states) last[r.id - 1] = r.state.p_W;
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const scenario::ResolvedFormation& fm = formations[i / 8];
    const Eigen::Vector3d offset = start[i].state.p_W - fm.formation.leader_start_W;
    EXPECT_LT((last[i] - (fm.goal_W + offset)).norm(), s.guidance.goal.arrival_radius + 1.0)
        << "UAV " << i + 1;
  }
}

// The simulator's separation through guidance::SeparationIndex (the agents near each one) flies
// every state, command and event of the scan of all agents, bit for bit: scenarios where groups
// meet and separate (crossing_groups, four_formations, the 64 after their split). The 128 and 256
// of scale_16x8 and scale_32x8 are left to the ci tier's lockstep tests and the benchmark.
TEST(ShippedScenarios, SeparationIndexFliesWhatTheScanFlies) {
  for (const char* name : {"crossing_groups", "four_formations", "scale_v64"}) {
    const scenario::Scenario s = load(name);
    const Simulator sim(s);
    std::size_t separating = 0;  // agent-ticks whose command separation took over
    const RunRecord with = sim.run(SimOptions{true, true}, [&](const TickView& v) {
      for (const guidance::AgentOutput& o : *v.outputs) {
        separating += o.separating_from != guidance::kNoAgent ? 1 : 0;
      }
    });
    const RunRecord without = sim.run(SimOptions{true, false});
    EXPECT_GT(separating, 0U) << name << ": no agent separated; the comparison would show nothing";
    ASSERT_EQ(with.states.size(), without.states.size()) << name;
    for (std::size_t i = 0; i < with.states.size(); ++i) {
      const AgentTickRecord& a = with.states[i];
      const AgentTickRecord& b = without.states[i];
      ASSERT_TRUE(a.id == b.id && a.tick == b.tick && a.state.p_W == b.state.p_W &&
                  a.state.psi == b.state.psi && a.state.V == b.state.V &&
                  a.command.psi_c == b.command.psi_c && a.command.V_c == b.command.V_c &&
                  a.omega_cmd == b.omega_cmd && a.group == b.group)
          << name << ": row " << i << " (agent " << a.id << ", tick " << a.tick << ")";
    }
    ASSERT_EQ(with.events.size(), without.events.size()) << name;
    for (std::size_t i = 0; i < with.events.size(); ++i) {
      EXPECT_EQ(with.events[i].type, without.events[i].type) << name << ": event " << i;
      EXPECT_EQ(with.events[i].tick, without.events[i].tick) << name << ": event " << i;
    }
  }
}

// One formation of 64 past an obstacle: it splits into its branches, safely.
TEST(ShippedScenarios, AVOf64SplitsSafely) {
  const Flight f = fly(load("scale_v64"));
  const nlohmann::json& o = f.summary.at("overall");
  EXPECT_EQ(o.at("violations").get<int>(), 0);
  EXPECT_EQ(o.at("separation_violations").get<int>(), 0);
  EXPECT_TRUE(o.at("all_reached_goal").get<bool>());
  EXPECT_EQ(f.record.final_groups.groups.size(), 2U);
}

}  // namespace
}  // namespace skein::sim::test
