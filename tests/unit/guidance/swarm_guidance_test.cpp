// The group state machine at the decision instant (check 14 of GUIDANCE.md §12.1, roles of
// §6.3), NaN handling and succession.
#include "skein/guidance/swarm_guidance.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "skein/guidance/formation.hpp"
#include "skein/guidance/sensing.hpp"

namespace skein::guidance {
namespace {

SwarmSpec five_uav_spec(double spacing = 30.0) {
  SwarmSpec s;
  const std::vector<Eigen::Vector3d> slots = v_formation_slots(5, 45.0 * kDegToRad, spacing);
  for (int i = 0; i < 5; ++i) {
    s.agents.push_back(AgentSpec{static_cast<AgentId>(i + 1), slots[static_cast<std::size_t>(i)],
                                 VehicleLimits{}});
  }
  s.goal_W = Eigen::Vector3d(3000, 0, 0);
  return s;
}

struct World {
  std::vector<AgentSnapshot> agents;
  std::vector<TrackSet> tracks;
};

// The V with its leader at (x, 0), heading +x at 20 m/s, and the radar's tracks of obstacles.
World world_with(const SwarmSpec& spec, double leader_x, const std::vector<Obstacle>& obs) {
  World w;
  for (const AgentSpec& a : spec.agents) {
    AgentSnapshot s;
    s.id = a.id;
    s.state.p_W = slot_position(Eigen::Vector3d(leader_x, 0, 0), 0.0, a.slot_B);
    s.state.V = 20.0;
    w.agents.push_back(s);
    w.tracks.push_back(radar_tracks(RadarModel{}, a.id, s.state, obs, 0, 0.0));
  }
  return w;
}

// The same with one static obstacle of R_p = 40 m, id 1.
World world_at(const SwarmSpec& spec, double leader_x, const Eigen::Vector3d& obstacle) {
  return world_with(spec, leader_x, {Obstacle{1, obstacle, Eigen::Vector3d::Zero(), 40.0}});
}

const Group* group_led_by(const GroupTable& t, AgentId leader) {
  for (const Group& g : t.groups) {
    if (g.leader == leader) {
      return &g;
    }
  }
  return nullptr;
}

TEST(SwarmGuidance, ScenarioAPreservesWithUav4Commanding) {
  const SwarmGuidance sg(five_uav_spec());
  const World w = world_at(sg.spec(), 506.1, Eigen::Vector3d(800, 60, 0));
  std::vector<GuidanceEvent> ev;
  const GroupTable t =
      sg.update_groups(sg.initial_groups(), StepInput{0, 25.3, w.agents, w.tracks}, &ev);
  ASSERT_EQ(t.groups.size(), 1U);
  const Group& g = t.groups[0];
  EXPECT_EQ(g.mode, GroupMode::kAvoid);
  EXPECT_EQ(g.side, Side::kRight);
  EXPECT_EQ(g.commanding, 4U);
  EXPECT_EQ(g.members.size(), 5U);
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev[0].type, EventType::kAvoidStart);
  EXPECT_EQ(ev[0].detail, "preserve");
  EXPECT_NEAR(std::abs(ev[0].omega_c), 0.071, 0.002);
  EXPECT_NEAR(ev[0].omega_lim, 0.1079, 1e-4);
  EXPECT_LT(std::abs(ev[0].omega_c), ev[0].omega_lim);
}

TEST(SwarmGuidance, ScenarioBSplitsIntoPaperGroups) {
  const SwarmGuidance sg(five_uav_spec());
  const World w = world_at(sg.spec(), 500.2, Eigen::Vector3d(800, 10, 0));
  std::vector<GuidanceEvent> ev;
  const GroupTable t =
      sg.update_groups(sg.initial_groups(), StepInput{0, 25.0, w.agents, w.tracks}, &ev);
  ASSERT_EQ(t.groups.size(), 2U);
  const Group* g1 = group_led_by(t, 1);
  const Group* g2 = group_led_by(t, 2);
  ASSERT_NE(g1, nullptr);
  ASSERT_NE(g2, nullptr);
  EXPECT_EQ(g1->members, (std::vector<AgentId>{1, 3, 5}));
  EXPECT_EQ(g1->side, Side::kRight);
  EXPECT_EQ(g1->commanding, 1U);
  EXPECT_NEAR(g1->omega_lim, 0.152369, 1e-5);
  EXPECT_EQ(g2->members, (std::vector<AgentId>{2, 4}));
  EXPECT_EQ(g2->side, Side::kLeft);
  EXPECT_EQ(g2->commanding, 2U);
  EXPECT_NEAR(g2->omega_lim, 0.3047, 1e-4);
  EXPECT_EQ(g1->mode, GroupMode::kAvoid);
  EXPECT_EQ(g2->mode, GroupMode::kAvoid);
  // The first decision: UAV 4 commanding, |ω_c| ≈ 0.1255 > 0.1079.
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev[0].type, EventType::kAvoidStart);
  EXPECT_EQ(ev[0].commanding, 4U);
  EXPECT_EQ(ev[0].detail, "split");
  EXPECT_NEAR(std::abs(ev[0].omega_c), 0.1255, 0.002);
  EXPECT_GT(std::abs(ev[0].omega_c), 0.1079);
  // {2,4} aims at G + slot of 2.
  EXPECT_NEAR(g2->goal_W.y(), 21.2132, 1e-3);
  const auto n_splits = std::count_if(
      ev.begin(), ev.end(), [](const GuidanceEvent& e) { return e.type == EventType::kSplit; });
  EXPECT_EQ(n_splits, 2);
}

