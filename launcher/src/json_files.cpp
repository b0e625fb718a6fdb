#include "json_files.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "skein/sim/output_paths.hpp"

namespace skein::launcher {

void add_json_to_run_folder(const std::string& dir, const std::string& name,
                            const nlohmann::json& j) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    return;
  }
  try {
    sim::add_file_to_folder(dir, name, j.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skein: %s\n", e.what());
  }
}

}  // namespace skein::launcher
