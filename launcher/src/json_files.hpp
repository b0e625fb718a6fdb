// The launcher's small JSON files: write one atomically (a temporary renamed into place, so a
// reader never sees half a file); sim::read_json reads one.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace skein::launcher {

// Adds name to the run folder dir (atomically, and listed in its manifest: see
// sim::add_file_to_folder). Nothing when the folder does not exist (the supervisor wrote no run
// folder); a failure is said on stderr.
void add_json_to_run_folder(const std::string& dir, const std::string& name,
                            const nlohmann::json& j);

}  // namespace skein::launcher
