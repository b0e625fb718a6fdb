// Several formations in one swarm (SwarmSpec::formations): one initial group each, and a split
// inside the second one gives its subgroup a goal in that formation's frame.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "skein/guidance/formation.hpp"
#include "skein/guidance/sensing.hpp"
#include "skein/guidance/swarm_guidance.hpp"

namespace skein::guidance {
namespace {

constexpr double kHeading1 = kPi / 2.0;  // formation 1 flies north

// Formation 1: UAVs 1..5 far to the north-west, heading north to (−5000, 9000); formation 2:
// UAVs 6..10 in the paper's V, heading east to (3000, 0): scenario B's geometry (GUIDANCE.md
// §11.3) for formation 2 only.
SwarmSpec two_vs() {
  SwarmSpec s;
  const std::vector<Eigen::Vector3d> slots = v_formation_slots(5, 45.0 * kDegToRad, 30.0);
  for (AgentId id = 1; id <= 10; ++id) {
    s.agents.push_back(AgentSpec{id, slots[(id - 1) % 5], VehicleLimits{}});
  }
  s.formations = {FormationSpec{0, 5, Eigen::Vector3d(-5000, 9000, 0), kHeading1},
                  FormationSpec{5, 5, Eigen::Vector3d(3000, 0, 0), 0.0}};
  s.goal_W = s.formations[0].goal_W;
  s.formation_heading = kHeading1;
  return s;
}

struct World {
  std::vector<AgentSnapshot> agents;
  std::vector<TrackSet> tracks;
};

World world(const SwarmSpec& spec, const Obstacle& obstacle) {
  World w;
  for (const AgentSpec& a : spec.agents) {
    AgentSnapshot s;
    s.id = a.id;
    const bool first = a.id <= 5;
    s.state.p_W = first ? slot_position(Eigen::Vector3d(-5000, 5000, 0), kHeading1, a.slot_B)
                        : slot_position(Eigen::Vector3d(500.2, 0, 0), 0.0, a.slot_B);
    s.state.psi = first ? kHeading1 : 0.0;
    s.state.V = 20.0;
    w.agents.push_back(s);
    w.tracks.push_back(radar_tracks(RadarModel{}, a.id, s.state, {obstacle}, 0, 0.0));
  }
  return w;
}

const Group* led_by(const GroupTable& t, AgentId leader) {
  const auto it = std::find_if(t.groups.begin(), t.groups.end(),
                               [leader](const Group& g) { return g.leader == leader; });
  return it == t.groups.end() ? nullptr : &*it;
}

TEST(SeveralFormations, OneInitialGroupEach) {
  const SwarmGuidance sg(two_vs());
  const GroupTable t = sg.initial_groups();
  ASSERT_EQ(t.groups.size(), 2U);
  EXPECT_EQ(t.next_id, 3U);
  EXPECT_EQ(t.groups[0].leader, 1U);
  EXPECT_EQ(t.groups[0].members, (std::vector<AgentId>{1, 2, 3, 4, 5}));
  EXPECT_EQ(t.groups[1].id, 2U);
  EXPECT_EQ(t.groups[1].leader, 6U);
  EXPECT_EQ(t.groups[1].members, (std::vector<AgentId>{6, 7, 8, 9, 10}));
  EXPECT_EQ(t.groups[1].goal_W, Eigen::Vector3d(3000, 0, 0));
  EXPECT_EQ(sg.formation_of(8).first, 5U);
  // UAV 2's goal: formation 1's goal plus its slot in the north-facing frame.
  const Eigen::Vector3d goal2 = sg.agent_goal(2, t.groups[0]);
  EXPECT_NEAR(goal2.x(), -5000 - 21.2132, 1e-3);
  EXPECT_NEAR(goal2.y(), 9000 - 21.2132, 1e-3);
}

TEST(SeveralFormations, ASplitInTheSecondKeepsItsFormationsGoalFrame) {
  const SwarmGuidance sg(two_vs());
  const World w =
      world(sg.spec(), Obstacle{1, Eigen::Vector3d(800, 10, 0), Eigen::Vector3d::Zero(), 40.0});
  std::vector<GuidanceEvent> ev;
  const GroupTable t =
      sg.update_groups(sg.initial_groups(), StepInput{0, 25.0, w.agents, w.tracks}, &ev);
  ASSERT_EQ(t.groups.size(), 3U);
  // Formation 1 flies on untouched.
  EXPECT_EQ(t.groups[0].id, 1U);
  EXPECT_EQ(t.groups[0].mode, GroupMode::kCruise);
  EXPECT_EQ(t.groups[0].members.size(), 5U);
  // Formation 2 splits as the paper's V does: {6, 8, 10} right, {7, 9} left, new ids 3 and 4.
  const Group* rest = led_by(t, 6);
  const Group* branch = led_by(t, 7);
  ASSERT_NE(rest, nullptr);
  ASSERT_NE(branch, nullptr);
  EXPECT_EQ(rest->id, 3U);
  EXPECT_EQ(branch->id, 4U);
  EXPECT_EQ(rest->members, (std::vector<AgentId>{6, 8, 10}));
  EXPECT_EQ(branch->members, (std::vector<AgentId>{7, 9}));
  // {7, 9} aims at formation 2's goal plus UAV 7's slot, in formation 2's (east) frame.
  EXPECT_EQ(rest->goal_W, Eigen::Vector3d(3000, 0, 0));
  EXPECT_NEAR(branch->goal_W.x(), 3000 - 21.2132, 1e-3);
  EXPECT_NEAR(branch->goal_W.y(), 21.2132, 1e-3);
}

TEST(SeveralFormations, ValidateRejectsFormationsThatDoNotCoverTheAgents) {
  SwarmSpec s = two_vs();
  s.formations[1].count = 4;
  EXPECT_FALSE(validate(s).empty());
  s.formations[1] = FormationSpec{6, 4, Eigen::Vector3d::Zero(), 0.0};
  EXPECT_FALSE(validate(s).empty());
  s.formations[1] = FormationSpec{5, 0, Eigen::Vector3d::Zero(), 0.0};
  EXPECT_FALSE(validate(s).empty());
  EXPECT_TRUE(validate(two_vs()).empty());
}

}  // namespace
}  // namespace skein::guidance
