// Agent-to-agent separation (beyond the paper, which has no inter-agent avoidance; the law, its
// activation and the side rule: docs/architecture.md, "Agent-to-agent separation").
//
// Another agent is a moving obstacle of protective radius R_sep. The collision cone of
// GUIDANCE.md §3 with the guidance radius R_g = (1 + ε_g) R_sep finds the conflicts; the most
// urgent one is resolved reciprocally: the pair's relative velocity is turned onto the tangent of
// the agreed side (§3.3, with the inside-circle tilt of §3.4), and each agent takes half of that
// change of relative velocity in its own velocity (all of it against an agent that has arrived
// and holds still). Everything is a pure function of the agents' snapshot, so the reference
// simulator and every distributed agent compute the same.
#pragma once

#include <span>

#include <Eigen/Core>

#include "skein/guidance/params.hpp"
#include "skein/guidance/types.hpp"

namespace skein::guidance {

// Inside R_g the desired relative velocity has at least this speed, pointing outward [m/s].
inline constexpr double kSeparationEscapeSpeed = 2.0;

// The side both agents of a pair steer to, the same for either agent of the pair: σ, the angle of
// the relative velocity from the line of sight, is computed in the frame of the lower id (r = p_hi
// − p_lo, v_r = v_lo − v_hi), whose value is the same seen from either agent. |σ| ≤ tie_band:
// right (head-on, both turn right, as ships do); otherwise the closest tangent (σ > 0: left).
// Both agents then turn their relative velocity the same way, so their changes add up instead of
// cancelling. Planar (x, y); kNone when a state is not finite.
Side separation_side(const AgentSnapshot& a, const AgentSnapshot& b, double tie_band);

// The most urgent conflict of one agent with another, and what this agent does about it.
struct SeparationThreat {
  AgentId other = kNoAgent;  // kNoAgent: no conflict within the horizon
  double t_in = 0.0;         // time until the straight relative path enters R_g; 0 inside [s]
  double d = 0.0;            // range [m]
  Side side = Side::kNone;   // separation_side() of the pair
  Eigen::Vector3d v_des_W = Eigen::Vector3d::Zero();  // desired own velocity (horizontal) [m/s]
};

// Velocity of an agent as the others see it: zero once it has arrived (it holds its position).
Eigen::Vector3d agent_velocity_W(const AgentSnapshot& a);

// The conflict of self with the smallest t_in among the alive, finite agents of `agents` (itself
// left out, and the members of `own_group` that have not arrived: slot keeping holds those
// apart): a conflict of the collision cone of radius R_g (3D), closing, with t_in ≤ horizon.
// Ties go to the first in `agents` (spec order: the lowest id). No threat when self is not
// finite, not alive or has arrived. Never throws, never allocates.
SeparationThreat separation_threat(const AgentSnapshot& self, std::span<const AgentSnapshot> agents,
                                   std::span<const AgentId> own_group, const SeparationParams& sp,
                                   const AvoidanceParams& ap);

}  // namespace skein::guidance
