#include "skein/guidance/params.hpp"

#include <cmath>
#include <set>
#include <string>

namespace skein::guidance {
namespace {

// Appends "name = value: must be …" when the check fails.
void require(std::vector<std::string>& out, bool ok, const char* name, double value,
             const char* must) {
  if (!ok || !std::isfinite(value)) {
    out.push_back(std::string(name) + " = " + std::to_string(value) + ": must be " + must);
  }
}

}  // namespace

std::vector<std::string> validate(const VehicleLimits& p) {
  std::vector<std::string> e;
  require(e, p.v_min > 0.0, "v_min", p.v_min, "> 0");
  require(e, p.v_max >= p.v_min, "v_max", p.v_max, ">= v_min");
  require(e, p.v_cruise >= p.v_min && p.v_cruise <= p.v_max, "v_cruise", p.v_cruise,
          "within [v_min, v_max]");
  require(e, p.tau_v > 0.0, "tau_v", p.tau_v, "> 0");
  require(e, p.a_x_max > 0.0, "a_x_max", p.a_x_max, "> 0");
  require(e, p.tau_psi > 0.0, "tau_psi", p.tau_psi, "> 0");
  require(e, p.tau_gamma > 0.0, "tau_gamma", p.tau_gamma, "> 0");
  require(e, p.omega_max > 0.0, "omega_max", p.omega_max, "> 0");
  require(e, p.a_lat_max > 0.0, "a_lat_max", p.a_lat_max, "> 0");
  require(e, p.gamma_max > 0.0 && p.gamma_max < kPi / 2.0, "gamma_max", p.gamma_max, "in (0, π/2)");
  require(e, p.q_max > 0.0, "q_max", p.q_max, "> 0");
  return e;
}

std::vector<std::string> validate(const AvoidanceParams& p) {
  std::vector<std::string> e;
  require(e, p.eps_g >= 0.0 && p.eps_g <= 1.0, "eps_g", p.eps_g, "in [0, 1]");
  require(e, p.recognition_range > 0.0, "recognition_range", p.recognition_range, "> 0");
  require(e, p.exit_margin >= 1.0, "exit_margin", p.exit_margin, ">= 1");
  require(e, p.gain_k > 0.0, "gain_k", p.gain_k, "> 0");
  require(e, p.boundary_layer > 0.0 && p.boundary_layer < kPi, "boundary_layer", p.boundary_layer,
          "in (0, π)");
  require(e, p.eps_d > 0.0, "eps_d", p.eps_d, "> 0");
  require(e, p.c_in >= 0.0, "c_in", p.c_in, ">= 0");
  require(e, p.dwell >= 0.0, "dwell", p.dwell, ">= 0");
  if (std::isnan(p.altitude_floor) || p.altitude_floor == std::numeric_limits<double>::infinity()) {
    e.emplace_back("altitude_floor: must be a finite number or −∞");
  }
  return e;
}

std::vector<std::string> validate(const GoalParams& p) {
  std::vector<std::string> e;
  require(e, p.gain_k_g > 0.0, "gain_k_g", p.gain_k_g, "> 0");
  require(e, p.arrival_radius > 0.0, "arrival_radius", p.arrival_radius, "> 0");
  return e;
}

std::vector<std::string> validate(const FormationKeepingParams& p) {
  std::vector<std::string> e;
  require(e, p.k_f >= 0.0, "k_f", p.k_f, ">= 0");
  require(e, p.dv_max >= 0.0, "dv_max", p.dv_max, ">= 0");
  require(e, p.k_h > 0.0, "k_h", p.k_h, "> 0");
  require(e, p.k_z >= 0.0, "k_z", p.k_z, ">= 0");
  return e;
}

std::vector<std::string> validate(const SeparationParams& p) {
  std::vector<std::string> e;
  require(e, p.radius > 0.0, "radius", p.radius, "> 0");
  require(e, p.horizon > 0.0, "horizon", p.horizon, "> 0");
  require(e, p.tie_band >= 0.0 && p.tie_band < kPi / 2.0, "tie_band", p.tie_band, "in [0, π/2)");
  return e;
}

std::vector<std::string> validate(const SwarmSpec& spec) {
  std::vector<std::string> e;
  if (spec.agents.empty()) {
    e.emplace_back("agents: at least one agent is needed");
  }
  std::set<AgentId> ids;
  AgentId prev = kNoAgent;
  for (const AgentSpec& a : spec.agents) {
    if (a.id == kNoAgent) {
      e.emplace_back("agents: id 0 is reserved; ids start at 1");
    }
    if (!ids.insert(a.id).second) {
      e.push_back("agents: duplicate id " + std::to_string(a.id));
    }
    if (a.id < prev) {
      e.emplace_back("agents: must be sorted by id");
    }
    prev = a.id;
    if (!a.slot_B.allFinite()) {
      e.push_back("agents: slot of agent " + std::to_string(a.id) + " is not finite");
    }
    for (const std::string& m : validate(a.limits)) {
      e.push_back("agent " + std::to_string(a.id) + ": " + m);
    }
  }
  if (!spec.goal_W.allFinite()) {
    e.emplace_back("goal: not finite");
  }
  require(e, spec.dt > 0.0, "dt", spec.dt, "> 0");
  require(e, std::isfinite(spec.formation_heading), "formation_heading", spec.formation_heading,
          "finite");
  std::size_t next = 0;
  for (std::size_t f = 0; f < spec.formations.size(); ++f) {
    const FormationSpec& fs = spec.formations[f];
    const std::string which = "formations[" + std::to_string(f) + "]: ";
    if (fs.first != next || fs.count == 0) {
      e.push_back(which + "must hold the next agents in order, at least one");
    }
    next = fs.first + fs.count;
    if (!fs.goal_W.allFinite() || !std::isfinite(fs.heading)) {
      e.push_back(which + "goal or heading not finite");
    }
  }
  if (!spec.formations.empty() && next != spec.agents.size()) {
    e.emplace_back("formations: must cover every agent once, in order");
  }
  for (const std::string& m : validate(spec.params.avoidance)) {
    e.push_back("avoidance: " + m);
  }
  for (const std::string& m : validate(spec.params.goal)) {
    e.push_back("goal: " + m);
  }
  for (const std::string& m : validate(spec.params.formation)) {
    e.push_back("formation_keeping: " + m);
  }
  for (const std::string& m : validate(spec.params.separation)) {
    e.push_back("separation: " + m);
  }
  return e;
}

std::vector<Eigen::Vector3d> v_formation_slots(int count, double half_angle, double spacing) {
  std::vector<Eigen::Vector3d> slots;
  if (count <= 0) {
    return slots;
  }
  slots.reserve(static_cast<std::size_t>(count));
  slots.emplace_back(0.0, 0.0, 0.0);
  for (int i = 2; i <= count; ++i) {
    const int level = i / 2;                        // 2, 3 → 1; 4, 5 → 2; ...
    const double side = (i % 2 == 0) ? 1.0 : -1.0;  // even ids left (b > 0), odd right
    const double rho = level * spacing;
    slots.emplace_back(-rho * std::cos(half_angle), side * rho * std::sin(half_angle), 0.0);
  }
  return slots;
}

}  // namespace skein::guidance
