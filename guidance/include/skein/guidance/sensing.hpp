// The simulated radar (GUIDANCE.md §7, DESIGN.md §1): what one agent is told about every
// obstacle at one tick. A pure function of (seed, agent, tick, obstacle), so the radar process
// and the reference simulator produce the same tracks bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "skein/guidance/types.hpp"

namespace skein::guidance {

struct RadarModel {
  double recognition_range = 300.0;  // R_rcg [m]
  double range_noise_sigma = 0.0;    // [m]
  double dropout_probability = 0.0;  // [-]
  std::uint64_t seed = 1;
};

TrackSet radar_tracks(const RadarModel& model, AgentId agent, const VehicleState& x,
                      const std::vector<Obstacle>& obstacles, std::uint64_t tick, double t);

// The same into an existing TrackSet, reusing its storage (no allocation in steady state).
void radar_tracks_into(const RadarModel& model, AgentId agent, const VehicleState& x,
                       const std::vector<Obstacle>& obstacles, std::uint64_t tick, double t,
                       TrackSet& out);

// Counter-based pseudo-random numbers (splitmix64): u ∈ [0, 1) and a standard normal.
double uniform01(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c);
double standard_normal(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c);

}  // namespace skein::guidance
