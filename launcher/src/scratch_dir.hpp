// A scratch folder for a benchmark's runs: <temp>/<prefix>-<pid>, created now and removed, with
// everything in it, when this goes (also when the benchmark throws).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace skein::launcher {

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix)
      : path_(std::filesystem::temp_directory_path() /
              (prefix + "-" + std::to_string(static_cast<long>(getpid())))) {
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace skein::launcher
