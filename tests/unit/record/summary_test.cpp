#include "skein/sim/summary.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_record.hpp"

namespace skein::sim {
namespace {

using nlohmann::json;

class SummaryTest : public ::testing::Test {
 protected:
  RunRecord rec_ = testing::make_record();
  json s_ = summarize(rec_);
};

TEST_F(SummaryTest, Header) {
  EXPECT_EQ(s_["schema_version"], 1);
  EXPECT_EQ(s_["producer"], "sim");
  EXPECT_EQ(s_["scenario"]["name"], "synthetic");
  EXPECT_EQ(s_["scenario"]["hash"], "0123456789abcdef");
  EXPECT_EQ(s_["scenario"]["source"], "synthetic.yaml");
  EXPECT_EQ(s_["ticks"], 300);
  EXPECT_DOUBLE_EQ(s_["end_time_s"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(s_["dt_s"].get<double>(), 0.1);
  EXPECT_EQ(s_["events"], 8);
}

TEST_F(SummaryTest, Overall) {
  const json& o = s_["overall"];
  EXPECT_NEAR(o["min_obstacle_distance_m"].get<double>(), 30.0, 1e-9);
  EXPECT_DOUBLE_EQ(o["safety_radius_m"].get<double>(), 30.0);  // min over obstacles (40, 30)
  EXPECT_EQ(o["violations"], 27);                              // agent 2, ticks 147..173
  EXPECT_EQ(o["separation_violations"], 1);                    // tick 30
  EXPECT_NEAR(o["min_inter_agent_distance_m"].get<double>(), std::sqrt(125.0), 1e-9);
  EXPECT_NEAR(o["max_slot_error_m"].get<double>(), 1.5, 1e-9);
  EXPECT_EQ(o["all_reached_goal"], true);
  EXPECT_NEAR(o["time_to_goal_s"].get<double>(), 29.0, 1e-9);
  EXPECT_EQ(o["splits"], 1);
}

TEST_F(SummaryTest, Agents) {
  const json& a = s_["agents"];
  ASSERT_EQ(a.size(), 3u);
  const double min_d[3] = {50.0, 30.0, 70.0};
  const int viol[3] = {0, 27, 0};
  const double slot[3] = {0.0, 0.75, 1.5};
  const double goal_t[3] = {28.0, 28.5, 29.0};
  const double v_min[3] = {20.0, 20.0, 18.5};
  const double v_max[3] = {20.0, 20.0, 21.6};
  const double heading[3] = {-90.0, 0.0, 180.0};
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(a[i]["id"], i + 1);
    EXPECT_NEAR(a[i]["min_obstacle_distance_m"].get<double>(), min_d[i], 1e-9);
    EXPECT_EQ(a[i]["closest_obstacle"], 1);
    EXPECT_EQ(a[i]["violations"], viol[i]);
    EXPECT_NEAR(a[i]["max_slot_error_m"].get<double>(), slot[i], 1e-9);
    EXPECT_EQ(a[i]["reached_goal"], true);
    EXPECT_NEAR(a[i]["time_to_goal_s"].get<double>(), goal_t[i], 1e-9);
    EXPECT_DOUBLE_EQ(a[i]["v_min_mps"].get<double>(), v_min[i]);
    EXPECT_DOUBLE_EQ(a[i]["v_max_mps"].get<double>(), v_max[i]);
    EXPECT_NEAR(a[i]["final_heading_deg"].get<double>(), heading[i], 1e-9);
  }
}

TEST_F(SummaryTest, GroupsSplitsAvoidance) {
  ASSERT_EQ(s_["groups"].size(), 1u);
  EXPECT_EQ(s_["groups"][0],
            json({{"id", 4}, {"leader", 1}, {"members", {1, 2, 3}}, {"mode", "arrived"}}));

  ASSERT_EQ(s_["splits"].size(), 1u);
  const json& sp = s_["splits"][0];
  EXPECT_DOUBLE_EQ(sp["time_s"].get<double>(), 10.0);
  EXPECT_EQ(sp["parent"], 1);
  ASSERT_EQ(sp["groups"].size(), 2u);
  EXPECT_EQ(sp["groups"][0], json({{"id", 2}, {"leader", 1}, {"members", {1, 3}}, {"side", -1}}));
  EXPECT_EQ(sp["groups"][1], json({{"id", 3}, {"leader", 2}, {"members", {2}}, {"side", 1}}));

  const json& av = s_["avoidance"];
  ASSERT_EQ(av.size(), 3u);
  EXPECT_EQ(av[0]["group"], 1);
  EXPECT_DOUBLE_EQ(av[0]["start_s"].get<double>(), 9.9);
  EXPECT_DOUBLE_EQ(av[0]["end_s"].get<double>(), 10.0);
  EXPECT_EQ(av[0]["side"], -1);
  EXPECT_EQ(av[0]["commanding"], 3);
  EXPECT_DOUBLE_EQ(av[0]["omega_c_radps"].get<double>(), -0.1255);
  EXPECT_DOUBLE_EQ(av[0]["omega_lim_radps"].get<double>(), 0.1079);
  EXPECT_EQ(av[0]["decision"], "split");
  EXPECT_EQ(av[1]["group"], 2);
  EXPECT_DOUBLE_EQ(av[1]["end_s"].get<double>(), 18.0);
  EXPECT_EQ(av[1]["end_reason"], "passed");
  EXPECT_EQ(av[2]["group"], 3);
  EXPECT_TRUE(av[2]["end_s"].is_null());  // never ended
  EXPECT_EQ(av[2]["commanding"], 2);
}

TEST(Summary, MissingValuesAreNull) {
  RunRecord rec = testing::make_record();
  rec.scenario.obstacles.clear();
  for (SeparationRecord& s : rec.separations) s.obstacle_distance.clear();
  for (AgentTickRecord& r : rec.states) {
    if (r.id == 3) r.arrived = false;
  }
  const json s = summarize(rec);
  EXPECT_TRUE(s["overall"]["min_obstacle_distance_m"].is_null());
  EXPECT_TRUE(s["overall"]["safety_radius_m"].is_null());
  EXPECT_EQ(s["overall"]["violations"], 0);
  EXPECT_EQ(s["overall"]["all_reached_goal"], false);
  EXPECT_TRUE(s["overall"]["time_to_goal_s"].is_null());
  EXPECT_TRUE(s["agents"][0]["closest_obstacle"].is_null());
  EXPECT_EQ(s["agents"][2]["reached_goal"], false);
  EXPECT_TRUE(s["agents"][2]["time_to_goal_s"].is_null());
  // Agent 3 now never arrives: its speed at the zeroed ticks counts.
  EXPECT_DOUBLE_EQ(s["agents"][2]["v_min_mps"].get<double>(), 0.0);
}

TEST(Summary, LeaderChangeExclusionWindow) {
  // Agent 2's 6 m error at t = 22 s falls inside the 5 s after its leader changed at t = 20 s;
  // moved to t = 25.5 s it counts.
  RunRecord rec = testing::make_record();
  for (AgentTickRecord& r : rec.states) {
    if (r.id == 2 && r.tick == 255) r.state.p_W.y() += 6.0;
  }
  EXPECT_NEAR(summarize(rec)["agents"][1]["max_slot_error_m"].get<double>(), 6.0, 1e-9);
}

TEST(Summary, SlotErrorUsesLeaderHeading) {
  // Rotate leader 1 by 90° at one tick (t = 27 s): agent 3's slot (−20, −20) relative to it
  // becomes (20, −20) in W, so agent 3 (unchanged at p1 + (−20, −20)) is 40 m off.
  RunRecord rec = testing::make_record();
  for (AgentTickRecord& r : rec.states) {
    if (r.id == 1 && r.tick == 270) r.state.psi = guidance::kPi / 2.0;
  }
  const json s = summarize(rec);
  EXPECT_NEAR(s["agents"][2]["max_slot_error_m"].get<double>(), 40.0, 1e-9);
  EXPECT_NEAR(s["agents"][1]["max_slot_error_m"].get<double>(), 40.0, 1e-9);
}

TEST(Summary, RejectsSeparationsOfWrongSize) {
  RunRecord rec = testing::make_record();
  rec.separations[5].obstacle_distance.pop_back();
  EXPECT_THROW(summarize(rec), std::invalid_argument);
}

}  // namespace
}  // namespace skein::sim
