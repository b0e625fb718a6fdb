// What the guidance core, the radar and the simulator take from a scenario.
#include <cmath>

#include "skein/guidance/params.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein::scenario {
namespace {

// wrap() of GUIDANCE.md §1: to (−π, π].
double wrap(double angle) {
  double w = std::remainder(angle, 2.0 * guidance::kPi);
  if (w <= -guidance::kPi) w += 2.0 * guidance::kPi;
  return w;
}

}  // namespace

guidance::SwarmSpec to_swarm_spec(const Scenario& s) {
  guidance::SwarmSpec spec;
  spec.agents = s.agents;
  spec.goal_W = s.goal_W;
  spec.formation_heading = s.formation.heading;
  spec.params = s.guidance;
  spec.dt = s.dt;
  return spec;
}

guidance::RadarModel radar_model(const Scenario& s) {
  guidance::RadarModel m;
  m.recognition_range = s.guidance.avoidance.recognition_range;
  m.range_noise_sigma = s.radar.range_noise_sigma;
  m.dropout_probability = s.radar.dropout_probability;
  m.seed = s.radar.seed;
  return m;
}

std::uint64_t last_tick(const Scenario& s) {
  return static_cast<std::uint64_t>(std::floor(s.duration / s.dt + 1e-9));
}

std::vector<guidance::AgentSnapshot> initial_snapshot(const Scenario& s) {
  const double c = std::cos(s.formation.heading);
  const double sn = std::sin(s.formation.heading);
  std::vector<guidance::AgentSnapshot> snapshot;
  snapshot.reserve(s.agents.size());
  for (const guidance::AgentSpec& agent : s.agents) {
    guidance::AgentSnapshot a;
    a.id = agent.id;
    const Eigen::Vector3d& slot = agent.slot_B;
    // p = leader_start + R_z(heading) (a, b) + c ẑ
    a.state.p_W =
        s.formation.leader_start_W +
        Eigen::Vector3d(c * slot.x() - sn * slot.y(), sn * slot.x() + c * slot.y(), slot.z());
    a.state.V = agent.limits.v_cruise;
    a.state.gamma = 0.0;
    a.state.psi = wrap(s.formation.heading);
    a.alive = true;
    a.arrived = false;
    snapshot.push_back(a);
  }
  return snapshot;
}

}  // namespace skein::scenario
