// V-formation geometry, the rigid-turn limit of paper Section 3 (GUIDANCE.md §5) and slot
// keeping (§9).
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "skein/guidance/params.hpp"
#include "skein/guidance/types.hpp"

namespace skein::guidance {

inline constexpr double kNoLimit = std::numeric_limits<double>::infinity();

// One member of a rigidly turning group: its slot relative to the group leader (a forward,
// b left) and its speed limits.
struct TurnMember {
  double a = 0.0;  // [m]
  double b = 0.0;  // [m]
  double v_min = 15.0;
  double v_max = 25.0;
};

// ω_lim,G(s): the largest |ω| at which every member's rigid-turn speed
// V_j² = V_L² − 2 s b_j V_L |ω| + ρ_j² ω² stays in [V_min, V_max] (closed form, §5.3).
// kNoLimit for a group with no follower.
double formation_turn_limit(const std::vector<TurnMember>& members, double v_leader, Side side);

// Closed forms of §5.3 for a symmetric V branch at distance ρ_T (tests and documentation).
double omega_lim_outer(double v_leader, double v_max, double half_angle, double rho_t);
double omega_lim_inner(double v_leader, double v_min, double half_angle, double rho_t);

// Rigid-turn speed of a member at signed rate ω (§5.2): |(V_L − ω b, ω a)|.
double rigid_turn_speed(const TurnMember& m, double v_leader, double omega);

// Slot keeping (GUIDANCE.md §9) for follower j of leader L.
struct SlotInput {
  VehicleState leader;
  Eigen::Vector3d leader_v_W = Eigen::Vector3d::Zero();  // leader velocity (0 if it holds) [m/s]
  double leader_rate = 0.0;                              // group heading rate ω_L [rad/s]
  Eigen::Vector3d slot_L = Eigen::Vector3d::Zero();      // (a, b, c) of j relative to L [m]
  VehicleState self;
};

struct SlotOutput {
  double omega = 0.0;                                // heading-rate command ω_j [rad/s]
  double V_c = 0.0;                                  // speed command [m/s]
  double gamma_c = 0.0;                              // flight-path command [rad]
  Eigen::Vector3d slot_W = Eigen::Vector3d::Zero();  // p_j* [m]
};

SlotOutput keep_slot(const SlotInput& in, const FormationKeepingParams& p,
                     const VehicleLimits& limits);

// p_L + R_z(ψ_L)(a, b) + c ẑ.
Eigen::Vector3d slot_position(const Eigen::Vector3d& p_leader_W, double psi_leader,
                              const Eigen::Vector3d& slot_L);

}  // namespace skein::guidance
