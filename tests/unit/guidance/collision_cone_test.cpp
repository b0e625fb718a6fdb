// Checks 1–5 of GUIDANCE.md §12.1: cone test, tangents, heading conversion, κ, rate bound.
#include "skein/guidance/collision_cone.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "skein/guidance/angles.hpp"

namespace skein::guidance {
namespace {

using Eigen::Vector3d;

Vector3d planar(double x, double y) { return Vector3d(x, y, 0.0); }
Vector3d polar(double mag, double ang) { return planar(mag * std::cos(ang), mag * std::sin(ang)); }

TEST(Cone, StaticHeadOnIsConflict) {
  const ConeResult c = analyze_cone(planar(300, 0), planar(20, 0), 44);
  EXPECT_TRUE(c.conflict);
  EXPECT_NEAR(c.t_cpa, 15.0, 1e-12);
  EXPECT_NEAR(c.d_miss, 0.0, 1e-12);
}

TEST(Cone, LateralOffsetBeyondRadiusIsNoConflict) {
  EXPECT_FALSE(analyze_cone(planar(300, 50), planar(20, 0), 44).conflict);
  EXPECT_TRUE(analyze_cone(planar(300, 40), planar(20, 0), 44).conflict);
}

TEST(Cone, RecedingIsNoConflict) {
  const ConeResult c = analyze_cone(planar(-100, 5), planar(20, 0), 44);
  EXPECT_FALSE(c.conflict);
  EXPECT_LT(c.t_cpa, 0.0);
  EXPECT_DOUBLE_EQ(c.d_miss, c.d);
}

TEST(Cone, GrazingIsNoConflict) {
  EXPECT_FALSE(analyze_cone(planar(300, 44), planar(20, 0), 44).conflict);
}

TEST(Cone, NoRelativeMotion) {
  EXPECT_FALSE(analyze_cone(planar(100, 0), planar(0, 0), 44).conflict);
  EXPECT_TRUE(analyze_cone(planar(30, 0), planar(0, 0), 44).conflict);
}

// §3.2: inside the radius is an intrusion, never clear, whether the vehicle closes, recedes or
// holds still; outside it the verdict follows the straight-path test.
TEST(Cone, VerdictTellsIntrusionFromClear) {
  // Given a vehicle 15 m from the centre of a 40 m circle, receding
  const ConeResult receding = analyze_cone(planar(-15, 0), planar(20, 0), 40);
  // Then the path ahead is not in conflict, but the vehicle is inside: an intrusion
  EXPECT_FALSE(receding.conflict);
  EXPECT_TRUE(receding.inside);
  EXPECT_EQ(receding.verdict, ConeVerdict::kIntrusion);
  // Closing or still inside: an intrusion too (and, as before, a conflict)
  const ConeResult closing = analyze_cone(planar(15, 0), planar(20, 0), 40);
  EXPECT_TRUE(closing.conflict);
  EXPECT_EQ(closing.verdict, ConeVerdict::kIntrusion);
  const ConeResult still = analyze_cone(planar(15, 0), planar(0, 0), 40);
  EXPECT_TRUE(still.conflict);
  EXPECT_EQ(still.verdict, ConeVerdict::kIntrusion);
  EXPECT_EQ(analyze_cone(planar(40, 0), planar(20, 0), 40).verdict, ConeVerdict::kIntrusion);
  EXPECT_EQ(analyze_cone(planar(0, 0), planar(20, 0), 40).verdict, ConeVerdict::kIntrusion);
  // Outside: conflict ahead, a miss, receding, grazing, still
  EXPECT_EQ(analyze_cone(planar(300, 0), planar(20, 0), 40).verdict, ConeVerdict::kConflict);
  EXPECT_EQ(analyze_cone(planar(300, 50), planar(20, 0), 40).verdict, ConeVerdict::kClear);
  EXPECT_EQ(analyze_cone(planar(-100, 5), planar(20, 0), 40).verdict, ConeVerdict::kClear);
  EXPECT_EQ(analyze_cone(planar(300, 40), planar(20, 0), 40).verdict, ConeVerdict::kClear);
  EXPECT_EQ(analyze_cone(planar(100, 0), planar(0, 0), 40).verdict, ConeVerdict::kClear);
  EXPECT_STREQ(to_string(ConeVerdict::kClear), "clear");
  EXPECT_STREQ(to_string(ConeVerdict::kConflict), "conflict");
  EXPECT_STREQ(to_string(ConeVerdict::kIntrusion), "intrusion");
}

// The polar and the vector form agree inside the radius too, with and without relative motion
// (the polar form used to call a still vehicle inside the radius "no conflict").
TEST(Cone, PolarFormAgreesInsideTheRadiusAndWhenStill) {
  EXPECT_TRUE(polar_conflict(planar(30, 0), planar(0, 0), 44));
  EXPECT_FALSE(polar_conflict(planar(100, 0), planar(0, 0), 44));
  EXPECT_TRUE(polar_conflict(planar(0, 0), planar(20, 0), 44));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-60, 60);
  std::uniform_real_distribution<double> vel(-30, 30);
  std::uniform_int_distribution<int> kind(0, 2);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vector3d r = planar(pos(rng), pos(rng));
    const int k = kind(rng);  // 0: moving, 1: still, 2: below the speed threshold
    const Vector3d v =
        k == 0 ? planar(vel(rng), vel(rng)) : (k == 1 ? planar(0, 0) : planar(0.3e-6, -0.3e-6));
    const ConeResult c = analyze_cone(r, v, 44);
    EXPECT_EQ(c.conflict, polar_conflict(r, v, 44)) << i;
    inside += c.inside ? 1 : 0;
  }
  EXPECT_GT(inside, 500);  // the sample exercises the inside of the circle
}

