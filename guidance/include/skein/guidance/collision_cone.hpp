// Collision-cone conflict detection (GUIDANCE.md §3), tangent directions, side choice, the
// velocity-triangle heading conversion for moving obstacles, κ and the rate bound of §4.2.
// Vector forms hold in 2D (z = 0) and 3D alike.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "skein/guidance/types.hpp"

namespace skein::guidance {

inline constexpr double kTiny = 1e-9;

// What the conflict test says about one vehicle against a circle (sphere) of radius R
// (GUIDANCE.md §3.1–§3.2). Inside the circle is neither clear nor a conflict ahead: with
// R = R_p it is an intrusion, whether the vehicle closes or recedes.
enum class ConeVerdict : std::uint8_t {
  kClear = 0,  // d > R, and the straight relative path stays outside R (or recedes)
  kConflict,   // d > R, closing, and the straight relative path penetrates R
  kIntrusion,  // d ≤ R (or d < ε, LOS undefined), closing, receding or still
};

const char* to_string(ConeVerdict v);

// Relative geometry of one vehicle against one obstacle of radius R.
struct ConeResult {
  double d = 0.0;        // range |r| [m]
  double closing = 0.0;  // r·v_r [m²/s]; > 0 when closing
  double t_cpa = 0.0;    // time to closest approach (r·v_r)/|v_r|² [s]; ≤ 0 when receding
  double d_miss = 0.0;   // miss distance [m] (= d when receding)
  double alpha = 0.0;    // cone half-angle asin(R/d) [rad]; π/2 when d ≤ R
  double eta = 0.0;      // angle between r and v_r, atan2(|r × v_r|, r·v_r) ∈ [0, π]
  // The straight-path test of §3.1: t_cpa > 0 and d_miss < R (strict: grazing is no
  // conflict); true for d < ε; for |v_r| < ε, d < R. Inside R it is true when closing and
  // false when receding: use verdict to tell an intrusion from a clear path.
  bool conflict = false;
  bool inside = false;  // d ≤ R
  ConeVerdict verdict = ConeVerdict::kClear;
};

// r = p_o − p_u, v_r = v_u − v_o.
ConeResult analyze_cone(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r, double radius);

// analyze_cone() without the angles (alpha and eta left 0, no atan2 or asin): the same d,
// closing, t_cpa, d_miss, conflict, inside and verdict, for the tests that need only those.
ConeResult cone_test(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r, double radius);

// The conflict flag of analyze_cone in the polar form of Chakravarthy & Ghose (planar: uses
// x, y only): V_R < 0 and d² V_θ² < R² (V_R² + V_θ²). It shares analyze_cone's edge cases
// (d < ε: conflict; |v_r| < ε: conflict iff d < R), so for planar inputs the two agree
// everywhere, inside the circle too.
bool polar_conflict(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r, double radius);

// Planar tangent direction θ̂_r(s) = λ + s·asin(R/d) (d > R) [rad].
double tangent_angle(const Eigen::Vector3d& r, double radius, Side side);

// Closest-tangent side of a planar relative velocity: +1 if σ = wrap(θ_r − λ) ≥ 0 else −1.
Side closest_side(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r);

// Velocity-triangle conversion (GUIDANCE.md §3.3): the UAV heading ψ̂ that makes the planar
// relative velocity point along θ̂_r, for a UAV of speed V_u and an obstacle velocity v_o.
struct HeadingSolution {
  bool feasible = false;
  double psi = 0.0;    // ψ̂ [rad]
  double v_hat = 0.0;  // magnitude of the resulting relative velocity [m/s]
};
HeadingSolution heading_for_relative_direction(double theta_r_hat, double V_u,
                                               const Eigen::Vector3d& v_o);

// κ(θ_ro) = β cos θ_ro / √(1 − β² sin² θ_ro) (GUIDANCE.md §4.1); valid for β < 1.
double kappa(double beta, double theta_ro);

// Tight bound on |dθ̂_r/dt|: v_r / √(d² − R²) (GUIDANCE.md §4.2) [rad/s].
double tangent_rate_bound(double v_r, double d, double radius);

// Exact dθ̂_r/dt for a planar geometry and side s (used by tests and the exact law of §4.5).
double tangent_rate(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r, double radius, Side side);

}  // namespace skein::guidance
