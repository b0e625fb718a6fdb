#include "skein/guidance/formation.hpp"

#include <algorithm>
#include <cmath>

#include "skein/guidance/angles.hpp"

namespace skein::guidance {

double formation_turn_limit(const std::vector<TurnMember>& members, double v_leader, Side side) {
  const double s = side == Side::kRight ? -1.0 : 1.0;
  double limit = kNoLimit;
  for (const TurnMember& m : members) {
    const double rho2 = m.a * m.a + m.b * m.b;
    if (rho2 < 1e-12) {
      continue;  // the leader itself
    }
    const double sb = s * m.b;
    // Upper bound: V_j ≤ V_max.
    const double up_disc =
        m.b * m.b * v_leader * v_leader + rho2 * (m.v_max * m.v_max - v_leader * v_leader);
    const double omega_up = up_disc >= 0.0 ? (sb * v_leader + std::sqrt(up_disc)) / rho2 : 0.0;
    limit = std::min(limit, std::max(0.0, omega_up));
    // Lower bound: V_j ≥ V_min, only for members on the inside of the turn.
    if (sb > 0.0) {
      const double lo_disc =
          m.b * m.b * v_leader * v_leader - rho2 * (v_leader * v_leader - m.v_min * m.v_min);
      if (lo_disc >= 0.0) {
        limit = std::min(limit, std::max(0.0, (sb * v_leader - std::sqrt(lo_disc)) / rho2));
      }
    }
  }
  return limit;
}

double omega_lim_outer(double v_leader, double v_max, double half_angle, double rho_t) {
  const double s = std::sin(half_angle);
  return (-v_leader * s +
          std::sqrt(v_leader * v_leader * s * s + v_max * v_max - v_leader * v_leader)) /
         rho_t;
}

double omega_lim_inner(double v_leader, double v_min, double half_angle, double rho_t) {
  const double c = std::cos(half_angle);
  if (v_leader * c >= v_min) {
    return kNoLimit;
  }
  return (v_leader * std::sin(half_angle) -
          std::sqrt(v_min * v_min - v_leader * v_leader * c * c)) /
         rho_t;
}

double rigid_turn_speed(const TurnMember& m, double v_leader, double omega) {
  return std::hypot(v_leader - omega * m.b, omega * m.a);
}

Eigen::Vector3d slot_position(const Eigen::Vector3d& p_leader_W, double psi_leader,
                              const Eigen::Vector3d& slot_L) {
  const double c = std::cos(psi_leader);
  const double s = std::sin(psi_leader);
  return Eigen::Vector3d(p_leader_W.x() + c * slot_L.x() - s * slot_L.y(),
                         p_leader_W.y() + s * slot_L.x() + c * slot_L.y(),
                         p_leader_W.z() + slot_L.z());
}

SlotOutput keep_slot(const SlotInput& in, const FormationKeepingParams& p,
                     const VehicleLimits& limits) {
  SlotOutput o;
  const double c = std::cos(in.leader.psi);
  const double s = std::sin(in.leader.psi);
  const Eigen::Vector2d arm(c * in.slot_L.x() - s * in.slot_L.y(),
                            s * in.slot_L.x() + c * in.slot_L.y());
  o.slot_W = Eigen::Vector3d(in.leader.p_W.x() + arm.x(), in.leader.p_W.y() + arm.y(),
                             in.leader.p_W.z() + in.slot_L.z());
  // Rigid-body slot velocity: v_L + ω_L ẑ × arm.
  const Eigen::Vector2d v_slot(in.leader_v_W.x() - in.leader_rate * arm.y(),
                               in.leader_v_W.y() + in.leader_rate * arm.x());
  Eigen::Vector2d dv = p.k_f * (o.slot_W.head<2>() - in.self.p_W.head<2>());
  const double dv_norm = dv.norm();
  if (dv_norm > p.dv_max && dv_norm > 0.0) {
    dv *= p.dv_max / dv_norm;
  }
  const Eigen::Vector2d v_cmd = v_slot + dv;
  const double psi_d = v_cmd.squaredNorm() > 0.0 ? std::atan2(v_cmd.y(), v_cmd.x()) : in.self.psi;
  const double err = wrap(psi_d - in.self.psi);
  o.omega = clamp_abs(in.leader_rate + p.k_h * err, limits.omega_max);
  const double cos_g = std::max(std::cos(in.self.gamma), 0.1);
  o.V_c = std::clamp(v_cmd.norm() * std::cos(err) / cos_g, limits.v_min, limits.v_max);
  const double v_self = std::max(in.self.V, kTinySpeed);
  o.gamma_c = clamp_abs(p.k_z * (o.slot_W.z() - in.self.p_W.z()) / v_self + in.leader.gamma,
                        limits.gamma_max);
  return o;
}

}  // namespace skein::guidance
