// GUIDANCE.md §2 and check 6 of §12.1: the vehicle model and the exact lag inversion.
#include "skein/guidance/point_mass.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "skein/guidance/angles.hpp"

namespace skein::guidance {
namespace {

TEST(Wrap, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap(-kPi), kPi);
  EXPECT_NEAR(wrap(3.0 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrap(-0.2), -0.2, 1e-15);
  EXPECT_NEAR(wrap(7.0), 7.0 - 2.0 * kPi, 1e-12);
}

// Given a heading rate within limits, when the lag inversion sets ψ_c, then one step turns
// by exactly ωΔt — also across the ±π wrap (ψ = 3.1, ω > 0).
TEST(LagInversion, GivesExactHeadingIncrementAcrossWrap) {
  const VehicleModel m(VehicleLimits{}, 0.01);
  for (double psi : {0.0, 1.0, -2.5, 3.1, -3.1}) {
    for (double omega : {0.3, -0.3, 0.05, 0.0}) {
      VehicleState x;
      x.V = 20.0;
      x.psi = psi;
      const VehicleCommand u{20.0, 0.0, m.heading_command_for_rate(psi, omega)};
      const VehicleState n = m.step(x, u);
      EXPECT_NEAR(wrap(n.psi - psi), omega * 0.01, 1e-9) << "psi=" << psi << " omega=" << omega;
    }
  }
}

TEST(LagInversion, GammaIncrementExact) {
  const VehicleModel m(VehicleLimits{}, 0.01);
  VehicleState x;
  x.V = 20.0;
  x.gamma = 0.05;
  const VehicleState n = m.step(x, VehicleCommand{20.0, m.gamma_command_for_rate(0.05, 0.1), 0.0});
  EXPECT_NEAR(n.gamma - 0.05, 0.1 * 0.01, 1e-12);
}

TEST(VehicleModel, RespectsSpeedAndRateLimits) {
  const VehicleLimits l;
  const VehicleModel m(l, 0.01);
  VehicleState x;
  x.V = 20.0;
  // A huge heading error is clipped at ω_eff = min(ω_max, a_lat/V) = 0.35 rad/s.
  const VehicleState n = m.step(x, VehicleCommand{100.0, 1.0, 3.0});
  EXPECT_NEAR(n.psi, 0.35 * 0.01, 1e-12);
  EXPECT_NEAR(n.V - 20.0, l.a_x_max * 0.01, 1e-12);  // acceleration limit
  EXPECT_NEAR(n.gamma, l.q_max * 0.01, 1e-12);       // flight-path rate limit
  VehicleState slow = x;
  for (int i = 0; i < 2000; ++i) {
    slow = m.step(slow, VehicleCommand{0.0, 0.0, 0.0});
  }
  EXPECT_NEAR(slow.V, l.v_min, 1e-6);  // the lag approaches V_min, never below
}

TEST(VehicleModel, EulerPositionUpdate) {
  const VehicleModel m(VehicleLimits{}, 0.01);
  VehicleState x;
  x.V = 20.0;
  x.psi = kPi / 2.0;
  const VehicleState n = m.step(x, VehicleCommand{20.0, 0.0, kPi / 2.0});
  EXPECT_NEAR(n.p_W.x(), 0.0, 1e-12);
  EXPECT_NEAR(n.p_W.y(), 0.2, 1e-12);
}

TEST(VehicleModel, NonFiniteInputLeavesStateUnchanged) {
  const VehicleModel m(VehicleLimits{}, 0.01);
  VehicleState x;
  x.V = 20.0;
  const VehicleState n = m.step(x, VehicleCommand{20.0, 0.0, std::nan("")});
  EXPECT_EQ(n.p_W, x.p_W);
  EXPECT_TRUE(std::isfinite(n.psi));
}

TEST(VehicleModel, BadLimitsThrow) {
  VehicleLimits l;
  l.v_min = 30.0;
  EXPECT_THROW(VehicleModel(l, 0.01), std::invalid_argument);
  EXPECT_THROW(VehicleModel(VehicleLimits{}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace skein::guidance
