// Check 8 of GUIDANCE.md §12.1 (the DG law reduces W outside the layer) and the law's edge cases.
#include "skein/guidance/dg_law.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "skein/guidance/angles.hpp"
#include "skein/guidance/collision_cone.hpp"

namespace skein::guidance {
namespace {

using Eigen::Vector3d;

Vector3d polar(double mag, double ang) {
  return Vector3d(mag * std::cos(ang), mag * std::sin(ang), 0.0);
}

// Given a single UAV in conflict, outside the boundary layer and unsaturated, when it turns at
// ω_c for one Euler step, then W = ½θ_e² decreases — for static and moving (β ≤ 0.75) obstacles.
TEST(DgLaw, OneEulerStepReducesLyapunovFunction) {
  const AvoidanceParams p;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  std::uniform_real_distribution<double> dist(80, 500);
  int checked = 0;
  for (double beta : {0.0, 0.25, 0.5, 0.75}) {
    for (int i = 0; i < 4000; ++i) {
      DgInput in;
      const double V = 20.0;
      const double psi = ang(rng);
      in.p_W = Vector3d::Zero();
      in.v_ref_W = polar(V, psi);
      in.p_obs_W = polar(dist(rng), ang(rng));
      in.v_obs_W = polar(beta * V, ang(rng));
      in.safety_radius = 40.0;
      const Vector3d v_r = in.v_ref_W - in.v_obs_W;
      const Vector3d r = in.p_obs_W - in.p_W;
      if (!analyze_cone(r, v_r, 44.0).conflict) {
        continue;
      }
      in.side = closest_side(r, v_r);
      const DgOutput o = dg_horizontal(in, p);
      if (std::abs(o.theta_e) <= p.boundary_layer || std::abs(o.rate) > 0.35) {
        continue;
      }
      const double h = 1e-3;
      DgInput next = in;
      next.p_W = in.p_W + h * in.v_ref_W;
      next.p_obs_W = in.p_obs_W + h * in.v_obs_W;
      next.v_ref_W = polar(V, psi + o.rate * h);
      const DgOutput o2 = dg_horizontal(next, p);
      EXPECT_LT(0.5 * o2.theta_e * o2.theta_e, 0.5 * o.theta_e * o.theta_e)
          << "beta=" << beta << " i=" << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);  // enough states outside the layer and unsaturated were checked
}

TEST(DgLaw, ScenarioADecisionNumbers) {
  // GUIDANCE.md §11.2: UAV 4 at d = 337 m, leader velocity (20, 0): θ_e ≈ −0.079, |ω_c| ≈ 0.071.
  DgInput in;
  in.p_W = Vector3d(506.1 - 42.43, 42.43, 0);
  in.v_ref_W = Vector3d(20, 0, 0);
  in.p_obs_W = Vector3d(800, 60, 0);
  in.side = Side::kRight;
  const DgOutput o = dg_horizontal(in, AvoidanceParams{});
  EXPECT_NEAR(o.d, 337.0, 0.5);
  EXPECT_NEAR(o.theta_e, -0.079, 0.001);
  EXPECT_NEAR(std::abs(o.rate), 0.071, 0.001);
}

TEST(DgLaw, InsideGuidanceCircleTiltsOutwardAndFlagsIntrusion) {
  AvoidanceParams p;
  DgInput in;
  in.v_ref_W = Vector3d(20, 0, 0);
  in.p_obs_W = Vector3d(42, 0, 0);  // R_p = 40 < d = 42 ≤ R_g = 44
  const DgOutput o = dg_horizontal(in, p);
  EXPECT_EQ(o.status, DgStatus::kInsideGuidanceCircle);
  EXPECT_GT(std::abs(wrap(o.theta_r_hat)), kPi / 2);  // the desired relative velocity points away
  EXPECT_TRUE(std::isfinite(o.rate));
  in.p_obs_W = Vector3d(30, 0, 0);
  EXPECT_EQ(dg_horizontal(in, p).status, DgStatus::kIntrusion);
  EXPECT_TRUE(std::isfinite(dg_horizontal(in, p).rate));
}

TEST(DgLaw, NonFiniteInputGivesStatusNotNaN) {
  DgInput in;
  in.v_ref_W = Vector3d(20, 0, 0);
  in.p_obs_W = Vector3d(std::nan(""), 0, 0);
  const DgOutput o = dg_horizontal(in, AvoidanceParams{});
  EXPECT_EQ(o.status, DgStatus::kNonFiniteInput);
  EXPECT_EQ(o.rate, 0.0);
  in.p_obs_W = Vector3d(300, 0, 0);
  in.v_ref_W = Vector3d(std::numeric_limits<double>::infinity(), 0, 0);
  EXPECT_EQ(dg_vertical(in, AvoidanceParams{}).status, DgStatus::kNonFiniteInput);
}

TEST(DgLaw, DeffFloorAvoidsSingularity) {
  DgInput in;
  in.v_ref_W = Vector3d(20, 0, 0);
  in.p_obs_W = Vector3d(44.0001, 0.0, 0);
  const DgOutput o = dg_horizontal(in, AvoidanceParams{});
  // d_eff = 1.05 R_g: M = 20 / √((46.2)² − 44²)
  EXPECT_NEAR(o.m_eff, 20.0 / std::sqrt(46.2 * 46.2 - 44.0 * 44.0), 1e-9);
}

TEST(DgLaw, VerticalChannel) {
  AvoidanceParams p;
  DgInput in;
  in.v_ref_W = Vector3d(20, 0, 0);
  in.p_obs_W = Vector3d(300, 0, -30);  // sphere 30 m below the path
  in.side = Side::kUp;                 // climb over
  const DgOutput up = dg_vertical(in, p);
  EXPECT_EQ(up.status, DgStatus::kOk);
  EXPECT_GT(up.theta_e, 0.0);
  EXPECT_GT(up.rate, 0.0);
  // Cross-track offset beyond R_g: no vertical conflict.
  in.p_obs_W = Vector3d(300, 50, 0);
  EXPECT_EQ(dg_vertical(in, p).status, DgStatus::kNoVerticalConflict);
}

}  // namespace
}  // namespace skein::guidance
