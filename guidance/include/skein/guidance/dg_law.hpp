// The differential-geometry law (paper Eq. 29, GUIDANCE.md §4.3) with boundary layer, d_eff
// floor and the inside-circle branch, in the horizontal channel (heading rate) and in the
// vertical plane (flight-path rate, §8.1).
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "skein/guidance/params.hpp"

namespace skein::guidance {

enum class DgStatus : std::uint8_t {
  kOk = 0,
  kInsideGuidanceCircle,  // R_p < d ≤ R_g: outward-tilted branch of §3.4
  kIntrusion,             // d ≤ R_p (never expected)
  kNoVerticalConflict,    // vertical plane: cross-track offset ≥ R_g
  kNonFiniteInput,
};

struct DgInput {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();      // position of the vehicle whose command it is
  Eigen::Vector3d v_ref_W = Eigen::Vector3d::Zero();  // reference velocity (group leader's) [m/s]
  Eigen::Vector3d p_obs_W = Eigen::Vector3d::Zero();  // obstacle centre [m]
  Eigen::Vector3d v_obs_W = Eigen::Vector3d::Zero();  // obstacle velocity [m/s]
  double safety_radius = 40.0;                        // R_p [m]
  Side side = Side::kLeft;                            // s: +1 left / up, −1 right / down
};

struct DgOutput {
  double rate = 0.0;         // ω_c (horizontal) or γ̇_cmd (vertical) [rad/s]
  double theta_e = 0.0;      // error θ̂_r − θ_r, wrapped [rad]
  double theta_r = 0.0;      // current relative-velocity angle [rad]
  double theta_r_hat = 0.0;  // desired relative-velocity angle [rad]
  double m_eff = 0.0;        // rate bound M_eff [rad/s]
  double beta = 0.0;         // v_o / V_u
  double d = 0.0;            // range in the channel's plane [m]
  DgStatus status = DgStatus::kOk;
};

// Horizontal channel: planar (x, y) projections, radius R_g = (1 + ε_g) R_p.
DgOutput dg_horizontal(const DgInput& in, const AvoidanceParams& p);

// Vertical channel: the vertical plane containing v_ref's horizontal direction.
DgOutput dg_vertical(const DgInput& in, const AvoidanceParams& p);

}  // namespace skein::guidance
