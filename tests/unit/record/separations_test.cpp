#include "skein/sim/separations.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_record.hpp"

namespace skein::sim {
namespace {

// Removes the folders the tests of this program wrote (test_record.hpp).
[[maybe_unused]] ::testing::Environment* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new testing::RemoveFreshPaths);

guidance::AgentSnapshot agent(guidance::AgentId id, double x, double y, double z,
                              bool alive = true) {
  guidance::AgentSnapshot a;
  a.id = id;
  a.state.p_W = Eigen::Vector3d(x, y, z);
  a.alive = alive;
  return a;
}

TEST(MeasureSeparations, HandMadeSnapshot) {
  guidance::Obstacle o1;
  o1.id = 1;
  o1.p0_W = Eigen::Vector3d(10.0, 10.0, 0.0);
  o1.v_W = Eigen::Vector3d(1.0, 0.0, 0.0);  // at t = 2: (12, 10, 0)
  guidance::Obstacle o2;
  o2.id = 7;
  o2.p0_W = Eigen::Vector3d(0.0, 0.0, 5.0);
  const std::vector<guidance::AgentSnapshot> agents = {
      agent(1, 0.0, 0.0, 0.0), agent(2, 3.0, 4.0, 0.0),
      agent(3, 0.0, 0.5, 0.0, /*alive=*/false),  // closest of all, but lost
      agent(4, 10.0, 0.0, 2.0)};

  const SeparationRecord s = measure_separations(42, 2.0, agents, {o1, o2});
  EXPECT_EQ(s.tick, 42u);
  EXPECT_DOUBLE_EQ(s.t, 2.0);
  ASSERT_EQ(s.obstacle_distance.size(), 8u);
  EXPECT_NEAR(s.obstacle_distance[0], std::sqrt(144.0 + 100.0), 1e-12);  // agent 1, obstacle 1
  EXPECT_NEAR(s.obstacle_distance[1], 5.0, 1e-12);                       // agent 1, obstacle 7
  EXPECT_NEAR(s.obstacle_distance[2], std::sqrt(81.0 + 36.0), 1e-12);    // agent 2, obstacle 1
  EXPECT_NEAR(s.obstacle_distance[3], std::sqrt(9.0 + 16.0 + 25.0), 1e-12);
  EXPECT_TRUE(std::isnan(s.obstacle_distance[4]));
  EXPECT_TRUE(std::isnan(s.obstacle_distance[5]));
  EXPECT_NEAR(s.obstacle_distance[6], std::sqrt(4.0 + 100.0 + 4.0), 1e-12);
  EXPECT_NEAR(s.obstacle_distance[7], std::sqrt(100.0 + 9.0), 1e-12);
  EXPECT_NEAR(s.min_inter_agent, 5.0, 1e-12);
  EXPECT_EQ(s.closest_a, 1u);
  EXPECT_EQ(s.closest_b, 2u);
}

TEST(MeasureSeparations, ClosestPairUsesThirdDimension) {
  // In plan view 1–2 is the closest pair; 1.5 m of altitude difference makes it 1–3.
  const std::vector<guidance::AgentSnapshot> agents = {
      agent(1, 0.0, 0.0, 0.0), agent(2, 1.0, 0.0, 3.0), agent(3, 2.0, 0.0, 0.0)};
  const SeparationRecord s = measure_separations(0, 0.0, agents, {});
  EXPECT_TRUE(s.obstacle_distance.empty());
  EXPECT_NEAR(s.min_inter_agent, 2.0, 1e-12);
  EXPECT_EQ(s.closest_a, 1u);
  EXPECT_EQ(s.closest_b, 3u);
}

TEST(MeasureSeparations, FewerThanTwoLiveAgents) {
  const SeparationRecord s =
      measure_separations(3, 0.3, {agent(1, 0.0, 0.0, 0.0), agent(2, 1.0, 0.0, 0.0, false)}, {});
  EXPECT_TRUE(std::isnan(s.min_inter_agent));
  EXPECT_EQ(s.closest_a, guidance::kNoAgent);
  EXPECT_EQ(s.closest_b, guidance::kNoAgent);
}

scenario::Scenario monitor_scenario() {
  scenario::Scenario s;
  s.min_inter_agent = 15.0;
  for (guidance::AgentId id : {1u, 2u}) {
    guidance::AgentSpec a;
    a.id = id;
    s.agents.push_back(a);
  }
  guidance::Obstacle o;
  o.id = 1;
  o.safety_radius = 40.0;
  s.obstacles = {o};
  return s;
}

SeparationRecord sep(std::uint64_t tick, double d1, double d2, double inter) {
  SeparationRecord s;
  s.tick = tick;
  s.t = 0.5 * static_cast<double>(tick);
  s.obstacle_distance = {d1, d2};
  s.min_inter_agent = inter;
  s.closest_a = 1;
  s.closest_b = 2;
  return s;
}

TEST(ViolationMonitor, EntersAndLeavesObstacleCircle) {
  ViolationMonitor m(monitor_scenario());
  EXPECT_TRUE(m.update(sep(0, 50.0, 60.0, 20.0)).empty());

  std::vector<EventRecord> ev = m.update(sep(1, 38.24, 60.0, 20.0));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].type, "violation");
  EXPECT_EQ(ev[0].agent, 1u);
  EXPECT_EQ(ev[0].tick, 1u);
  EXPECT_DOUBLE_EQ(ev[0].t, 0.5);
  EXPECT_EQ(ev[0].detail, "obstacle=1 distance_m=38.2 safety_radius_m=40");

  EXPECT_TRUE(m.update(sep(2, 36.0, 60.0, 20.0)).empty());  // still inside: no new event
  EXPECT_TRUE(m.update(sep(3, 39.9, 60.0, 20.0)).empty());

  ev = m.update(sep(4, 40.0, 60.0, 20.0));  // d == R_p is outside
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].type, "violation_end");
  EXPECT_EQ(ev[0].agent, 1u);
  EXPECT_NE(ev[0].detail.find("obstacle=1"), std::string::npos);
  EXPECT_NE(ev[0].detail.find("min_distance_m=36.0"), std::string::npos);
  EXPECT_NE(ev[0].detail.find("duration_s=1.50"), std::string::npos);

  // Re-entry is a new event; both agents at once give one event each.
  ev = m.update(sep(5, 30.0, 20.0, 20.0));
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].agent, 1u);
  EXPECT_EQ(ev[1].agent, 2u);
  EXPECT_EQ(ev[1].type, "violation");

  // A lost agent (NaN) leaves the circle.
  ev = m.update(sep(6, 30.0, std::nan(""), std::nan("")));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].type, "violation_end");
  EXPECT_EQ(ev[0].agent, 2u);
  EXPECT_NE(ev[0].detail.find("agent_lost"), std::string::npos);
}

