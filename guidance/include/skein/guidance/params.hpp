// Parameter structs of the guidance core, with units and defaults (GUIDANCE.md §2.3, §4.7, §9,
// §11.1). Every struct has a free validate() that returns the list of problems (empty when OK);
// the scenario loader reports those with file and line.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "skein/guidance/types.hpp"

namespace skein::guidance {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kTinySpeed = 1e-6;  // below this a speed counts as zero [m/s]

// Airframe limits and lags (GUIDANCE.md §2.1, §2.3).
struct VehicleLimits {
  double v_cruise = 20.0;               // cruise speed [m/s]
  double v_min = 15.0;                  // minimum speed [m/s]
  double v_max = 25.0;                  // maximum speed [m/s]
  double tau_v = 1.0;                   // speed lag τ_V [s]
  double a_x_max = 3.0;                 // longitudinal acceleration limit [m/s²]
  double tau_psi = 0.5;                 // heading lag τ_ψ [s]
  double tau_gamma = 0.5;               // flight-path lag τ_γ [s]
  double omega_max = 0.35;              // heading-rate limit ω_max [rad/s]
  double a_lat_max = 7.0;               // lateral acceleration limit [m/s²]
  double gamma_max = 15.0 * kDegToRad;  // flight-path angle limit [rad]
  double q_max = 0.2;                   // flight-path rate limit [rad/s]
};

enum class ExitRule {
  kConflictCleared,  // GUIDANCE.md §6.3: ζ = 0, goal-safe or passed (default)
  kZetaOnly,  // the paper's literal Eq. 18: leave AVOID only when ζ = 0 (orbits; regression)
};

enum class AvoidanceLaw {
  kDgBoundaryLayer,  // Eq. 29 with a boundary layer (default, GUIDANCE.md §4.3)
  kHeadingHold,      // ψ_c = ψ̂ directly (GUIDANCE.md §2.2, no Lyapunov rate guarantee)
};

// Collision cone, DG law and group decision (GUIDANCE.md §3–§6).
struct AvoidanceParams {
  double eps_g = 0.10;               // guidance inflation: R_g = (1 + ε_g) R_p [-]
  double recognition_range = 300.0;  // R_rcg [m]
  double exit_margin = 1.05;         // R_exit = exit_margin · R_g [-]
  double gain_k = 0.3;               // K of Eq. 29 [1/s]
  double boundary_layer = 0.10;      // φ [rad]
  double eps_d = 0.05;               // d_0 = (1 + ε_d) R_g [-]
  double c_in = 2.0;                 // inside-circle tilt gain of §3.4 [-]
  bool split_enabled = true;         // allow the formation split of §6.3 step 5
  ExitRule exit_rule = ExitRule::kConflictCleared;
  AvoidanceLaw law = AvoidanceLaw::kDgBoundaryLayer;
  double dwell = 1.0;             // minimum time between AVOID exit and re-entry [s]
  bool vertical_enabled = false;  // allow the vertical-plane channel and plane choice of §8.1
  double altitude_floor = -std::numeric_limits<double>::infinity();  // lowest z allowed [m]
};

// R_g = (1 + ε_g) R_p: the guidance circle of an obstacle of safety radius R_p [m].
inline double guidance_radius(const AvoidanceParams& p, double safety_radius) {
  return (1.0 + p.eps_g) * safety_radius;
}

// Goal tracking u_G2 (GUIDANCE.md §7).
struct GoalParams {
  double gain_k_g = 0.5;         // pursuit gain K_g [1/s]
  double arrival_radius = 50.0;  // an agent within this range of its goal has arrived [m]
};

// Slot keeping (GUIDANCE.md §9).
struct FormationKeepingParams {
  double k_f = 0.4;     // position-error gain K_f [1/s]
  double dv_max = 5.0;  // limit on the position-error velocity |Δv| [m/s]
  double k_h = 1.5;     // heading gain K_h [1/s]
  double k_z = 0.5;     // altitude gain K_z [1/s]
};

// Agent-to-agent separation (not in the paper; docs/architecture.md, "Agent-to-agent
// separation"): another agent is a moving obstacle of protective radius R_sep, avoided with the
// collision cone and the DG law of the obstacles. The defaults never act in a shipped scenario.
struct SeparationParams {
  bool enabled = true;      // separation on
  double radius = 15.0;     // protective radius R_sep; guidance radius (1 + ε_g) R_sep [m]
  double horizon = 5.0;     // act on a conflict only when t_cpa ≤ horizon [s]
  double tie_band = 0.1;    // |σ| ≤ tie_band: both agents of the pair turn right [rad]
  bool same_group = false;  // also between members of one group (off: slot keeping holds them)

  bool operator==(const SeparationParams&) const = default;
};

struct GuidanceParams {
  AvoidanceParams avoidance;
  GoalParams goal;
  FormationKeepingParams formation;
  SeparationParams separation;
};

// One vehicle of the swarm: its id, its slot in the formation and its airframe.
struct AgentSpec {
  AgentId id = kNoAgent;
  // Slot (a forward, b left, c up) relative to the formation's first leader, in that leader's
  // body frame [m]. Slots relative to any other leader are differences of these.
  Eigen::Vector3d slot_B = Eigen::Vector3d::Zero();
  VehicleLimits limits;
};

// One formation of a swarm of several: the agents agents[first .. first + count) of the spec, led
// by agents[first], whose slots are relative to that leader. Its leader flies to goal_W; every
// member to goal_W plus its slot offset in the frame of heading.
struct FormationSpec {
  std::size_t first = 0;
  std::size_t count = 0;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();  // goal of the formation's leader [m]
  double heading = 0.0;  // heading of the slot frame used for goal offsets [rad]
};

// Everything the swarm guidance needs that does not change during a run.
struct SwarmSpec {
  std::vector<AgentSpec> agents;  // sorted by id; agents[0] leads the initial formation
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();  // goal G of the initial leader [m]
  double formation_heading = 0.0;  // heading of the slot frame used for goal offsets [rad]
  // Several formations (each its own initial group, goal and heading), in agent order, covering
  // every agent once; empty: one formation of every agent, led by agents[0], with goal_W and
  // formation_heading above.
  std::vector<FormationSpec> formations;
  GuidanceParams params;
  double dt = 0.01;  // guidance and integration step Δt [s]
};

std::vector<std::string> validate(const VehicleLimits& p);
std::vector<std::string> validate(const AvoidanceParams& p);
std::vector<std::string> validate(const GoalParams& p);
std::vector<std::string> validate(const FormationKeepingParams& p);
std::vector<std::string> validate(const SeparationParams& p);
std::vector<std::string> validate(const SwarmSpec& spec);

// Slots of the paper's V formation (GUIDANCE.md §9): leader 1 at the vertex, left branch
// 2, 4, …, right branch 3, 5, …; half-angle μ from the leader's rearward axis, spacing ρ
// between neighbours along a branch. Returns count slots, index i for agent id i + 1.
std::vector<Eigen::Vector3d> v_formation_slots(int count, double half_angle, double spacing);

}  // namespace skein::guidance
