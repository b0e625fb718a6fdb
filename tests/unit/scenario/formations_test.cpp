// The formations: list: several formations, each with its own goal, numbered on across the list;
// its errors (with line and key), its canonical form and what the guidance gets from it.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include "skein/guidance/formation.hpp"
#include "skein/guidance/swarm_guidance.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein::scenario {
namespace {

using testing::expect_same;
using testing::load_error;
using testing::minimal_yaml;
using testing::yaml;

constexpr double kDeg = guidance::kDegToRad;

bool has_text(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// Two formations: a V of 3 heading east and a V of 2 heading north, far apart.
std::string two_formations() {
  return minimal_yaml() + yaml(R"(
formations:
  - count: 3
    leader_start_m: [0, 0, 0]
    goal_m: [2000, 0, 0]
  - count: 2
    spacing_m: 40
    half_angle_deg: 30
    leader_start_m: [500, -800, 10]
    heading_deg: 90
    goal_m: [500, 1500, 10]
goal:
  arrival_radius_m: 40
)");
}

Scenario load_text(const std::string& text, const std::vector<std::string>& sets = {}) {
  return load_scenario_text(text, "test.yaml", sets);
}

TEST(Formations, AgentsAreNumberedAcrossTheListInOrder) {
  const Scenario s = load_text(two_formations());
  ASSERT_EQ(s.formations.size(), 2U);
  ASSERT_EQ(s.agents.size(), 5U);
  for (std::size_t i = 0; i < s.agents.size(); ++i) EXPECT_EQ(s.agents[i].id, i + 1);
  // Each formation's slots are relative to its own leader (agents 1 and 4).
  const std::vector<Eigen::Vector3d> v3 = guidance::v_formation_slots(3, 45 * kDeg, 30);
  const std::vector<Eigen::Vector3d> v2 = guidance::v_formation_slots(2, 30 * kDeg, 40);
  EXPECT_EQ(s.agents[2].slot_B, v3[2]);
  EXPECT_EQ(s.agents[3].slot_B, v2[0]);
  EXPECT_EQ(s.agents[4].slot_B, v2[1]);
  // formation and goal_W are copies of the first entry; the goal's other keys apply to all.
  EXPECT_EQ(s.formation.count, 3);
  EXPECT_EQ(s.goal_W, Eigen::Vector3d(2000, 0, 0));
  EXPECT_EQ(s.guidance.goal.arrival_radius, 40.0);
}

TEST(Formations, InitialStateOfEachFormationAroundItsOwnLeaderStart) {
  const Scenario s = load_text(two_formations());
  const std::vector<guidance::AgentSnapshot> x = initial_snapshot(s);
  ASSERT_EQ(x.size(), 5U);
  EXPECT_EQ(x[0].state.p_W, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(x[0].state.psi, 0.0);
  EXPECT_EQ(x[3].state.p_W, Eigen::Vector3d(500, -800, 10));
  EXPECT_DOUBLE_EQ(x[3].state.psi, 90 * kDeg);
  // Agent 5 sits behind (south of) its leader 4, to its left (west).
  EXPECT_LT(x[4].state.p_W.y(), -800.0);
  EXPECT_LT(x[4].state.p_W.x(), 500.0);
  EXPECT_NEAR((x[4].state.p_W - x[3].state.p_W).norm(), 40.0, 1e-9);
}

TEST(Formations, OneInitialGroupPerFormationEachFlyingToItsOwnGoal) {
  const Scenario s = load_text(two_formations());
  const guidance::SwarmSpec spec = to_swarm_spec(s);
  ASSERT_EQ(spec.formations.size(), 2U);
  EXPECT_EQ(spec.formations[1].first, 3U);
  EXPECT_EQ(spec.formations[1].count, 2U);
  const guidance::SwarmGuidance g(spec);
  const guidance::GroupTable t = g.initial_groups();
  ASSERT_EQ(t.groups.size(), 2U);
  EXPECT_EQ(t.next_id, 3U);
  EXPECT_EQ(t.groups[0].id, 1U);
  EXPECT_EQ(t.groups[0].leader, 1U);
  EXPECT_EQ(t.groups[0].members, (std::vector<guidance::AgentId>{1, 2, 3}));
  EXPECT_EQ(t.groups[0].goal_W, Eigen::Vector3d(2000, 0, 0));
  EXPECT_EQ(t.groups[1].id, 2U);
  EXPECT_EQ(t.groups[1].leader, 4U);
  EXPECT_EQ(t.groups[1].members, (std::vector<guidance::AgentId>{4, 5}));
  EXPECT_EQ(t.groups[1].goal_W, Eigen::Vector3d(500, 1500, 10));
  // A member's goal: its leader's goal plus its slot offset in its formation's frame (north).
  const Eigen::Vector3d goal5 = g.agent_goal(5, t.groups[1]);
  const Eigen::Vector3d start5 = initial_snapshot(s)[4].state.p_W;
  const Eigen::Vector3d start4 = initial_snapshot(s)[3].state.p_W;
  EXPECT_NEAR((goal5 - Eigen::Vector3d(500, 1500, 10) - (start5 - start4)).norm(), 0.0, 1e-9);
}

TEST(Formations, TheSingleFormHasOneGroupOfEveryAgent) {
  const Scenario s = load_text(minimal_yaml() + yaml(R"(
formation:
  count: 7
)"));
  EXPECT_TRUE(s.formations.empty());
  EXPECT_TRUE(to_swarm_spec(s).formations.empty());
  const guidance::GroupTable t = guidance::SwarmGuidance(to_swarm_spec(s)).initial_groups();
  ASSERT_EQ(t.groups.size(), 1U);
  EXPECT_EQ(t.groups[0].members.size(), 7U);
  EXPECT_EQ(t.next_id, 2U);
  EXPECT_FALSE(has_text(to_yaml(s), "formations"));
}

TEST(Formations, CanonicalFormRoundTrips) {
  const Scenario s = load_text(two_formations());
  const std::string text = to_yaml(s);
  EXPECT_TRUE(has_text(text, "\nformations:\n  - shape: v\n    count: 3\n")) << text;
  EXPECT_FALSE(has_text(text, "\nformation:")) << text;
  EXPECT_FALSE(has_text(text, "position_m: [2000")) << text;  // no goal.position_m
  EXPECT_TRUE(has_text(text, "    goal_m: [500, 1500, 10]\n")) << text;
  const Scenario back = load_text(text);
  expect_same(s, back);
  EXPECT_EQ(to_yaml(back), text);
  EXPECT_EQ(scenario_hash(back), scenario_hash(s));
}

TEST(Formations, OverridesAddressTheListEntries) {
  const Scenario s = load_text(two_formations(), {"formations.1.count=4"});
  EXPECT_EQ(s.agents.size(), 7U);
  const Scenario more =
      load_text(two_formations(), {"formations.2.count=1", "formations.2.goal_m=[0, 900, 0]",
                                   "formations.2.leader_start_m=[-900, 0, 0]"});
  ASSERT_EQ(more.formations.size(), 3U);
  EXPECT_EQ(more.agents.size(), 6U);
  EXPECT_EQ(guidance::SwarmGuidance(to_swarm_spec(more)).initial_groups().groups[2].leader, 6U);
}

TEST(Formations, CustomShapeTakesTheSlotsOfItsAgents) {
  const Scenario s = load_text(minimal_yaml() + yaml(R"(
formations:
  - count: 2
    goal_m: [1000, 0, 0]
  - shape: custom
    count: 2
    leader_start_m: [0, 500, 0]
    goal_m: [1000, 500, 0]
agents:
  - id: 3
    slot_m: [0, 0, 0]
  - id: 4
    slot_m: [-20, 0, 0]
)"));
  ASSERT_EQ(s.agents.size(), 4U);
  EXPECT_EQ(s.agents[3].slot_B, Eigen::Vector3d(-20, 0, 0));
  EXPECT_EQ(initial_snapshot(s)[3].state.p_W, Eigen::Vector3d(-20, 500, 0));
}

TEST(Formations, UpTo256AgentsInAll) {
  std::string text = minimal_yaml() + "formations:\n";
  for (int f = 0; f < 32; ++f) {
    text += "  - count: 8\n    leader_start_m: [0, " + std::to_string(300 * f) +
            ", 0]\n    goal_m: [3000, " + std::to_string(300 * f) + ", 0]\n";
  }
  const Scenario s = load_text(text);
  EXPECT_EQ(s.agents.size(), 256U);
  EXPECT_EQ(guidance::SwarmGuidance(to_swarm_spec(s)).initial_groups().groups.size(), 32U);
  const ScenarioError e = load_error(text, {"formations.0.count=9"});
  EXPECT_EQ(e.key(), "formations");
  EXPECT_TRUE(has_text(e.what(), "at most 256 agents in all, got 257")) << e.what();
}

TEST(Formations, TheSingleFormStillTakes256) {
  const Scenario s = load_text(minimal_yaml(), {"formation.count=256"});
  EXPECT_EQ(s.agents.size(), 256U);
}

struct ErrorCase {
  const char* text;  // after the two required lines
  int line;
  const char* key;
  const char* message;
};

class FormationsErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(FormationsErrors, NameFileLineAndKey) {
  const ErrorCase& c = GetParam();
  const ScenarioError e = load_error(minimal_yaml() + yaml(c.text));
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_EQ(e.line(), c.line) << e.what();
  EXPECT_EQ(e.key(), c.key) << e.what();
  EXPECT_TRUE(has_text(e.what(), c.message)) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Cases, FormationsErrors,
    ::testing::Values(
        ErrorCase{"formation:\n  count: 3\nformations:\n  - goal_m: [1, 0, 0]\n", 3, "formation",
                  "formation: and formations: (line 5) are alternatives"},
        ErrorCase{"formations:\n  - goal_m: [1, 0, 0]\ngoal:\n  position_m: [9, 0, 0]\n", 6,
                  "goal.position_m", "each formation has its own goal_m"},
        ErrorCase{"formations: []\n", 3, "formations", "the list is empty"},
        ErrorCase{"formations:\n", 3, "formations", "the list is empty"},
        ErrorCase{"formations:\n  - goal_m: [1, 0, 0]\n  - count: 0\n    goal_m: [1, 0, 0]\n", 5,
                  "formations[1].count", "must be in 1..256"},
        ErrorCase{"formations:\n  - goal_m: [1, 0, 0]\n  - count: 2\n", 5, "formations[1]",
                  "goal_m is required"},
        ErrorCase{"formations:\n  - count: 200\n    goal_m: [1, 0, 0]\n  - count: 100\n"
                  "    goal_m: [1, 0, 0]\n",
                  3, "formations", "at most 256 agents in all, got 300"},
        ErrorCase{"formations:\n  - goal_m: [1, 0, 0]\n    goal: [1, 0, 0]\n", 5,
                  "formations[0].goal", "unknown key"},
        ErrorCase{"formations:\n  - shape: custom\n    goal_m: [1, 0, 0]\n", 4, "formations[0]",
                  "count is required with shape custom"},
        ErrorCase{"formations:\n  - count: 2\n    goal_m: [1, 0, 0]\nagents:\n  - id: 3\n", 7,
                  "agents[0].id", "must be in 1..2 (the sum of the formations' count)"}));

TEST(Formations, WarnsOfFormationsThatStartOnTopOfEachOther) {
  const Scenario s = load_text(minimal_yaml() + yaml(R"(
formations:
  - count: 2
    goal_m: [1000, 0, 0]
  - count: 2
    leader_start_m: [5, 0, 0]
    goal_m: [1000, 100, 0]
)"));
  bool warned = false;
  for (const std::string& w : s.warnings) warned = warned || has_text(w, "agents 1 and 3 start");
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace skein::scenario