TEST(SwarmGuidance, MirrorSplitsRightBranchUnderUav3) {
  const SwarmGuidance sg(five_uav_spec());
  const World w = world_at(sg.spec(), 500.2, Eigen::Vector3d(800, -10, 0));
  std::vector<GuidanceEvent> ev;
  const GroupTable t =
      sg.update_groups(sg.initial_groups(), StepInput{0, 25.0, w.agents, w.tracks}, &ev);
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev[0].side, Side::kLeft);
  EXPECT_EQ(ev[0].commanding, 5U);
  const Group* g3 = group_led_by(t, 3);
  ASSERT_NE(g3, nullptr);
  EXPECT_EQ(g3->members, (std::vector<AgentId>{3, 5}));
  EXPECT_EQ(g3->side, Side::kRight);
  const Group* g1 = group_led_by(t, 1);
  ASSERT_NE(g1, nullptr);
  EXPECT_EQ(g1->members, (std::vector<AgentId>{1, 2, 4}));
}

TEST(SwarmGuidance, SplitDisabledClipsInstead) {
  SwarmSpec spec = five_uav_spec();
  spec.params.avoidance.split_enabled = false;
  const SwarmGuidance sg(spec);
  const World w = world_at(sg.spec(), 500.2, Eigen::Vector3d(800, 10, 0));
  std::vector<GuidanceEvent> ev;
  const GroupTable t =
      sg.update_groups(sg.initial_groups(), StepInput{0, 25.0, w.agents, w.tracks}, &ev);
  ASSERT_EQ(t.groups.size(), 1U);
  EXPECT_TRUE(std::any_of(ev.begin(), ev.end(),
                          [](const GuidanceEvent& e) { return e.type == EventType::kLimitClip; }));
  const GroupCommand gc = sg.group_command(t.groups[0], StepInput{0, 25.0, w.agents, w.tracks});
  EXPECT_LE(std::abs(gc.omega), 0.1079 + 1e-9);
  EXPECT_TRUE(gc.saturated);
}

bool has_event(const std::vector<GuidanceEvent>& ev, EventType type, GroupId group,
               const std::string& detail_prefix) {
  return std::any_of(ev.begin(), ev.end(), [&](const GuidanceEvent& e) {
    return e.type == type && e.group == group && e.detail.rfind(detail_prefix, 0) == 0;
  });
}

