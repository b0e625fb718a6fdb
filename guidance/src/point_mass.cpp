#include "skein/guidance/point_mass.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "skein/guidance/angles.hpp"

namespace skein::guidance {

VehicleModel::VehicleModel(const VehicleLimits& limits, double dt)
    : limits_(limits),
      dt_(dt),
      k_v_(-std::expm1(-dt / limits.tau_v)),
      k_gamma_(-std::expm1(-dt / limits.tau_gamma)),
      k_psi_(-std::expm1(-dt / limits.tau_psi)) {
  const std::vector<std::string> problems = validate(limits);
  if (!problems.empty()) {
    throw std::invalid_argument("VehicleModel: " + problems.front());
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("VehicleModel: dt = " + std::to_string(dt) + ": must be > 0");
  }
}

double VehicleModel::omega_eff(const VehicleState& x) const {
  const double v_h = x.V * std::cos(x.gamma);
  if (v_h <= kTinySpeed) {
    return limits_.omega_max;
  }
  return std::min(limits_.omega_max, limits_.a_lat_max / v_h);
}

VehicleState VehicleModel::step(const VehicleState& x, const VehicleCommand& u) const {
  if (!x.p_W.allFinite() || !std::isfinite(x.V) || !std::isfinite(x.gamma) ||
      !std::isfinite(x.psi) || !std::isfinite(u.V_c) || !std::isfinite(u.gamma_c) ||
      !std::isfinite(u.psi_c)) {
    return x;
  }
  const VehicleLimits& l = limits_;
  VehicleState n = x;
  // Position: explicit Euler with the state at the start of the step.
  const double cg = std::cos(x.gamma);
  n.p_W.x() += x.V * cg * std::cos(x.psi) * dt_;
  n.p_W.y() += x.V * cg * std::sin(x.psi) * dt_;
  n.p_W.z() += x.V * std::sin(x.gamma) * dt_;
  // Speed lag with acceleration limit, V kept in [V_min, V_max].
  const double v_c = std::clamp(u.V_c, l.v_min, l.v_max);
  const double dv = clamp_abs(k_v_ * (v_c - x.V), l.a_x_max * dt_);
  n.V = std::clamp(x.V + dv, l.v_min, l.v_max);
  // Flight-path lag with rate limit.
  const double g_c = clamp_abs(u.gamma_c, l.gamma_max);
  const double dg = clamp_abs(k_gamma_ * (g_c - x.gamma), l.q_max * dt_);
  n.gamma = x.gamma + dg;
  // Heading lag (wrapped error) with the turn-rate limit ω_eff.
  const double dpsi = clamp_abs(k_psi_ * wrap(u.psi_c - x.psi), omega_eff(x) * dt_);
  n.psi = wrap(x.psi + dpsi);
  return n;
}

double VehicleModel::heading_command_for_rate(double psi, double omega) const {
  return wrap(psi + omega * dt_ / k_psi_);
}

double VehicleModel::gamma_command_for_rate(double gamma, double gamma_rate) const {
  return clamp_abs(gamma + gamma_rate * dt_ / k_gamma_, limits_.gamma_max);
}

}  // namespace skein::guidance
