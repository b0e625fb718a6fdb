#include "json_files.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "skein/sim/output_paths.hpp"

namespace skein::launcher {

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream f(p);
  if (!f) {
    throw std::runtime_error("cannot read " + p.string());
  }
  try {
    return nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(p.string() + ": not valid JSON: " + e.what());
  }
}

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
