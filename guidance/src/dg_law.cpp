#include "skein/guidance/dg_law.hpp"

#include <algorithm>
#include <cmath>

#include "skein/guidance/angles.hpp"
#include "skein/guidance/collision_cone.hpp"

namespace skein::guidance {
namespace {

// Eq. 29 in one plane, with 2D vectors r = p_o − p (LOS) and v_r (relative velocity).
// radius is the guidance radius R_g in that plane, r_p the safety radius in that plane.
DgOutput planar_law(const Eigen::Vector2d& r, const Eigen::Vector2d& v_r, double fallback_angle,
                    double radius, double r_p, double beta, Side side, const AvoidanceParams& p) {
  DgOutput o;
  o.beta = beta;
  o.d = r.norm();
  const double v_rel = v_r.norm();
  o.theta_r = v_rel > kTinySpeed ? std::atan2(v_r.y(), v_r.x()) : fallback_angle;
  const double lambda = std::atan2(r.y(), r.x());
  double alpha = 0.0;
  if (o.d <= radius) {
    // Inside the inflated circle: tilt the desired relative velocity outward (§3.4).
    alpha = kPi / 2.0 + std::min(kPi / 2.0, p.c_in * (radius - o.d) / radius);
    o.status = o.d <= r_p ? DgStatus::kIntrusion : DgStatus::kInsideGuidanceCircle;
  } else {
    alpha = std::asin(radius / o.d);
  }
  o.theta_r_hat = wrap(lambda + sign(side) * alpha);
  o.theta_e = wrap(o.theta_r_hat - o.theta_r);
  const double d_eff = std::max(o.d, (1.0 + p.eps_d) * radius);
  o.m_eff = v_rel / std::sqrt(d_eff * d_eff - radius * radius);
  // Near ±π the sign of θ_e is ambiguous: keep turning towards the latched side (§10).
  const double switching =
      std::abs(o.theta_e) > kPi - 0.05 ? sign(side) : sat(o.theta_e / p.boundary_layer);
  o.rate = (1.0 + beta) * o.m_eff * switching + p.gain_k * o.theta_e;
  return o;
}

bool finite(const DgInput& in) {
  return in.p_W.allFinite() && in.v_ref_W.allFinite() && in.p_obs_W.allFinite() &&
         in.v_obs_W.allFinite() && std::isfinite(in.safety_radius) && in.safety_radius > 0.0 &&
         (in.side == Side::kLeft || in.side == Side::kRight);
}

}  // namespace

DgOutput dg_horizontal(const DgInput& in, const AvoidanceParams& p) {
  if (!finite(in)) {
    DgOutput o;
    o.status = DgStatus::kNonFiniteInput;
    return o;
  }
  const Eigen::Vector2d r = (in.p_obs_W - in.p_W).head<2>();
  const Eigen::Vector2d v_ref = in.v_ref_W.head<2>();
  const Eigen::Vector2d v_r = v_ref - in.v_obs_W.head<2>();
  const double v_u = v_ref.norm();
  const double beta = v_u > kTinySpeed ? in.v_obs_W.head<2>().norm() / v_u : 0.0;
  const double r_g = guidance_radius(p, in.safety_radius);
  const double fallback = v_u > kTinySpeed ? std::atan2(v_ref.y(), v_ref.x()) : 0.0;
  return planar_law(r, v_r, fallback, r_g, in.safety_radius, beta, in.side, p);
}

DgOutput dg_vertical(const DgInput& in, const AvoidanceParams& p) {
  if (!finite(in)) {
    DgOutput o;
    o.status = DgStatus::kNonFiniteInput;
    return o;
  }
  const Eigen::Vector2d v_ref_h = in.v_ref_W.head<2>();
  const Eigen::Vector2d xi = v_ref_h.norm() > kTinySpeed ? Eigen::Vector2d(v_ref_h.normalized())
                                                         : Eigen::Vector2d::UnitX();
  const Eigen::Vector3d r = in.p_obs_W - in.p_W;
  const Eigen::Vector2d r_h = r.head<2>();
  const double r_xi = r_h.dot(xi);
  const double h = (r_h - r_xi * xi).norm();  // cross-track offset of the obstacle
  const double r_g = guidance_radius(p, in.safety_radius);
  if (h >= r_g) {
    DgOutput o;
    o.status = DgStatus::kNoVerticalConflict;
    return o;
  }
  const double r_v = std::sqrt(r_g * r_g - h * h);
  const double r_pv = std::sqrt(std::max(0.0, in.safety_radius * in.safety_radius - h * h));
  const Eigen::Vector3d v_r = in.v_ref_W - in.v_obs_W;
  const Eigen::Vector2d r2(r_xi, r.z());
  const Eigen::Vector2d v2(v_r.head<2>().dot(xi), v_r.z());
  const double v_u = in.v_ref_W.norm();
  const double beta = v_u > kTinySpeed ? in.v_obs_W.norm() / v_u : 0.0;
  const double fallback = std::atan2(in.v_ref_W.z(), v_ref_h.norm());
  return planar_law(r2, v2, fallback, r_v, r_pv, beta, in.side, p);
}

}  // namespace skein::guidance
