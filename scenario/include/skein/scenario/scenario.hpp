// A scenario file (YAML, schema version 1) loaded into plain structs.
//
// The loader reports every problem with the file, line and key that caused it and throws
// ScenarioError; it never returns a half-read scenario. Every process of a run (the reference
// simulator, each agent, the radar, the supervisor) reads the same file; scenario_hash() of the
// resolved scenario is what they compare.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "skein/guidance/params.hpp"
#include "skein/guidance/sensing.hpp"
#include "skein/guidance/types.hpp"
#include "skein/scenario/faults.hpp"
#include "skein/scenario/network.hpp"

namespace skein::scenario {

inline constexpr int kSchemaVersion = 1;

// Bounds of the loader (docs/scenario-reference.md, "Bounds"): generous for any flight the
// guidance is meant for, tight enough that no product, sum or tick count derived from them
// overflows or allocates without end. A file past one is refused naming the key, the bound and
// the value.
inline constexpr double kMaxCoordinate = 1.0e6;    // |x|, |y|, |z| of positions, slots, goals [m]
inline constexpr double kMaxSpeed = 1.0e3;         // speeds, and each velocity component [m/s]
inline constexpr double kMaxLength = 1.0e5;        // radii, spacings, separations, noise [m]
inline constexpr double kMaxRange = 1.0e6;         // ranges (recognition, link range model) [m]
inline constexpr double kMaxAcceleration = 1.0e3;  // accelerations [m/s^2]
inline constexpr double kMaxRate = 1.0e2;          // angular rates [rad/s]
inline constexpr double kMaxGain = 1.0e3;          // gains [1/s] and dimensionless gains [-]
inline constexpr double kMaxTimeConstant = 1.0e3;  // lags τ [s]
inline constexpr double kMinDt = 1.0e-4;           // time.dt_s [s]
inline constexpr std::uint64_t kMaxTicks = 10'000'000;  // last_tick(): duration_s / dt_s
// Agents × ticks: the rows of a run record (held in memory, then states.csv).
inline constexpr std::uint64_t kMaxAgentTicks = 50'000'000;
inline constexpr int kMaxObstacles = 10'000;  // entries of obstacles:

struct RadarConfig {
  double range_noise_sigma = 0.0;    // standard deviation of the range noise [m]
  double dropout_probability = 0.0;  // probability that one track of one tick is not sent [-]
  std::uint64_t seed = 1;            // seed of the noise and dropout draws
};

struct FormationConfig {
  std::string shape = "v";  // "v" (paper V) or "custom" (slots from agents[].slot_m)
  int count = 5;            // number of UAVs N
  double half_angle = 45.0 * guidance::kDegToRad;            // μ [rad]
  double spacing = 30.0;                                     // ρ [m]
  Eigen::Vector3d leader_start_W = Eigen::Vector3d::Zero();  // initial leader position [m]
  double heading = 0.0;  // initial heading of the whole formation [rad]
};

// One entry of the formations: list: a formation and the goal of its leader.
struct ListedFormation {
  FormationConfig formation;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();  // goal of this formation's leader [m]
};

struct Scenario {
  int schema_version = kSchemaVersion;
  std::string name;         // short identifier, used for default run-folder names
  std::string description;  // free text

  double dt = 0.01;               // step Δt [s]
  double duration = 180.0;        // longest flight [s]
  bool stop_when_arrived = true;  // end the run once every agent has arrived

  guidance::VehicleLimits vehicle;  // defaults for every agent
  FormationConfig formation;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();  // goal G [m]
  // Several formations (the file's formations: list, instead of formation: and goal.position_m):
  // agents numbered 1..N across them in list order. Empty for the single form. When given,
  // formation and goal_W above are copies of the first entry's (count: the first entry's too).
  std::vector<ListedFormation> formations;
  std::vector<guidance::Obstacle> obstacles;  // ids 1, 2, … in file order
  guidance::GuidanceParams guidance;
  RadarConfig radar;
  double min_inter_agent = 15.0;  // inter-agent separation below which a violation is logged [m]

  // Resolved per-agent data (one entry per agent, sorted by id): slot and airframe after the
  // per-agent overrides of the file's agents: list.
  std::vector<guidance::AgentSpec> agents;

  FaultConfig faults;     // fault injection (skein/scenario/faults.hpp): the plan and the leases
  NetworkConfig network;  // the link model (skein/scenario/network.hpp); off when not given

  std::vector<std::string> warnings;  // e.g. R_rcg below the feasibility bound (GUIDANCE.md §4.4)
  std::string source_path;            // the file it came from
};

// A problem in a scenario file. what() reads "FILE:LINE: KEY: message"; ":LINE" is left out when
// line is 0 (no line applies, e.g. a missing file) and "KEY: " when key is empty (a YAML syntax
// error). KEY is a dotted path with 0-based list indices, e.g. "obstacles[1].position_m".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, std::string key, const std::string& message);
  // A problem caused by a --set override: what() reads "FILE: --set KEY=VALUE: KEY: message".
  ScenarioError(std::string file, std::string override_text, std::string key,
                const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 when no line applies
  const std::string& key() const { return key_; }
  // The override ("KEY=VALUE", as given to --set) that caused the problem; empty otherwise.
  const std::string& override_text() const { return override_text_; }

 private:
  std::string file_;
  int line_ = 0;
  std::string key_;
  std::string override_text_;
};

// Loads and validates a scenario file. overrides are "dotted.key=value" strings (the --set
// option), applied before validation; value is parsed as YAML ("[800, 10, 0]", "false", "150").
// List elements are addressed by 0-based index ("obstacles.0.position_m"); the index one past the
// end appends a new element ("obstacles.1.position_m=[900, 0, 0]" on a file with one obstacle
// adds a second one, its other keys at their defaults). docs/scenario-reference.md has the keys.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

// Same, from text (path is used in messages only).
Scenario load_scenario_text(const std::string& text, const std::string& path,
                            const std::vector<std::string>& overrides = {});

// The resolved scenario as canonical YAML: every key, defaults filled in, user units (degrees,
// the file's key names). load_scenario_text(to_yaml(s)) reproduces s.
std::string to_yaml(const Scenario& s);

// 16 hex digits identifying the resolved scenario (a hash of to_yaml()).
std::string scenario_hash(const Scenario& s);

// The formations of a scenario with the agents each holds, agents[first .. first + count): one
// per formations: entry, or the one of formation: and goal: (every agent).
struct ResolvedFormation {
  FormationConfig formation;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  std::size_t first = 0;
  std::size_t count = 0;
};
std::vector<ResolvedFormation> formations_of(const Scenario& s);

// What the guidance core needs.
guidance::SwarmSpec to_swarm_spec(const Scenario& s);

// The radar model the scenario describes.
guidance::RadarModel radar_model(const Scenario& s);

// The last tick a run flies, ⌊duration / dt⌋ (a duration that is a whole number of steps ends on
// its own tick). The simulator and every agent process stop there: bit-identity depends on it.
std::uint64_t last_tick(const Scenario& s);

// The initial state of every agent: its formation's slots around that formation's leader_start,
// its heading, V = v_cruise.
std::vector<guidance::AgentSnapshot> initial_snapshot(const Scenario& s);

}  // namespace skein::scenario
