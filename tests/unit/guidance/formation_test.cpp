// Check 7 of GUIDANCE.md §12.1 (formation limit) and slot keeping.
#include "skein/guidance/formation.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace skein::guidance {
namespace {

constexpr double kMu = 45.0 * kDegToRad;

std::vector<TurnMember> five_v() {
  std::vector<TurnMember> m;
  for (const Eigen::Vector3d& s : v_formation_slots(5, kMu, 30.0)) {
    m.push_back(TurnMember{s.x(), s.y(), 15.0, 25.0});
  }
  return m;
}

TEST(FormationLimit, CheckValues) {
  EXPECT_NEAR(omega_lim_outer(20, 25, kMu, 60), 0.107890, 1e-6);
  EXPECT_NEAR(omega_lim_inner(20, 15, kMu, 60), 0.152369, 1e-6);
}

TEST(FormationLimit, OuterAndInnerSpeedsAtTheLimits) {
  const TurnMember outer{-60 * std::cos(kMu), 60 * std::sin(kMu), 15, 25};  // left, right turn
  const double w_out = omega_lim_outer(20, 25, kMu, 60);
  EXPECT_NEAR(rigid_turn_speed(outer, 20, -w_out), 25.0, 1e-9);
  const TurnMember inner{-60 * std::cos(kMu), -60 * std::sin(kMu), 15, 25};  // right, right turn
  const double w_in = omega_lim_inner(20, 15, kMu, 60);
  EXPECT_NEAR(rigid_turn_speed(inner, 20, -w_in), 15.0, 1e-9);
  // Slightly above the limit the outer vehicle exceeds V_max.
  EXPECT_GT(rigid_turn_speed(outer, 20, -(w_out + 1e-3)), 25.0);
}

TEST(FormationLimit, GroupLimitsOfThePaper) {
  EXPECT_NEAR(formation_turn_limit(five_v(), 20, Side::kRight), 0.107890, 1e-6);
  EXPECT_NEAR(formation_turn_limit(five_v(), 20, Side::kLeft), 0.107890, 1e-6);
  // {1,3,5} turning right: 3 and 5 are inner, V_min binds.
  std::vector<TurnMember> m135{five_v()[0], five_v()[2], five_v()[4]};
  EXPECT_NEAR(formation_turn_limit(m135, 20, Side::kRight), 0.152369, 1e-6);
  // {2,4} led by 2: right turn (4 outer) 0.2158; left turn (4 inner) 0.3047.
  const Eigen::Vector3d rel = v_formation_slots(5, kMu, 30)[3] - v_formation_slots(5, kMu, 30)[1];
  std::vector<TurnMember> m24{TurnMember{0, 0, 15, 25}, TurnMember{rel.x(), rel.y(), 15, 25}};
  EXPECT_NEAR(formation_turn_limit(m24, 20, Side::kRight), 0.2158, 1e-4);
  EXPECT_NEAR(formation_turn_limit(m24, 20, Side::kLeft), 0.3047, 1e-4);
  EXPECT_EQ(formation_turn_limit({TurnMember{0, 0, 15, 25}}, 20, Side::kLeft), kNoLimit);
}

TEST(FormationLimit, RelationHoldsOnRandomGroups) {
  // At the limit some member is exactly at V_min or V_max; below it, all are within.
  for (int n = 2; n <= 9; ++n) {
    std::vector<TurnMember> m;
    for (const Eigen::Vector3d& s : v_formation_slots(n, kMu, 30.0)) {
      m.push_back(TurnMember{s.x(), s.y(), 15.0, 25.0});
    }
    for (const Side side : {Side::kLeft, Side::kRight}) {
      const double w = formation_turn_limit(m, 20, side);
      double vmin = 1e9;
      double vmax = 0;
      for (const TurnMember& t : m) {
        vmin = std::min(vmin, rigid_turn_speed(t, 20, sign(side) * w));
        vmax = std::max(vmax, rigid_turn_speed(t, 20, sign(side) * w));
        EXPECT_LE(rigid_turn_speed(t, 20, sign(side) * 0.99 * w), 25.0 + 1e-9);
        EXPECT_GE(rigid_turn_speed(t, 20, sign(side) * 0.99 * w), 15.0 - 1e-9);
      }
      EXPECT_TRUE(std::abs(vmin - 15.0) < 1e-9 || std::abs(vmax - 25.0) < 1e-9) << n;
    }
  }
}

TEST(VSlots, PaperNumbering) {
  const std::vector<Eigen::Vector3d> s = v_formation_slots(5, kMu, 30.0);
  ASSERT_EQ(s.size(), 5U);
  EXPECT_NEAR(s[1].x(), -21.2132, 1e-4);  // UAV 2: left branch
  EXPECT_NEAR(s[1].y(), 21.2132, 1e-4);
  EXPECT_NEAR(s[2].y(), -21.2132, 1e-4);  // UAV 3: right branch
  EXPECT_NEAR(s[3].y(), 42.4264, 1e-4);   // UAV 4: leftmost
  EXPECT_NEAR(s[4].y(), -42.4264, 1e-4);  // UAV 5: rightmost
}

TEST(SlotKeeping, InSlotFollowerMatchesRigidBodyMotion) {
  SlotInput in;
  in.leader.V = 20;
  in.leader_v_W = Eigen::Vector3d(20, 0, 0);
  in.leader_rate = -0.1;
  in.slot_L = Eigen::Vector3d(-42.4264, 42.4264, 0);
  in.self.p_W = slot_position(in.leader.p_W, 0, in.slot_L);
  // In a right turn the left (outer) follower must fly faster: V = |v_L + ω ẑ × arm|.
  const double v_expected = std::hypot(20 - (-0.1) * 42.4264, -0.1 * -42.4264);
  in.self.psi = std::atan2(-0.1 * -42.4264, 20 + 0.1 * 42.4264);
  in.self.V = v_expected;
  const SlotOutput o = keep_slot(in, FormationKeepingParams{}, VehicleLimits{});
  EXPECT_NEAR(o.V_c, v_expected, 1e-9);
  EXPECT_NEAR(o.omega, -0.1, 1e-9);
  EXPECT_NEAR((o.slot_W - in.self.p_W).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace skein::guidance