// The dwell delays a re-entry after an exit, not the exit (GUIDANCE.md §6.3). With 40 m spacing
// and the obstacle at (800, 60) the V splits at the decision; the obstacle passes by {1,3,5},
// which has no conflict and used to stay in AVOID for dwell_s, steering towards the obstacle.
TEST(SwarmGuidance, GroupWithoutConflictLeavesAvoidAtOnceAndDwellDelaysReentry) {
  // Given the split of the 40 m V at t = 25.31 s
  const SwarmGuidance sg(five_uav_spec(40.0));
  const double t0 = 25.31;
  const double dt = 0.01;
  const Eigen::Vector3d obstacle(800, 60, 0);
  const World w0 = world_at(sg.spec(), 506.2, obstacle);
  std::vector<GuidanceEvent> ev;
  const GroupTable split =
      sg.update_groups(sg.initial_groups(), StepInput{0, t0, w0.agents, w0.tracks}, &ev);
  const Group* rest = group_led_by(split, 1);
  ASSERT_NE(rest, nullptr);
  ASSERT_EQ(rest->members, (std::vector<AgentId>{1, 3, 5}));
  ASSERT_EQ(rest->mode, GroupMode::kAvoid);
  const GroupId rest_id = rest->id;

  // When the next tick comes, well within dwell_s (1 s) of the entry
  const World w1 = world_at(sg.spec(), 506.2 + 20.0 * dt, obstacle);
  ev.clear();
  const GroupTable t1 = sg.update_groups(split, StepInput{1, t0 + dt, w1.agents, w1.tracks}, &ev);

  // Then {1,3,5} leaves AVOID at once (goal-safe), and {2,4}, still in conflict, stays
  const Group* rest1 = group_led_by(t1, 1);
  ASSERT_NE(rest1, nullptr);
  EXPECT_EQ(rest1->mode, GroupMode::kCruise);
  EXPECT_TRUE(has_event(ev, EventType::kAvoidEnd, rest_id, "goal_safe"));
  const Group* branch1 = group_led_by(t1, 2);
  ASSERT_NE(branch1, nullptr);
  EXPECT_EQ(branch1->mode, GroupMode::kAvoid);

  // And the dwell then delays its next entry: an obstacle 250 m ahead of UAV 1 is not avoided
  // 0.5 s after the exit, and is 1 s after it.
  const World ahead = world_at(sg.spec(), 506.4, Eigen::Vector3d(756.4, 0, 0));
  ev.clear();
  const GroupTable t2 =
      sg.update_groups(t1, StepInput{51, t0 + dt + 0.5, ahead.agents, ahead.tracks}, &ev);
  ASSERT_NE(group_led_by(t2, 1), nullptr);
  EXPECT_EQ(group_led_by(t2, 1)->mode, GroupMode::kCruise);
  EXPECT_FALSE(has_event(ev, EventType::kAvoidStart, rest_id, ""));
  ev.clear();
  const GroupTable t3 =
      sg.update_groups(t2, StepInput{101, t0 + dt + 1.0, ahead.agents, ahead.tracks}, &ev);
  EXPECT_TRUE(has_event(ev, EventType::kAvoidStart, rest_id, ""));
}

// The V of five in AVOID of obstacle 1 since 5 s (right turn, UAV 4 commanding).
GroupTable avoiding(const SwarmGuidance& sg, double t) {
  GroupTable table = sg.initial_groups();
  Group& g = table.groups.front();
  g.mode = GroupMode::kAvoid;
  g.side = Side::kRight;
  g.commanding = 4;
  g.obstacle = 1;
  g.omega_lim = 0.1079;
  g.zeta_seen = true;
  g.mode_since = t - 5.0;
  return table;
}

