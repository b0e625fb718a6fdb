#include "json_files.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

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

bool write_json_atomically(const std::filesystem::path& path, const nlohmann::json& j) {
  if (!std::filesystem::is_directory(path.parent_path())) {
    return true;
  }
  std::string tmp_name = path.filename().string();
  tmp_name.insert(0, 1, '.');
  tmp_name += ".tmp";
  const std::filesystem::path tmp = path.parent_path() / tmp_name;
  {
    std::ofstream f(tmp);
    f << j.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "skein: cannot write %s\n", tmp.c_str());
      return false;
    }
  }
  std::filesystem::rename(tmp, path);
  return true;
}

}  // namespace skein::launcher