// t_cpa and d_miss agree with brute-force sampling of the relative line; the angle form and
// the Chakravarthy–Ghose polar form agree with the distance form.
TEST(Cone, AgreesWithBruteForceAndOtherForms) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> pos(-400, 400);
  std::uniform_real_distribution<double> vel(-30, 30);
  int conflicts = 0;
  for (int i = 0; i < 500; ++i) {
    const Vector3d r = planar(pos(rng), pos(rng));
    const Vector3d v = planar(vel(rng), vel(rng));
    const double radius = 44.0;
    if (r.norm() <= radius) {
      continue;
    }
    const ConeResult c = analyze_cone(r, v, radius);
    // Brute force: minimise |r − v τ| over τ ≥ 0 by golden-section search.
    auto range_at = [&](double tau) { return (r - v * tau).norm(); };
    double lo = 0.0;
    double hi = 1e5;
    for (int it = 0; it < 200; ++it) {
      const double m1 = lo + (hi - lo) * 0.381966011250105;
      const double m2 = lo + (hi - lo) * 0.618033988749895;
      if (range_at(m1) < range_at(m2)) {
        hi = m2;
      } else {
        lo = m1;
      }
    }
    const double tau = 0.5 * (lo + hi);
    const double brute = (r - v * tau).norm();
    EXPECT_NEAR(c.d_miss, brute, 1e-6);
    if (c.t_cpa > 0.0) {
      EXPECT_NEAR(c.t_cpa, tau, 1e-4 * std::max(1.0, tau));
    }
    EXPECT_EQ(c.conflict, c.eta < c.alpha) << i;
    EXPECT_EQ(c.conflict, polar_conflict(r, v, radius)) << i;
    conflicts += c.conflict ? 1 : 0;
  }
  EXPECT_GT(conflicts, 10);  // the sample exercises both outcomes
}

TEST(Cone, ThreeDimensionalSphere) {
  // Passing 30 m above a sphere of radius 44: conflict; 50 m above: none.
  EXPECT_TRUE(analyze_cone(Vector3d(300, 0, -30), Vector3d(20, 0, 0), 44).conflict);
  EXPECT_FALSE(analyze_cone(Vector3d(300, 0, -50), Vector3d(20, 0, 0), 44).conflict);
}

// Check 2: flying the relative velocity along θ̂_r(±1) gives d_miss = R_g.
TEST(Tangent, RelativeVelocityAlongTangentGrazes) {
  for (double lam : {0.0, 0.7, -2.0, 3.0}) {
    for (const Side s : {Side::kLeft, Side::kRight}) {
      const Vector3d r = polar(300, lam);
      const double th = tangent_angle(r, 44, s);
      const ConeResult c = analyze_cone(r, polar(20, th), 44);
      EXPECT_NEAR(c.d_miss, 44.0, 44.0 * 1e-6);
    }
  }
}

TEST(Tangent, SideChoicePicksSmallerRotationAndTieIsLeft) {
  const Vector3d r = planar(300, 0);
  EXPECT_EQ(closest_side(r, polar(20, 0.05)), Side::kLeft);
  EXPECT_EQ(closest_side(r, polar(20, -0.05)), Side::kRight);
  EXPECT_EQ(closest_side(r, planar(20, 0)), Side::kLeft);  // exact head-on: left
  // The chosen side needs the smaller |θ_e|.
  const double th = -0.05;
  const Side s = closest_side(r, polar(20, th));
  EXPECT_LT(std::abs(wrap(tangent_angle(r, 44, s) - th)),
            std::abs(wrap(tangent_angle(r, 44, opposite(s)) - th)));
}

// Check 3: for β < 1, ψ̂ gives |v_u| = V_u and v_u − v_o along θ̂_r; β > 1 can be infeasible.
TEST(HeadingConversion, ProducesRequestedRelativeDirection) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  std::uniform_real_distribution<double> beta(0.0, 0.95);
  for (int i = 0; i < 2000; ++i) {
    const double V = 20.0;
    const Vector3d v_o = polar(beta(rng) * V, ang(rng));
    const double th = ang(rng);
    const HeadingSolution h = heading_for_relative_direction(th, V, v_o);
    ASSERT_TRUE(h.feasible);
    const Vector3d v_u = polar(V, h.psi);
    const Vector3d v_r = v_u - v_o;
    EXPECT_NEAR(v_u.norm(), V, 1e-9);
    EXPECT_NEAR(wrap(std::atan2(v_r.y(), v_r.x()) - th), 0.0, 1e-9);
    EXPECT_GT(v_r.norm(), 0.0);
    EXPECT_NEAR(v_r.norm(), h.v_hat, 1e-9);
  }
}