// §3.2: d ≤ R_p is an intrusion. A member inside R_p blocks the goal-safe and the passed exits,
// even while it recedes (B-strict without the split left with "passed", UAV 4 at 15.6 m).
TEST(SwarmGuidance, MemberInsideSafetyRadiusBlocksGoalSafeAndPassedExits) {
  const SwarmGuidance sg(five_uav_spec());
  const double t = 40.0;
  const double x_l = 1000.0;
  const Eigen::Vector3d uav4 =
      slot_position(Eigen::Vector3d(x_l, 0, 0), 0.0, sg.spec().agents[3].slot_B);
  // Obstacle 1 behind every member: UAV 4 15.8 m from its centre (inside R_p = 40 m), or
  // 47.2 m (outside); every member recedes from it. Obstacle 2 (optional) 250 m ahead of the
  // leader makes the goal bearing unsafe, so that only "passed" can fire.
  const Obstacle inside{1, uav4 + Eigen::Vector3d(-12.6, 9.6, 0), Eigen::Vector3d::Zero(), 40.0};
  const Obstacle outside{1, uav4 + Eigen::Vector3d(-40.0, 25.0, 0), Eigen::Vector3d::Zero(), 40.0};
  const Obstacle ahead{2, Eigen::Vector3d(x_l + 250.0, 0, 0), Eigen::Vector3d::Zero(), 40.0};
  struct Case {
    std::vector<Obstacle> obstacles;
    bool exits;
    std::string reason;
  };
  const std::vector<Case> cases{
      {{inside}, false, ""},
      {{outside}, true, "goal_safe"},
      {{inside, ahead}, false, ""},
      {{outside, ahead}, true, "passed"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    // Given the group in AVOID and the world of case i
    const World w = world_with(sg.spec(), x_l, cases[i].obstacles);
    std::vector<GuidanceEvent> ev;
    // When the group table is updated
    const GroupTable out =
        sg.update_groups(avoiding(sg, t), StepInput{0, t, w.agents, w.tracks}, &ev);
    // Then it leaves AVOID only when no member is inside R_p
    ASSERT_EQ(out.groups.size(), 1U) << i;
    EXPECT_EQ(out.groups[0].mode, cases[i].exits ? GroupMode::kCruise : GroupMode::kAvoid) << i;
    EXPECT_EQ(has_event(ev, EventType::kAvoidEnd, 1, cases[i].reason), cases[i].exits) << i;
  }
}

TEST(SwarmGuidance, NoConflictOutsideRecognitionRange) {
  const SwarmGuidance sg(five_uav_spec());
  const World w = world_at(sg.spec(), 100.0, Eigen::Vector3d(800, 10, 0));  // 700 m away
  const GroupTable t =
      sg.update_groups(sg.initial_groups(), StepInput{0, 5.0, w.agents, w.tracks}, nullptr);
  ASSERT_EQ(t.groups.size(), 1U);
  EXPECT_EQ(t.groups[0].mode, GroupMode::kCruise);
}

TEST(SwarmGuidance, NonFiniteOwnStateGivesStatusAndFiniteCommand) {
  const SwarmGuidance sg(five_uav_spec());
  World w = world_at(sg.spec(), 100.0, Eigen::Vector3d(800, 10, 0));
  w.agents[2].state.p_W.x() = std::nan("");
  const StepInput in{0, 5.0, w.agents, w.tracks};
  const GroupTable t0 = sg.initial_groups();
  const AgentOutput o = sg.command(3, t0, in);
  EXPECT_EQ(o.status, Status::kNonFiniteInput);
  EXPECT_TRUE(std::isfinite(o.command.V_c) && std::isfinite(o.command.psi_c) &&
              std::isfinite(o.command.gamma_c));
  // The others drop it from their group and fly on.
  std::vector<GuidanceEvent> ev;
  const GroupTable t = sg.update_groups(t0, in, &ev);
  ASSERT_EQ(t.groups.size(), 1U);
  EXPECT_EQ(t.groups[0].members, (std::vector<AgentId>{1, 2, 4, 5}));
  for (AgentId id : {1U, 2U, 4U, 5U}) {
    const AgentOutput a = sg.command(id, t, in);
    EXPECT_EQ(a.status, Status::kOk) << id;
    EXPECT_TRUE(std::isfinite(a.command.psi_c));
  }
}

TEST(SwarmGuidance, NaNLeaderIsReplacedBySuccessor) {
  const SwarmGuidance sg(five_uav_spec());
  World w = world_at(sg.spec(), 100.0, Eigen::Vector3d(800, 10, 0));
  w.agents[0].alive = false;
  std::vector<GuidanceEvent> ev;
  const GroupTable t =
      sg.update_groups(sg.initial_groups(), StepInput{0, 5.0, w.agents, w.tracks}, &ev);
  ASSERT_EQ(t.groups.size(), 1U);
  EXPECT_EQ(t.groups[0].leader, 2U);  // nearest slot to the lost leader, lowest id on a tie
  EXPECT_TRUE(std::any_of(ev.begin(), ev.end(), [](const GuidanceEvent& e) {
    return e.type == EventType::kLeaderChanged;
  }));
  // Then the group goes on re-formed: one group_reformed with the new membership and epoch.
  const auto reformed = std::find_if(ev.begin(), ev.end(), [](const GuidanceEvent& e) {
    return e.type == EventType::kGroupReformed;
  });
  ASSERT_NE(reformed, ev.end());
  EXPECT_STREQ(to_string(reformed->type), "group_reformed");
  EXPECT_EQ(reformed->members, (std::vector<AgentId>{2, 3, 4, 5}));
  EXPECT_EQ(reformed->leader, 2U);
  EXPECT_EQ(reformed->detail, "epoch=" + std::to_string(t.groups[0].epoch));
  EXPECT_EQ(
      std::count_if(ev.begin(), ev.end(),
                    [](const GuidanceEvent& e) { return e.type == EventType::kGroupReformed; }),
      1);
}

TEST(SwarmGuidance, NaNObstacleTrackIsIgnored) {
  const SwarmGuidance sg(five_uav_spec());
  World w = world_at(sg.spec(), 500.2, Eigen::Vector3d(800, 10, 0));
  for (TrackSet& ts : w.tracks) {
    ts.tracks[0].p_W.y() = std::numeric_limits<double>::infinity();
  }
  const StepInput in{0, 25.0, w.agents, w.tracks};
  const GroupTable t = sg.update_groups(sg.initial_groups(), in, nullptr);
  ASSERT_EQ(t.groups.size(), 1U);
  EXPECT_EQ(t.groups[0].mode, GroupMode::kCruise);
  for (const AgentSnapshot& a : w.agents) {
    EXPECT_TRUE(std::isfinite(sg.command(a.id, t, in).command.psi_c));
  }
}

TEST(SwarmGuidance, BadSpecThrows) {
  SwarmSpec s = five_uav_spec();
  s.agents[1].id = 1;
  EXPECT_THROW(SwarmGuidance{s}, std::invalid_argument);
}

}  // namespace
}  // namespace skein::guidance

