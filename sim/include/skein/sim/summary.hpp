// summary.json of a run folder: what the run achieved, as numbers a test or a person can read.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include "skein/sim/run_record.hpp"

namespace skein::sim {

inline constexpr int kSummarySchemaVersion = 1;

// Settling time excluded from the slot error at the start of a run, and after a change of an
// agent's leader [s].
inline constexpr double kSlotErrorSettling = 5.0;

// The summary of a run (schema_version 1; all distances in metres, times in seconds):
//   scenario {name, hash, source}, ticks, end_time_s, dt_s,
//   overall {min_obstacle_distance_m, safety_radius_m, violations, separation_violations,
//            min_inter_agent_distance_m, max_slot_error_m, all_reached_goal, time_to_goal_s,
//            splits},
//   agents [{id, min_obstacle_distance_m, closest_obstacle, violations, max_slot_error_m,
//            reached_goal, time_to_goal_s, v_min_mps, v_max_mps, final_heading_deg}],
//   groups [{id, leader, members, mode}]                       (final_groups)
//   splits [{time_s, parent, groups [{id, leader, members, side}]}]
//   avoidance [{group, start_s, end_s, side, plane, commanding, omega_c_radps, omega_lim_radps,
//               decision, end_reason}]
//   events (count).
// A value that does not exist (no obstacle, agent never arrived, …) is null.
// Throws std::invalid_argument when a separation record does not hold agents × obstacles
// distances.
nlohmann::json summarize(const RunRecord& rec);

// Reads a JSON file of a run folder (summary.json, processes.json, faults.json). Throws
// std::runtime_error naming the file when it cannot be read or is not JSON.
nlohmann::json read_json(const std::filesystem::path& p);

}  // namespace skein::sim