TEST(ViolationMonitor, InterAgentSeparation) {
  ViolationMonitor m(monitor_scenario());
  EXPECT_TRUE(m.update(sep(0, 100.0, 100.0, 15.0)).empty());  // equal to the limit: fine
  std::vector<EventRecord> ev = m.update(sep(1, 100.0, 100.0, 12.34));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].type, "separation_violation");
  EXPECT_EQ(ev[0].agent, 1u);
  EXPECT_EQ(ev[0].detail, "other=2 distance_m=12.3 min_inter_agent_m=15");
  EXPECT_TRUE(m.update(sep(2, 100.0, 100.0, 10.0)).empty());
  ev = m.update(sep(3, 100.0, 100.0, 16.0));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].type, "separation_violation_end");
  EXPECT_NE(ev[0].detail.find("min_distance_m=10.0"), std::string::npos);
}

TEST(ViolationMonitor, RejectsRecordOfWrongSize) {
  ViolationMonitor m(monitor_scenario());
  SeparationRecord s = sep(0, 1.0, 2.0, 20.0);
  s.obstacle_distance.push_back(3.0);
  EXPECT_THROW(m.update(s), std::invalid_argument);
}

TEST(ViolationMonitor, SyntheticRunGivesOneEpisodeEach) {
  const RunRecord rec = testing::make_record();
  ViolationMonitor m(rec.scenario);
  std::vector<EventRecord> all;
  for (const SeparationRecord& s : rec.separations) {
    for (EventRecord& e : m.update(s)) all.push_back(std::move(e));
  }
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].type, "separation_violation");
  EXPECT_EQ(all[0].tick, 30u);
  EXPECT_EQ(all[0].agent, 1u);
  EXPECT_NE(all[0].detail.find("other=3 distance_m=11.2"), std::string::npos);
  EXPECT_EQ(all[1].type, "separation_violation_end");
  EXPECT_EQ(all[1].tick, 31u);
  EXPECT_EQ(all[2].type, "violation");
  EXPECT_EQ(all[2].agent, 2u);
  EXPECT_EQ(all[2].tick, 147u);
  EXPECT_EQ(all[3].type, "violation_end");
  EXPECT_EQ(all[3].agent, 2u);
  EXPECT_EQ(all[3].tick, 174u);
  EXPECT_NE(all[3].detail.find("min_distance_m=30.0"), std::string::npos);
}

}  // namespace
}  // namespace skein::sim