namespace skein::guidance {
namespace {

// A lost agent comes back as a group of its own: a new group {4} led by 4, in CRUISE, with the
// id given, inserted in id order; next_id moves past it; one agent_rejoined event. An agent still
// in a group, an unknown agent or an id in use change nothing.
TEST(SwarmGuidance, ARejoinedAgentIsAGroupOfItsOwn) {
  const SwarmGuidance g(five_uav_spec());
  GroupTable t = g.initial_groups();
  t.groups.front().members = {1, 2, 3, 5};  // 4 was lost
  std::vector<GuidanceEvent> events;
  const GroupTable back = g.rejoin(t, 4, 7, 12.5, &events);
  ASSERT_EQ(back.groups.size(), 2U);
  EXPECT_EQ(back.groups[1].id, 7U);
  EXPECT_EQ(back.groups[1].leader, 4U);
  EXPECT_EQ(back.groups[1].members, std::vector<AgentId>{4});
  EXPECT_EQ(back.groups[1].mode, GroupMode::kCruise);
  EXPECT_TRUE(back.groups[1].goal_W.allFinite());
  EXPECT_EQ(back.next_id, 8U);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].type, EventType::kRejoined);
  EXPECT_STREQ(to_string(events[0].type), "agent_rejoined");
  EXPECT_EQ(events[0].leader, 4U);
  EXPECT_DOUBLE_EQ(events[0].t, 12.5);

  events.clear();
  EXPECT_EQ(g.rejoin(back, 4, 9, 13.0, &events).groups.size(), 2U);  // already in a group
  EXPECT_EQ(g.rejoin(t, 42, 9, 13.0, &events).groups.size(), 1U);    // unknown agent
  EXPECT_EQ(g.rejoin(t, 4, 1, 13.0, &events).groups.size(), 1U);     // id 1 is taken
  EXPECT_TRUE(events.empty());
}

}  // namespace
}  // namespace skein::guidance
