// Load-time feasibility estimates behind the scenario warnings (GUIDANCE.md §4.4, §5.3).
//
// These are closed-form checks on the initial formation, used to warn about a recognition range
// that is too short; the guidance core computes the limits it actually applies in flight.
#pragma once

#include <vector>

#include "skein/guidance/params.hpp"

namespace skein::scenario {

// ω_lim,G(s) of GUIDANCE.md §5.3 [rad/s] (guidance::formation_turn_limit): the largest
// rigid-turn rate to side s (+1 left, −1 right) at which every member keeps
// V_min,j ≤ V_j ≤ V_max,j, for the formation led by agents[0] flying at V_L = its v_cruise.
// Slots are taken relative to agents[0]. +infinity for one agent.
double rigid_turn_limit(const std::vector<guidance::AgentSpec>& agents, guidance::Side side);

// ω_avail of GUIDANCE.md §2.2 and §7 [rad/s]: the leader's ω_eff = min(ω_max, a_lat,max / V_L)
// and, for a formation, the rigid-turn limits to both sides.
double available_turn_rate(const std::vector<guidance::AgentSpec>& agents);

// d_req of GUIDANCE.md §4.4 [m]: the detection range from which the DG law's command stays within
// omega_avail, d_req = √(R_g² + ((1 + β) v_r / ω_avail)²), with R_g = guidance::guidance_radius,
// β = |v_o| / V and v_r ≈ V + |v_o|. +infinity when omega_avail is 0.
double feasibility_range(double r_g, double obstacle_speed, double v_cruise, double omega_avail);

}  // namespace skein::scenario
