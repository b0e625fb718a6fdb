// What one flight leaves behind, in memory, before it is written as a run folder.
//
// The reference simulator fills a RunRecord tick by tick; the supervisor of the distributed
// system fills the same record from what it reads over DDS. Both write it with
// write_run_folder(), so the two kinds of run folders have the same files, columns and schema.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "skein/guidance/group.hpp"
#include "skein/guidance/types.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein::sim {

// One agent at one tick: the state at the start of the tick and the command computed from it.
struct AgentTickRecord {
  std::uint64_t tick = 0;
  double t = 0.0;  // sim time [s]
  guidance::AgentId id = guidance::kNoAgent;
  guidance::VehicleState state;
  guidance::VehicleCommand command;
  guidance::GroupMode mode = guidance::GroupMode::kCruise;
  guidance::GroupId group = 0;
  guidance::AgentId leader = guidance::kNoAgent;
  double omega_cmd = 0.0;  // heading-rate command behind command.psi_c [rad/s]
  bool alive = true;
  bool arrived = false;
};

// Separations at one tick.
struct SeparationRecord {
  std::uint64_t tick = 0;
  double t = 0.0;
  // obstacle_distance[a * n_obstacles + o]: distance of agent index a (scenario order) to the
  // centre of obstacle index o [m]; NaN for an agent that is not alive.
  std::vector<double> obstacle_distance;
  double min_inter_agent = 0.0;  // smallest distance between two live agents [m]
  guidance::AgentId closest_a = guidance::kNoAgent;
  guidance::AgentId closest_b = guidance::kNoAgent;
};

// One line of events.csv.
struct EventRecord {
  double t = 0.0;
  std::uint64_t tick = 0;
  std::string type;  // avoid_start, avoid_end, split, limit_clip, arrived, violation, ...
  guidance::GroupId group = 0;
  guidance::AgentId agent = guidance::kNoAgent;  // the agent concerned (violation: who)
  guidance::AgentId leader = guidance::kNoAgent;
  std::vector<guidance::AgentId> members;
  guidance::Side side = guidance::Side::kNone;
  std::string plane;  // horizontal / vertical, or empty
  guidance::AgentId commanding = guidance::kNoAgent;
  double omega_c = 0.0;
  double omega_lim = 0.0;
  guidance::GroupId parent = 0;
  std::string detail;
};

// Ticks first..last (inclusive) that are not in a distributed run's record, and why (the
// supervisor was down: nobody logged them).
struct MissingTicks {
  std::uint64_t first_tick = 0;
  std::uint64_t last_tick = 0;
  std::string why;
};

struct RunRecord {
  scenario::Scenario scenario;
  std::string scenario_hash;
  std::string producer;                       // "sim" or "supervisor"
  std::vector<AgentTickRecord> states;        // tick-major, agents in scenario order
  std::vector<SeparationRecord> separations;  // one per tick
  std::vector<EventRecord> events;            // in time order
  guidance::GroupTable final_groups;
  double end_time = 0.0;  // sim time at the end of the run [s]
  std::uint64_t ticks = 0;
  // Distributed runs only (null otherwise): the timing report of the supervisor (time mode,
  // state ages, missed deadlines, ticks/s, launch to first tick), summary.json's "timing".
  nlohmann::json timing;
  // Distributed runs only (null otherwise): the receive gates' rejections per process and
  // reason, summary.json's "rejects".
  nlohmann::json rejects;
  // Holes in the record (distributed runs only): summary.json's "missing".
  std::vector<MissingTicks> missing;
};

// The one conversion of a guidance event into its events.csv row (the simulator and the agents).
EventRecord to_record(const guidance::GuidanceEvent& e, std::uint64_t tick);

// The agents of the run in scenario order: scenario.agents, or (when the scenario lists none)
// the ids of the state records in order of first appearance.
std::vector<guidance::AgentId> agent_ids(const RunRecord& rec);

}  // namespace skein::sim
