#include "skein/guidance/sensing.hpp"

#include <cmath>

#include "skein/guidance/params.hpp"

namespace skein::guidance {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

std::uint64_t mix(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  return splitmix64(splitmix64(splitmix64(splitmix64(seed) ^ a) ^ b) ^ c);
}

}  // namespace

double uniform01(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  return static_cast<double>(mix(seed, a, b, c) >> 11U) * 0x1.0p-53;
}

double standard_normal(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  // Box–Muller on two independent uniforms.
  const double u1 = 1.0 - uniform01(seed, a, b, c * 2U);  // (0, 1]
  const double u2 = uniform01(seed, a, b, c * 2U + 1U);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

TrackSet radar_tracks(const RadarModel& model, AgentId agent, const VehicleState& x,
                      const std::vector<Obstacle>& obstacles, std::uint64_t tick, double t) {
  TrackSet set;
  radar_tracks_into(model, agent, x, obstacles, tick, t, set);
  return set;
}

void radar_tracks_into(const RadarModel& model, AgentId agent, const VehicleState& x,
                       const std::vector<Obstacle>& obstacles, std::uint64_t tick, double t,
                       TrackSet& set) {
  set.agent_id = agent;
  set.tracks.clear();
  for (const Obstacle& o : obstacles) {
    const std::uint64_t stream = (static_cast<std::uint64_t>(agent) << 20U) ^ o.id;
    if (model.dropout_probability > 0.0 &&
        uniform01(model.seed, 1U, stream, tick) < model.dropout_probability) {
      continue;
    }
    ObstacleTrack tr;
    tr.obstacle_id = o.id;
    tr.v_W = o.v_W;
    tr.safety_radius = o.safety_radius;
    const Eigen::Vector3d p_true = o.position_at(t);
    const Eigen::Vector3d los = p_true - x.p_W;
    const double range_true = los.norm();
    tr.range = range_true;
    tr.p_W = p_true;
    if (model.range_noise_sigma > 0.0 && range_true > 0.0) {
      tr.range = std::max(0.0, range_true + model.range_noise_sigma *
                                                standard_normal(model.seed, 2U, stream, tick));
      const Eigen::Vector3d unit = los / range_true;
      tr.p_W = x.p_W + tr.range * unit;  // noisy range along the true bearing
    }
    tr.zeta = tr.range <= model.recognition_range;
    set.tracks.push_back(tr);
  }
}

}  // namespace skein::guidance
