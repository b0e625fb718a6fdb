// The launcher's small JSON files: read one, or write one atomically (a temporary renamed into
// place, so a reader never sees half a file).
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

namespace skein::launcher {

// Throws std::runtime_error naming the file when it cannot be read or is not JSON.
nlohmann::json read_json(const std::filesystem::path& p);
// Nothing when the folder does not exist (e.g. the supervisor wrote no run folder); false when
// the file could not be written (said on stderr).
bool write_json_atomically(const std::filesystem::path& path, const nlohmann::json& j);

}  // namespace skein::launcher
