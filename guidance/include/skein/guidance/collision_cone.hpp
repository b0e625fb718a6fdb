// Collision-cone conflict detection (GUIDANCE.md §3), tangent directions, side choice, the
// velocity-triangle heading conversion for moving obstacles, κ and the rate bound of §4.2.
// Vector forms hold in 2D (z = 0) and 3D alike.
#pragma once

#include <Eigen/Core>

namespace skein::guidance {

inline constexpr double kTiny = 1e-9;

// Relative geometry of one vehicle against one obstacle of radius R.
struct ConeResult {
  double d = 0.0;         // range |r| [m]
  double closing = 0.0;   // r·v_r [m²/s]; > 0 when closing
  double t_cpa = 0.0;     // time to closest approach (r·v_r)/|v_r|² [s]; ≤ 0 when receding
  double d_miss = 0.0;    // miss distance [m] (= d when receding)
  double alpha = 0.0;     // cone half-angle asin(R/d) [rad]; π/2 when d ≤ R
  double eta = 0.0;       // angle between r and v_r, atan2(|r × v_r|, r·v_r) ∈ [0, π]
  bool conflict = false;  // t_cpa > 0 and d_miss < R (strict: grazing is no conflict)
  bool inside = false;    // d ≤ R
};

// r = p_o − p_u, v_r = v_u − v_o.
ConeResult analyze_cone(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r, double radius);

// The same test in the polar form of Chakravarthy & Ghose (planar: uses x, y only):
// V_R < 0 and d² V_θ² < R² (V_R² + V_θ²).
bool polar_conflict(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r, double radius);

// Planar tangent direction θ̂_r(s) = λ + s·asin(R/d) (d > R) [rad].
double tangent_angle(const Eigen::Vector3d& r, double radius, int side);

// Closest-tangent side of a planar relative velocity: +1 if σ = wrap(θ_r − λ) ≥ 0 else −1.
int closest_side(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r);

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
double tangent_rate(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r, double radius, int side);

}  // namespace skein::guidance