TEST(HeadingConversion, FasterObstacleCanBeInfeasible) {
  // β = 2, obstacle flying along the wanted relative direction: cos θ̂_ro > 0 → no solution.
  EXPECT_FALSE(heading_for_relative_direction(0.0, 20.0, planar(40, 0)).feasible);
  // |sin θ̂_ro| > 1/β: no solution either.
  EXPECT_FALSE(heading_for_relative_direction(0.0, 20.0, polar(40, kPi / 2)).feasible);
}

// Check 4: finite-difference θ̇_r/θ̇_u = 1/(1 − κ), and |κ| ≤ β.
TEST(Kappa, FiniteDifferenceIdentityAndBound) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  std::uniform_real_distribution<double> bet(0.0, 0.9);
  for (int i = 0; i < 500; ++i) {
    const double V = 20.0;
    const double beta = bet(rng);
    const Vector3d v_o = polar(beta * V, ang(rng));
    const double theta_u = ang(rng);
    const double h = 1e-6;
    auto theta_r = [&](double tu) {
      const Vector3d v = polar(V, tu) - v_o;
      return std::atan2(v.y(), v.x());
    };
    const double dr = wrap(theta_r(theta_u + h) - theta_r(theta_u - h)) / (2 * h);
    const double th_r = theta_r(theta_u);
    const double theta_ro = std::atan2(v_o.y(), v_o.x()) - th_r;
    const double k = kappa(beta, theta_ro);
    EXPECT_NEAR(dr, 1.0 / (1.0 - k), 1e-5 * std::max(1.0, std::abs(dr)));
    EXPECT_LE(std::abs(k), beta + 1e-12);
  }
}

// Check 5: |dθ̂_r/dt| ≤ v_r/√(d² − R²), with equality attained.
TEST(RateBound, BoundsTangentRateAndIsTight) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  std::uniform_real_distribution<double> dist(46, 600);
  double max_ratio = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const Vector3d r = polar(dist(rng), ang(rng));
    const Vector3d v = polar(20, ang(rng));
    for (const Side s : {Side::kLeft, Side::kRight}) {
      const double rate = tangent_rate(r, v, 44, s);
      const double bound = tangent_rate_bound(20, r.norm(), 44);
      max_ratio = std::max(max_ratio, std::abs(rate) / bound);
      ASSERT_LE(std::abs(rate) / bound, 1.0 + 1e-9);
    }
  }
  EXPECT_GT(max_ratio, 1.0 - 1e-3);
  // Exact attainment: σ chosen so that the two terms align.
  const double d = 200;
  const double a = std::atan(44 / std::sqrt(d * d - 44 * 44));
  const Vector3d r = planar(d, 0);
  const Vector3d v = polar(20, -(kPi / 2 - a));  // sin σ = −cos a, cos σ = sin a (s = +1)
  EXPECT_NEAR(std::abs(tangent_rate(r, v, 44, Side::kLeft)) / tangent_rate_bound(20, d, 44), 1.0,
              1e-6);
  // Along the exact tangent the desired direction does not move.
  EXPECT_NEAR(tangent_rate(r, polar(20, tangent_angle(r, 44, Side::kLeft)), 44, Side::kLeft), 0.0,
              1e-12);
}

// cone_test is analyze_cone without the angles: every other field the same, bit for bit, over
// random geometries and the edge cases (inside, d < ε, no relative motion, receding).
TEST(ConeTest, EqualsAnalyzeConeWithoutTheAngles) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  std::uniform_real_distribution<double> dist(0.0, 300.0);
  std::uniform_real_distribution<double> speed(0.0, 40.0);
  const auto same = [](const ConeResult& a, const ConeResult& b) {
    return a.d == b.d && a.closing == b.closing && a.t_cpa == b.t_cpa && a.d_miss == b.d_miss &&
           a.conflict == b.conflict && a.inside == b.inside && a.verdict == b.verdict;
  };
  int conflicts = 0;
  for (int i = 0; i < 20000; ++i) {
    Vector3d r = polar(dist(rng), ang(rng));
    Vector3d v = polar(speed(rng), ang(rng));
    r.z() = i % 3 == 0 ? 0.0 : 0.1 * dist(rng);
    if (i % 101 == 0) r = Vector3d(1e-12, 0, 0);  // d < ε
    if (i % 103 == 0) v = Vector3d::Zero();       // no relative motion
    const ConeResult full = analyze_cone(r, v, 44.0);
    const ConeResult test = cone_test(r, v, 44.0);
    ASSERT_TRUE(same(full, test)) << "r " << r.transpose() << " v " << v.transpose();
    EXPECT_EQ(test.alpha, 0.0);
    EXPECT_EQ(test.eta, 0.0);
    conflicts += full.conflict ? 1 : 0;
  }
  EXPECT_GT(conflicts, 1000);
}

}  // namespace
}  // namespace skein::guidance
