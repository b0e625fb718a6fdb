// The closed-form limits behind the recognition-range warning (GUIDANCE.md §4.4, §5.3, §12.1).
#include "skein/scenario/feasibility.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "skein/guidance/params.hpp"

namespace skein::scenario {
namespace {

constexpr double kMu = 45.0 * guidance::kDegToRad;
constexpr double kRho = 30.0;

// The paper's V (GUIDANCE.md §9), built here so that these tests do not depend on the guidance
// library's slot function.
guidance::AgentSpec v_agent(int id) {
  guidance::AgentSpec a;
  a.id = static_cast<guidance::AgentId>(id);
  const double level = static_cast<double>(id / 2);
  const double side = id % 2 == 0 ? 1.0 : -1.0;
  a.slot_B = Eigen::Vector3d(-level * kRho * std::cos(kMu), side * level * kRho * std::sin(kMu), 0);
  return a;
}

std::vector<guidance::AgentSpec> v_group(const std::vector<int>& ids) {
  std::vector<guidance::AgentSpec> agents;
  for (const int id : ids) agents.push_back(v_agent(id));
  return agents;
}

// Rigid-turn speed of member j at signed rate ω (GUIDANCE.md §5.3).
double rigid_speed(const guidance::AgentSpec& leader, const guidance::AgentSpec& member,
                   double omega) {
  const Eigen::Vector3d rel = member.slot_B - leader.slot_B;
  const double v = leader.limits.v_cruise;
  return std::sqrt(v * v - 2.0 * rel.y() * v * omega +
                   (rel.x() * rel.x() + rel.y() * rel.y()) * omega * omega);
}

TEST(RigidTurnLimit, FiveAgentVOuterLimitBinds) {
  const std::vector<guidance::AgentSpec> v = v_group({1, 2, 3, 4, 5});
  // GUIDANCE.md §12.1: ω_lim,out(20, 25, 45°, 60 m) = 0.107890 rad/s, on both sides.
  EXPECT_NEAR(rigid_turn_limit(v, guidance::Side::kLeft), 0.107890, 1e-6);
  EXPECT_NEAR(rigid_turn_limit(v, guidance::Side::kRight), 0.107890, 1e-6);
  // At the limit of a right turn the outer vehicle (UAV 4) flies at exactly V_max.
  const double omega = -rigid_turn_limit(v, guidance::Side::kRight);
  EXPECT_NEAR(rigid_speed(v[0], v[3], omega), 25.0, 1e-9);
  EXPECT_GT(rigid_speed(v[0], v[3], omega * 1.001), 25.0);
}

TEST(RigidTurnLimit, SubgroupsOfTheSplit) {
  // {1, 3, 5} turning right: 3 and 5 are inner, ω_lim,in = 0.152369 (§5.3, §12.1).
  const std::vector<guidance::AgentSpec> right = v_group({1, 3, 5});
  EXPECT_NEAR(rigid_turn_limit(right, guidance::Side::kRight), 0.152369, 1e-6);
  EXPECT_NEAR(rigid_speed(right[0], right[2], -rigid_turn_limit(right, guidance::Side::kRight)),
              15.0, 1e-9);
  EXPECT_NEAR(rigid_turn_limit(right, guidance::Side::kLeft), 0.107890, 1e-6);
  // {2, 4} led by 2: right (4 outer) 0.2158, left (4 inner) 0.3047.
  const std::vector<guidance::AgentSpec> left = v_group({2, 4});
  EXPECT_NEAR(rigid_turn_limit(left, guidance::Side::kRight), 0.2158, 1e-4);
  EXPECT_NEAR(rigid_turn_limit(left, guidance::Side::kLeft), 0.3047, 1e-4);
}

TEST(RigidTurnLimit, SingleAgentHasNoFormationLimit) {
  EXPECT_EQ(rigid_turn_limit(v_group({1}), guidance::Side::kLeft),
            std::numeric_limits<double>::infinity());
}

TEST(RigidTurnLimit, MemberThatCannotFlyStraightAtTheLeadersSpeed) {
  std::vector<guidance::AgentSpec> v = v_group({1, 2, 3});
  v[2].limits.v_max = 19.0;  // below the leader's cruise speed of 20
  EXPECT_EQ(rigid_turn_limit(v, guidance::Side::kLeft), 0.0);
  EXPECT_EQ(available_turn_rate(v), 0.0);
  EXPECT_EQ(feasibility_range(44, 0, 20, 0.0), std::numeric_limits<double>::infinity());
}

TEST(AvailableTurnRate, SingleAgentAndFormation) {
  EXPECT_DOUBLE_EQ(available_turn_rate(v_group({1})), 0.35);  // ω_max = a_lat,max / V = 0.35
  std::vector<guidance::AgentSpec> one = v_group({1});
  one[0].limits.a_lat_max = 5.0;
  EXPECT_DOUBLE_EQ(available_turn_rate(one), 0.25);  // a_lat,max / V binds
  EXPECT_NEAR(available_turn_rate(v_group({1, 2, 3, 4, 5})), 0.107890, 1e-6);
  EXPECT_EQ(available_turn_rate({}), 0.0);
}

TEST(FeasibilityRange, GuidanceSection4Point4Numbers) {
  // R_g = 44 m, V = 20 m/s, static obstacle.
  EXPECT_NEAR(feasibility_range(44, 0, 20, 0.35), 72.1, 0.05);
  EXPECT_NEAR(feasibility_range(44, 0, 20, 0.107890), 190.5, 0.05);
  // Moving obstacle: β = 0.5, v_r = 30 m/s.
  EXPECT_NEAR(feasibility_range(44, 10, 20, 0.35), std::hypot(44.0, 1.5 * 30.0 / 0.35), 1e-9);
  // Never below R_g.
  EXPECT_GT(feasibility_range(44, 0, 20, 1e6), 44.0);
}

}  // namespace
}  // namespace skein::scenario
