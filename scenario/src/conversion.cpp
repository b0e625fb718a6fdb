// What the guidance core, the radar and the simulator take from a scenario.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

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

std::vector<ResolvedFormation> formations_of(const Scenario& s) {
  std::vector<ResolvedFormation> out;
  if (s.formations.empty()) {
    out.push_back(ResolvedFormation{s.formation, s.goal_W, 0, s.agents.size()});
    return out;
  }
  std::size_t first = 0;
  for (const ListedFormation& f : s.formations) {
    const auto count = static_cast<std::size_t>(std::max(f.formation.count, 0));
    out.push_back(ResolvedFormation{f.formation, f.goal_W, first, count});
    first += count;
  }
  return out;
}

guidance::SwarmSpec to_swarm_spec(const Scenario& s) {
  guidance::SwarmSpec spec;
  spec.agents = s.agents;
  spec.goal_W = s.goal_W;
  spec.formation_heading = s.formation.heading;
  if (!s.formations.empty()) {
    for (const ResolvedFormation& f : formations_of(s)) {
      spec.formations.push_back(
          guidance::FormationSpec{f.first, f.count, f.goal_W, f.formation.heading});
    }
  }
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
  std::vector<guidance::AgentSnapshot> snapshot;
  snapshot.reserve(s.agents.size());
  for (const ResolvedFormation& f : formations_of(s)) {
    const double c = std::cos(f.formation.heading);
    const double sn = std::sin(f.formation.heading);
    for (std::size_t i = f.first; i < f.first + f.count && i < s.agents.size(); ++i) {
      const guidance::AgentSpec& agent = s.agents[i];
      guidance::AgentSnapshot a;
      a.id = agent.id;
      const Eigen::Vector3d& slot = agent.slot_B;
      // p = leader_start + R_z(heading) (a, b) + c ẑ
      a.state.p_W =
          f.formation.leader_start_W +
          Eigen::Vector3d(c * slot.x() - sn * slot.y(), sn * slot.x() + c * slot.y(), slot.z());
      a.state.V = agent.limits.v_cruise;
      a.state.gamma = 0.0;
      a.state.psi = wrap(f.formation.heading);
      a.alive = true;
      a.arrived = false;
      snapshot.push_back(a);
    }
  }
  return snapshot;
}

}  // namespace skein::scenario
