// Writes a RunRecord as a run folder (DESIGN.md §6). The reference simulator and the supervisor
// both use this, so their folders have the same files, columns and schema:
//   scenario.yaml     the scenario text the run used
//   states.csv        one row per agent per tick
//   separations.csv   one row per tick: agent–obstacle distances, closest pair of agents
//   events.csv        one row per event
//   summary.json      summarize()
//   trajectory.png, distance.png (and altitude.png for 3D runs) with their gnuplot scripts and
//   data files, unless WriteOptions::plots is false.
//   .skein-folder.json the manifest: what Skein wrote here (output_paths.hpp)
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "skein/sim/output_paths.hpp"
#include "skein/sim/run_record.hpp"

namespace skein::sim {

struct WriteOptions {
  bool plots = true;       // render the PNGs (needs gnuplot, see gnuplot_available())
  bool overwrite = false;  // replace an existing folder Skein wrote
};

// Writes the run folder dir atomically: everything goes into the sibling dir + ".partial-<pid>",
// which is then renamed to dir. Throws std::runtime_error
//   * before writing anything, if dir exists and is not empty and !opts.overwrite, or if dir
//     exists and is not a directory;
//   * on any failure while writing (the partial folder is removed; dir is left as it was).
void write_run_folder(const std::string& dir, const RunRecord& rec,
                      const std::string& scenario_yaml, const WriteOptions& opts = {});

// The mechanism behind write_run_folder(), for any folder: refuses a non-empty dir unless
// overwrite and it is a folder Skein wrote (before writing anything, see output_paths.hpp), lets
// fill() write into a sibling dir + ".partial-<pid>", adds the manifest of `kind`, then renames
// it into place; on failure the partial folder is removed and dir left as it was.
void write_folder_atomically(const std::string& dir, FolderKind kind, bool overwrite,
                             const std::function<void(const std::string& partial_dir)>& fill);

// A short human-readable account of a summary (as from summarize()) for stdout: scenario,
// decisions, splits, minimum distances against R_p, violations, time to goal.
std::string text_summary(const nlohmann::json& summary);

// Column headers of the CSV files (exposed for readers and tests).
inline constexpr const char* kStatesHeader =
    "tick,t_s,id,x_m,y_m,z_m,V_mps,gamma_rad,psi_rad,mode,group,leader,V_c_mps,gamma_c_rad,"
    "psi_c_rad,omega_cmd_radps,alive,arrived";
inline constexpr const char* kEventsHeader =
    "t_s,tick,event,group,agent,leader,members,side,plane,commanding,omega_c_radps,"
    "omega_lim_radps,parent,detail";

}  // namespace skein::sim
