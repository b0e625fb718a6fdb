// Closed-loop checks 11–14 of GUIDANCE.md §12.2 on the paper's scenarios, and the other
// scenario files flown through the reference simulator.
#include <cmath>

#include <gtest/gtest.h>

#include "sim_support.hpp"

#include "skein/guidance/angles.hpp"

namespace skein::sim::test {
namespace {

using guidance::AgentId;

const nlohmann::json* avoidance_of_group_led_by(const nlohmann::json& s, AgentId leader,
                                                const std::string& decision) {
  for (const nlohmann::json& a : s.at("avoidance")) {
    const std::string d = a.at("decision").get<std::string>();
    if (d.rfind(decision, 0) == 0) {
      for (const nlohmann::json& g : s.at("groups")) {
        if (g.at("id") == a.at("group") && g.at("leader").get<AgentId>() == leader) {
          return &a;
        }
      }
    }
  }
  return nullptr;
}

void expect_scenario_a(const Flight& f, double dt) {
  const nlohmann::json& s = f.summary;
  // Exactly one group of five throughout.
  EXPECT_TRUE(events_of(f.record, "split").empty()) << "dt=" << dt;
  ASSERT_EQ(f.record.final_groups.groups.size(), 1U);
  EXPECT_EQ(f.record.final_groups.groups[0].members.size(), 5U);
  // Decision: right turn commanded by UAV 4, |ω_c| < ω_lim.
  const std::vector<const EventRecord*> starts = events_of(f.record, "avoid_start");
  ASSERT_EQ(starts.size(), 1U) << "dt=" << dt;
  EXPECT_EQ(starts[0]->side, guidance::Side::kRight);
  EXPECT_EQ(starts[0]->commanding, 4U);
  EXPECT_LT(std::abs(starts[0]->omega_c), starts[0]->omega_lim);
  EXPECT_NEAR(starts[0]->t, 25.3, 0.2);
  // Safety: every UAV ≥ R_p, UAV 4 ≥ 0.95 R_g.
  for (AgentId id = 1; id <= 5; ++id) {
    EXPECT_GE(min_distance(s, id), 40.0) << "UAV " << id;
  }
  EXPECT_GE(min_distance(s, 4), 0.95 * 44.0);
  EXPECT_EQ(s.at("overall").at("violations").get<int>(), 0);
  EXPECT_LE(s.at("overall").at("max_slot_error_m").get<double>(), 5.0);
  for (const nlohmann::json& a : s.at("agents")) {
    EXPECT_GE(a.at("v_min_mps").get<double>(), 15.0 - 1e-9);
    EXPECT_LT(a.at("v_max_mps").get<double>(), 25.0 - 1e-6) << "no V_i reaches V_max";
  }
}

TEST(PaperScenarioA, FormationPreservedAndSafe) {
  expect_scenario_a(fly(load("paper_preserved")), 0.01);
}

TEST(PaperScenarioA, HeadingOnGoalBearingAt90s) {
  const Flight f = fly(load("paper_preserved", {"time.duration_s=90"}));
  const AgentTickRecord* leader = nullptr;
  for (const AgentTickRecord& r : f.record.states) {
    if (r.id == 1) {
      leader = &r;  // the last one: t = 90 s
    }
  }
  ASSERT_NE(leader, nullptr);
  EXPECT_NEAR(leader->t, 90.0, 1e-9);
  for (const AgentTickRecord& r : f.record.states) {
    if (r.tick == leader->tick) {
      const double bearing =
          std::atan2(0.0 - leader->state.p_W.y(), 3000.0 - leader->state.p_W.x());
      EXPECT_LT(std::abs(guidance::wrap(r.state.psi - bearing)), 5.0 * guidance::kDegToRad)
          << "UAV " << r.id;
    }
  }
}

void expect_scenario_b(const Flight& f, double dt) {
  const nlohmann::json& s = f.summary;
  ASSERT_EQ(s.at("splits").size(), 1U) << "dt=" << dt;
  const nlohmann::json& split = s.at("splits")[0];
  EXPECT_NEAR(split.at("time_s").get<double>(), 25.0, 0.2);
  const std::vector<const EventRecord*> starts = events_of(f.record, "avoid_start");
  ASSERT_FALSE(starts.empty());
  EXPECT_EQ(starts[0]->commanding, 4U);
  EXPECT_GT(std::abs(starts[0]->omega_c), 0.1079);
  const nlohmann::json* g1 = avoidance_of_group_led_by(s, 1, "preserve");
  const nlohmann::json* g2 = avoidance_of_group_led_by(s, 2, "preserve");
  ASSERT_NE(g1, nullptr);
  ASSERT_NE(g2, nullptr);
  EXPECT_EQ(g1->at("side").get<int>(), -1);
  EXPECT_EQ(g1->at("commanding").get<AgentId>(), 1U);
  EXPECT_EQ(g2->at("side").get<int>(), 1);
  EXPECT_EQ(g2->at("commanding").get<AgentId>(), 2U);
  bool saw135 = false;
  bool saw24 = false;
  for (const nlohmann::json& g : split.at("groups")) {
    const std::vector<AgentId> m = g.at("members").get<std::vector<AgentId>>();
    if (m == std::vector<AgentId>{1, 3, 5}) {
      saw135 = g.at("leader").get<AgentId>() == 1U && g.at("side").get<int>() == -1;
    }
    if (m == std::vector<AgentId>{2, 4}) {
      saw24 = g.at("leader").get<AgentId>() == 2U && g.at("side").get<int>() == 1;
    }
  }
  EXPECT_TRUE(saw135);
  EXPECT_TRUE(saw24);
  // Each subgroup flies one avoidance episode (a subgroup born outside R_rcg must not exit on ζ).
  EXPECT_EQ(events_of(f.record, "avoid_start").size(), 3U);
  for (AgentId id = 1; id <= 5; ++id) {
    EXPECT_GE(min_distance(s, id), 40.0) << "UAV " << id;
  }
  EXPECT_EQ(s.at("overall").at("violations").get<int>(), 0);
  EXPECT_LE(s.at("overall").at("max_slot_error_m").get<double>(), 5.0);
  EXPECT_GE(s.at("overall").at("min_inter_agent_distance_m").get<double>(), 20.0);
}

TEST(PaperScenarioB, SplitsIntoPaperGroupsAndIsSafe) {
  expect_scenario_b(fly(load("paper_split")), 0.01);
}

// Check 13: the decisions and safety do not change with Δt.
TEST(Robustness, DecisionsUnchangedAtOtherTimeSteps) {
  for (const char* dt : {"0.005", "0.02"}) {
    expect_scenario_a(fly(load("paper_preserved", {std::string("time.dt_s=") + dt})),
                      std::stod(dt));
    expect_scenario_b(fly(load("paper_split", {std::string("time.dt_s=") + dt})), std::stod(dt));
  }
}

// Check 14 closed-loop: the mirror splits {3,5} under UAV 3, turning right.
TEST(PaperScenarioB, MirrorSplitsRightBranch) {
  const Flight f = fly(load("paper_split_mirror"));
  const std::vector<const EventRecord*> starts = events_of(f.record, "avoid_start");
  ASSERT_FALSE(starts.empty());
  EXPECT_EQ(starts[0]->side, guidance::Side::kLeft);
  EXPECT_EQ(starts[0]->commanding, 5U);
  ASSERT_EQ(f.summary.at("splits").size(), 1U);
  bool saw35 = false;
  for (const nlohmann::json& g : f.summary.at("splits")[0].at("groups")) {
    if (g.at("members").get<std::vector<AgentId>>() == std::vector<AgentId>{3, 5}) {
      saw35 = g.at("leader").get<AgentId>() == 3U && g.at("side").get<int>() == -1;
    }
  }
  EXPECT_TRUE(saw35);
  EXPECT_EQ(f.summary.at("overall").at("violations").get<int>(), 0);
}

// Agent-to-agent separation: the groups of a split cross; with it (the default) no pair comes
// within R_sep = 15 m, without it two agents of different groups come within a few metres.
TEST(CrossingGroups, SeparationKeepsRsepBetweenGroups) {
  const Flight on = fly(load("crossing_groups"));
  ASSERT_EQ(on.summary.at("splits").size(), 1U);
  EXPECT_GE(on.summary.at("overall").at("min_inter_agent_distance_m").get<double>(), 15.0);
  EXPECT_EQ(on.summary.at("overall").at("separation_violations").get<int>(), 0);
  EXPECT_EQ(on.summary.at("overall").at("violations").get<int>(), 0);
  const Flight off = fly(load("crossing_groups", {"separation.enabled=false"}));
  EXPECT_LT(off.summary.at("overall").at("min_inter_agent_distance_m").get<double>(), 7.5);
}

// B-strict: the split is necessary.
TEST(SplitNeeded, WithoutSplittingTheFormationCollides) {
  const Flight on = fly(load("split_needed"));
  EXPECT_EQ(on.summary.at("overall").at("violations").get<int>(), 0);
  EXPECT_GE(on.summary.at("overall").at("min_obstacle_distance_m").get<double>(), 40.0);
  const Flight off = fly(load("split_needed", {"avoidance.split_enabled=false"}));
  EXPECT_GT(off.summary.at("overall").at("violations").get<int>(), 0);
  EXPECT_LT(off.summary.at("overall").at("min_obstacle_distance_m").get<double>(), 40.0);
  EXPECT_TRUE(off.summary.at("splits").empty());
  EXPECT_FALSE(events_of(off.record, "violation").empty());
}

TEST(OtherScenarios, AllSafeAndReachTheGoal) {
  for (const char* name : {"moving_obstacle", "sphere_3d", "two_obstacles", "v9"}) {
    const Flight f = fly(load(name));
    EXPECT_EQ(f.summary.at("overall").at("violations").get<int>(), 0) << name;
    EXPECT_TRUE(f.summary.at("overall").at("all_reached_goal").get<bool>()) << name;
    EXPECT_FALSE(f.summary.at("avoidance").empty()) << name;
  }
}

TEST(OtherScenarios, SphereIsAvoidedInTheVerticalPlane) {
  const Flight f = fly(load("sphere_3d"));
  const std::vector<const EventRecord*> starts = events_of(f.record, "avoid_start");
  ASSERT_EQ(starts.size(), 1U);
  EXPECT_EQ(starts[0]->plane, "vertical");
  EXPECT_EQ(starts[0]->side, guidance::Side::kUp);
  EXPECT_TRUE(f.summary.at("splits").empty());
  double z_max = 0.0;
  for (const AgentTickRecord& r : f.record.states) {
    z_max = std::max(z_max, r.state.p_W.z());
  }
  EXPECT_GT(z_max, 110.0);  // it climbed
  // Turned off, the same obstacle is avoided horizontally.
  const Flight h = fly(load("sphere_3d", {"avoidance.vertical_enabled=false"}));
  EXPECT_EQ(events_of(h.record, "avoid_start").front()->plane, "horizontal");
  EXPECT_EQ(h.summary.at("overall").at("violations").get<int>(), 0);
}

TEST(OtherScenarios, TwoObstaclesGiveTwoEpisodes) {
  const Flight f = fly(load("two_obstacles"));
  const std::vector<const EventRecord*> starts = events_of(f.record, "avoid_start");
  ASSERT_EQ(starts.size(), 2U);
  EXPECT_NE(starts[0]->detail, starts[1]->detail);  // obstacle=1, then obstacle=2
}

TEST(OtherScenarios, NineUavsSplitTheLeftBranch) {
  const Flight f = fly(load("v9"));
  ASSERT_EQ(f.summary.at("splits").size(), 1U);
  bool left = false;
  for (const nlohmann::json& g : f.summary.at("splits")[0].at("groups")) {
    if (g.at("members").get<std::vector<AgentId>>() == std::vector<AgentId>{2, 4, 6, 8}) {
      left = g.at("leader").get<AgentId>() == 2U;
    }
  }
  EXPECT_TRUE(left);
}

TEST(Determinism, SameScenarioSameTrajectoryBitForBit) {
  const Flight a = fly(load("paper_split"));
  const Flight b = fly(load("paper_split"));
  ASSERT_EQ(a.record.states.size(), b.record.states.size());
  for (std::size_t i = 0; i < a.record.states.size(); ++i) {
    ASSERT_EQ(a.record.states[i].state.p_W, b.record.states[i].state.p_W) << i;
    ASSERT_EQ(a.record.states[i].state.psi, b.record.states[i].state.psi) << i;
  }
}

}  // namespace
}  // namespace skein::sim::test
