// Agent-to-agent separation (beyond the paper, which has no inter-agent avoidance; the law, its
// activation and the side rule: docs/architecture.md, "Agent-to-agent separation").
//
// Another agent is a moving obstacle of protective radius R_sep: the collision cone of
// GUIDANCE.md §3 with the guidance radius (1 + ε_g) R_sep finds the conflicts, the DG law of §4.3
// steers out of the most urgent one. Everything is a pure function of the agents' snapshot, so
// the reference simulator and every distributed agent compute the same.
#pragma once

#include <span>

#include "skein/guidance/dg_law.hpp"
#include "skein/guidance/params.hpp"
#include "skein/guidance/types.hpp"

namespace skein::guidance {

// The side both agents of a pair turn to, the same for either agent of the pair: σ, the angle of
// the relative velocity from the line of sight, is computed in the frame of the lower id (r = p_hi
// − p_lo, v_r = v_lo − v_hi), whose value is the same seen from either agent. |σ| ≤ tie_band:
// right (both turn right, as ships meeting head-on do); otherwise the closest tangent (σ > 0:
// left). Both agents then rotate their relative velocity the same way, so their turns add up
// instead of cancelling. Planar (x, y); kNone when a state is not finite.
Side separation_side(const AgentSnapshot& a, const AgentSnapshot& b, double tie_band);

// The most urgent conflict of one agent with another.
struct SeparationThreat {
  AgentId other = kNoAgent;  // kNoAgent: no conflict within the horizon
  double t_cpa = 0.0;        // time to closest approach [s]
  double d_miss = 0.0;       // straight-line miss distance [m]
  Side side = Side::kNone;   // separation_side() of the pair
  DgOutput dg;               // the DG command of self against other on that side
};

// Velocity of an agent as the others see it: zero once it has arrived (it holds its position).
Eigen::Vector3d agent_velocity_W(const AgentSnapshot& a);

// The conflict of self with the smallest t_cpa among the alive, finite agents of `agents` (itself
// and the ids in `ignore` left out): a conflict of the collision cone of radius (1 + ε_g) R_sep
// (3D) with t_cpa ≤ horizon. Ties go to the first in `agents` (spec order: the lowest id). No
// threat when self is not finite or has arrived. Never throws.
SeparationThreat separation_threat(const AgentSnapshot& self, std::span<const AgentSnapshot> agents,
                                   std::span<const AgentId> ignore, const SeparationParams& sp,
                                   const AvoidanceParams& ap);

}  // namespace skein::guidance
