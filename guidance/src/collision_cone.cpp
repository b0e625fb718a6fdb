#include "skein/guidance/collision_cone.hpp"

#include <cmath>
#include <optional>

#include <Eigen/Geometry>

#include "skein/guidance/angles.hpp"

namespace skein::guidance {
namespace {

// The edge cases of §3.2, shared by the vector and the polar form so that the two agree:
// d < ε (LOS undefined) counts as a conflict; with no relative motion (|v_r|² < ε²) the
// vehicle is in conflict iff it is inside, d < R. Empty when the general formula applies.
std::optional<bool> degenerate_conflict(double d, double v_r_squared, double radius) {
  if (d < kTiny) {
    return true;
  }
  if (v_r_squared < kTinySpeed * kTinySpeed) {
    return d < radius;
  }
  return std::nullopt;
}

ConeVerdict verdict_of(const ConeResult& c) {
  if (c.inside || c.d < kTiny) {
    return ConeVerdict::kIntrusion;
  }
  return c.conflict ? ConeVerdict::kConflict : ConeVerdict::kClear;
}

}  // namespace

const char* to_string(ConeVerdict v) {
  switch (v) {
    case ConeVerdict::kClear:
      return "clear";
    case ConeVerdict::kConflict:
      return "conflict";
    case ConeVerdict::kIntrusion:
      return "intrusion";
  }
  return "?";
}

ConeResult cone_test(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r, double radius) {
  ConeResult c;
  c.d = r.norm();
  c.closing = r.dot(v_r);
  c.inside = c.d <= radius;
  const double vr2 = v_r.squaredNorm();
  if (const std::optional<bool> edge = degenerate_conflict(c.d, vr2, radius)) {
    c.t_cpa = 0.0;
    c.d_miss = c.d < kTiny ? 0.0 : c.d;
    c.conflict = *edge;
    c.verdict = verdict_of(c);
    return c;
  }
  c.t_cpa = c.closing / vr2;
  c.d_miss = c.t_cpa > 0.0 ? r.cross(v_r).norm() / std::sqrt(vr2) : c.d;
  c.conflict = c.t_cpa > 0.0 && c.d_miss < radius;
  c.verdict = verdict_of(c);
  return c;
}

ConeResult analyze_cone(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r, double radius) {
  ConeResult c = cone_test(r, v_r, radius);
  c.eta = std::atan2(r.cross(v_r).norm(), c.closing);
  c.alpha = c.inside ? kPi / 2.0 : std::asin(radius / c.d);
  return c;
}

bool polar_conflict(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r, double radius) {
  const double d = std::hypot(r.x(), r.y());
  if (const std::optional<bool> edge =
          degenerate_conflict(d, v_r.x() * v_r.x() + v_r.y() * v_r.y(), radius)) {
    return *edge;
  }
  const double v_rad = -(r.x() * v_r.x() + r.y() * v_r.y()) / d;  // V_R = ḋ
  const double v_tan = -(r.x() * v_r.y() - r.y() * v_r.x()) / d;  // V_θ = d λ̇
  return v_rad < 0.0 && d * d * v_tan * v_tan < radius * radius * (v_rad * v_rad + v_tan * v_tan);
}

double tangent_angle(const Eigen::Vector3d& r, double radius, Side side) {
  const double d = std::hypot(r.x(), r.y());
  const double lambda = std::atan2(r.y(), r.x());
  const double alpha = d > radius ? std::asin(radius / d) : kPi / 2.0;
  return wrap(lambda + sign(side) * alpha);
}

Side closest_side(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r) {
  const double sigma = wrap(std::atan2(v_r.y(), v_r.x()) - std::atan2(r.y(), r.x()));
  return sigma >= 0.0 ? Side::kLeft : Side::kRight;
}

HeadingSolution heading_for_relative_direction(double theta_r_hat, double V_u,
                                               const Eigen::Vector3d& v_o) {
  HeadingSolution h;
  const double v_o_norm = std::hypot(v_o.x(), v_o.y());
  if (!(V_u > kTinySpeed) || !std::isfinite(theta_r_hat) || !std::isfinite(v_o_norm)) {
    return h;
  }
  if (v_o_norm < kTinySpeed) {
    h.feasible = true;
    h.psi = wrap(theta_r_hat);
    h.v_hat = V_u;
    return h;
  }
  const double theta_o = std::atan2(v_o.y(), v_o.x());
  const double theta_ro = theta_o - theta_r_hat;
  const double beta = v_o_norm / V_u;
  const double s = std::sin(theta_ro);
  const double c = std::cos(theta_ro);
  const double lam = V_u * V_u - v_o_norm * v_o_norm * s * s;  // Λ(θ̂_ro)
  if (lam < 0.0) {
    return h;
  }
  const double v_hat = -v_o_norm * c + std::sqrt(lam);  // the "+" root
  if (!(v_hat > 0.0)) {
    return h;
  }
  h.feasible = true;
  h.v_hat = v_hat;
  h.psi = wrap(theta_r_hat + std::asin(std::clamp(beta * s, -1.0, 1.0)));
  return h;
}

double kappa(double beta, double theta_ro) {
  const double s = std::sin(theta_ro);
  return beta * std::cos(theta_ro) / std::sqrt(1.0 - beta * beta * s * s);
}

double tangent_rate_bound(double v_r, double d, double radius) {
  return v_r / std::sqrt(d * d - radius * radius);
}

double tangent_rate(const Eigen::Vector3d& r, const Eigen::Vector3d& v_r, double radius,
                    Side side) {
  const double d = std::hypot(r.x(), r.y());
  const double v = std::hypot(v_r.x(), v_r.y());
  const double sigma = std::atan2(v_r.y(), v_r.x()) - std::atan2(r.y(), r.x());
  return (v / d) * (-std::sin(sigma) +
                    sign(side) * (radius / std::sqrt(d * d - radius * radius)) * std::cos(sigma));
}

}  // namespace skein::guidance
