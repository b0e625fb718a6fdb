// Plain value types shared by every part of the guidance core.
//
// Frames and conventions (GUIDANCE.md §1):
//   W  inertial world frame, x and y horizontal, z up.
//   ψ  heading, measured from +x towards +y (counter-clockwise positive seen from above).
//   γ  flight-path angle, positive nose-up.
//   side s = +1 means a left (counter-clockwise) turn or tangent, s = −1 a right one (Side).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace skein::guidance {

using AgentId = std::uint32_t;
using ObstacleId = std::uint32_t;
using GroupId = std::uint32_t;

inline constexpr AgentId kNoAgent = 0;        // ids start at 1 (paper numbering)
inline constexpr ObstacleId kNoObstacle = 0;  // obstacle ids start at 1

// A pass side s: +1 left (counter-clockwise), −1 right; in the vertical plane +1 up, −1 down.
enum class Side : std::int8_t { kRight = -1, kNone = 0, kLeft = 1, kDown = -1, kUp = 1 };

constexpr double sign(Side s) { return static_cast<double>(s); }  // s in the formulas: ±1 (or 0)
constexpr Side opposite(Side s) { return static_cast<Side>(-static_cast<int>(s)); }

// State X = [x, y, z, V, γ, ψ] of one point-mass UAV (paper Eq. 1, GUIDANCE.md §2).
struct VehicleState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // position in W [m]
  double V = 0.0;                                 // ground speed [m/s]
  double gamma = 0.0;                             // flight-path angle [rad]
  double psi = 0.0;                               // heading [rad], wrapped to (−π, π]
};

// Input U = [V_c, γ_c, ψ_c] to the lags of GUIDANCE.md §2.1.
struct VehicleCommand {
  double V_c = 0.0;      // commanded speed [m/s]
  double gamma_c = 0.0;  // commanded flight-path angle [rad]
  double psi_c = 0.0;    // commanded heading [rad]
};

// Velocity of a vehicle in W [m/s].
Eigen::Vector3d velocity_W(const VehicleState& x);

// A non-manoeuvring obstacle: a sphere (a circle in planar flight) moving at constant velocity.
struct Obstacle {
  ObstacleId id = 1;
  Eigen::Vector3d p0_W = Eigen::Vector3d::Zero();  // centre at t = 0 in W [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();   // constant velocity in W [m/s]
  double safety_radius = 40.0;                     // R_p [m]

  Eigen::Vector3d position_at(double t) const { return p0_W + t * v_W; }
};

// What the radar tells one agent about one obstacle at one tick (GUIDANCE.md §7).
struct ObstacleTrack {
  ObstacleId obstacle_id = kNoObstacle;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // obstacle centre in W [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // obstacle velocity in W [m/s]
  double safety_radius = 0.0;                     // R_p [m] (obstacle radius plus vehicle size)
  double range = 0.0;                             // measured range agent → obstacle [m]
  bool zeta = false;                              // recognition signal ζ: range ≤ R_rcg
};

// Everything the radar told one agent at one tick.
struct TrackSet {
  AgentId agent_id = kNoAgent;
  std::vector<ObstacleTrack> tracks;  // one per obstacle the radar reports to this agent
};

// One agent's entry in the swarm snapshot every guidance step reads.
struct AgentSnapshot {
  AgentId id = kNoAgent;
  VehicleState state;
  bool alive = true;     // false: lost (fault) or excluded; guidance ignores it
  bool arrived = false;  // reached its goal; holds position, takes no part in avoidance
};

}  // namespace skein::guidance
