// Monte-Carlo encounters (issue: safe envelope). Each run draws one obstacle: its offset across
// the formation's path, radius, speed (β ≤ 0.5) and heading, and a recognition range above the
// feasibility bound of GUIDANCE.md §4.4; the formation of the base scenario flies through it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "skein/scenario/scenario.hpp"

namespace skein::sim {

struct MonteCarloConfig {
  int runs = 1000;
  std::uint64_t seed = 1;
  double offset_max = 120.0;  // |obstacle offset| across the leader's path ≤ this [m]
  double radius_min = 20.0;   // R_p range [m]
  double radius_max = 60.0;
  double beta_max = 0.5;            // obstacle speed ≤ β_max · V_cruise
  double range_margin_max = 250.0;  // R_rcg ∈ [f · d_req, d_req + this] [m]
  double range_factor_min = 1.0;    // f: below 1 also draws ranges under the feasibility bound
  double dt = 0.01;                 // [s]
};

struct EncounterResult {
  int run = 0;
  double offset = 0.0;             // [m]
  double radius = 0.0;             // R_p [m]
  double speed = 0.0;              // obstacle speed [m/s]
  double heading = 0.0;            // obstacle heading [rad]
  double recognition_range = 0.0;  // [m]
  double d_req = 0.0;              // feasibility bound for the whole formation [m]
  bool in_envelope = false;        // β ≤ β_max and R_rcg ≥ d_req
  bool avoided = false;            // an avoidance episode started
  bool split = false;
  bool violation = false;     // some agent closer than R_p
  double min_distance = 0.0;  // smallest agent–obstacle distance [m]
  double min_inter_agent = 0.0;
  std::uint64_t agent_steps = 0;
};

struct MonteCarloSummary {
  int runs = 0;
  int in_envelope = 0;
  int violations = 0;
  int violations_in_envelope = 0;
  int splits = 0;
  int avoided = 0;
  double min_margin_in_envelope = 0.0;  // min over envelope runs of min_distance / R_p
  std::uint64_t agent_steps = 0;
};

// Flies one encounter (deterministic in (config.seed, run)).
EncounterResult fly_encounter(const scenario::Scenario& base, const MonteCarloConfig& config,
                              int run);

MonteCarloSummary summarize(const std::vector<EncounterResult>& results);

// Writes montecarlo.csv (one row per run), summary.json and outcome_vs_offset.png into dir
// (atomically, like a run folder). Throws std::runtime_error.
void write_montecarlo_folder(const std::string& dir, const std::vector<EncounterResult>& results,
                             const MonteCarloSummary& summary, const MonteCarloConfig& config,
                             bool overwrite);

}  // namespace skein::sim
