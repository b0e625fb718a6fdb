#include "skein/scenario/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "skein/guidance/formation.hpp"

namespace skein::scenario {

double rigid_turn_limit(const std::vector<guidance::AgentSpec>& agents, guidance::Side side) {
  if (agents.size() < 2) return std::numeric_limits<double>::infinity();
  const guidance::AgentSpec& leader = agents.front();
  std::vector<guidance::TurnMember> members;
  members.reserve(agents.size() - 1);
  for (std::size_t j = 1; j < agents.size(); ++j) {
    const Eigen::Vector3d rel = agents[j].slot_B - leader.slot_B;
    members.push_back(
        guidance::TurnMember{rel.x(), rel.y(), agents[j].limits.v_min, agents[j].limits.v_max});
  }
  return guidance::formation_turn_limit(members, leader.limits.v_cruise, side);
}

double available_turn_rate(const std::vector<guidance::AgentSpec>& agents) {
  if (agents.empty()) return 0.0;
  const guidance::VehicleLimits& leader = agents.front().limits;
  const double omega_eff = std::min(leader.omega_max, leader.a_lat_max / leader.v_cruise);
  return std::min({omega_eff, rigid_turn_limit(agents, guidance::Side::kLeft),
                   rigid_turn_limit(agents, guidance::Side::kRight)});
}

double feasibility_range(double r_g, double obstacle_speed, double v_cruise, double omega_avail) {
  if (omega_avail <= 0.0) return std::numeric_limits<double>::infinity();
  const double beta = obstacle_speed / v_cruise;
  const double v_r = v_cruise + obstacle_speed;
  const double reach = (1.0 + beta) * v_r / omega_avail;
  return std::sqrt(r_g * r_g + reach * reach);
}

}  // namespace skein::scenario
