#include "skein/sim/output_paths.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <system_error>

#include <nlohmann/json.hpp>

namespace skein::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kManifestVersion = 1;

fs::path absolute_of(const fs::path& p) {
  std::error_code ec;
  fs::path a = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p) : a;
}

// Whether `inner` is `outer` or lies below it (component by component, both made absolute).
bool is_within(const fs::path& inner, const fs::path& outer) {
  const fs::path i = absolute_of(inner);
  const fs::path o = absolute_of(outer);
  auto oi = o.begin();
  auto ii = i.begin();
  for (; oi != o.end(); ++oi, ++ii) {
    if (oi->empty()) continue;  // a trailing separator
    if (ii == i.end() || *ii != *oi) return false;
  }
  return true;
}

std::string named(const fs::path& p) { return "'" + p.string() + "'"; }

// The nearest existing ancestor of p (p itself if it exists).
fs::path existing_ancestor(const fs::path& p) {
  fs::path a = absolute_of(p);
  std::error_code ec;
  while (!a.empty() && !fs::exists(fs::symlink_status(a, ec)) && a != a.root_path()) {
    a = a.parent_path();
  }
  return a;
}

// Creates the missing parents of target and checks that entries can be created beside it (a
// probe folder made and removed: the only test that also holds for root and read-only mounts).
void prepare_parent(const fs::path& target, const std::string& what) {
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::exists(parent, ec)) {
    const fs::path anc = existing_ancestor(parent);
    if (!anc.empty() && !fs::is_directory(anc, ec)) {
      throw OutputError(what + " " + named(target) + ": " + named(anc) +
                        " exists and is not a directory");
    }
    fs::create_directories(parent, ec);
    if (ec) {
      throw OutputError(what + " " + named(target) + ": cannot create its parent folder " +
                        named(parent) + ": " + ec.message());
    }
  } else if (!fs::is_directory(parent, ec)) {
    throw OutputError(what + " " + named(target) + ": " + named(parent) + " is not a directory");
  }
  const fs::path probe = parent / (".skein-probe-" + std::to_string(static_cast<long>(::getpid())));
  if (::mkdir(probe.c_str(), 0700) != 0) {
    const int err = errno;
    throw OutputError(what + " " + named(target) + ": cannot write in " + named(parent) + ": " +
                      std::strerror(err));
  }
  ::rmdir(probe.c_str());
}

void refuse_inputs_within(const fs::path& target, const std::vector<std::string>& inputs,
                          const std::string& what) {
  for (const std::string& in : inputs) {
    if (!in.empty() && is_within(in, target)) {
      throw OutputError(what + " " + named(target) + " is or contains the input " + named(in) +
                        ": choose an output path outside the inputs");
    }
  }
}

json read_manifest(const fs::path& dir, std::string* why) {
  const fs::path m = dir / kManifestName;
  std::ifstream f(m);
  if (!f) {
    *why = "it has no Skein manifest " + std::string(kManifestName) + " (not written by Skein)";
    return {};
  }
  try {
    json j = json::parse(f);
    if (!j.is_object() || !j.contains("entries") || !j["entries"].is_array() ||
        !j.contains("kind") || !j["kind"].is_string()) {
      *why = "its manifest " + m.string() + " is not one Skein writes";
      return {};
    }
    return j;
  } catch (const json::exception&) {
    *why = "its manifest " + m.string() + " is not valid JSON";
    return {};
  }
}

// A run folder written before Skein wrote manifests: nothing in it but the names a run folder
// has, and a summary.json that a Skein producer wrote. "" if so, else why not.
std::string why_not_legacy_run_folder(const fs::path& dir) {
  static const std::set<std::string> kNames = {"scenario.yaml", "states.csv",   "separations.csv",
                                               "events.csv",    "summary.json", "processes.json",
                                               "faults.json"};
  static const std::set<std::string> kExtensions = {".png", ".gp", ".dat"};
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    const bool known = kNames.contains(n) || kExtensions.contains(e.path().extension().string());
    if (!known || !fs::is_regular_file(fs::symlink_status(e.path(), ec))) {
      return "it has no Skein manifest " + std::string(kManifestName) + " and holds " +
             named(e.path()) + ", which Skein did not write";
    }
  }
  std::ifstream f(dir / "summary.json");
  try {
    const json j = json::parse(f);
    const std::string producer = j.value("producer", std::string());
    if (j.contains("schema_version") && (producer == "sim" || producer == "supervisor")) {
      return "";
    }
  } catch (const json::exception&) {
  }
  return "it has no Skein manifest " + std::string(kManifestName) +
         " (not written by Skein) and no summary.json of a Skein run";
}

json new_manifest(FolderKind kind, json entries) {
  return json{{"schema_version", kManifestVersion},
              {"written_by", "skein"},
              {"kind", to_string(kind)},
              {"entries", std::move(entries)}};
}

json manifest_of(const fs::path& dir, FolderKind kind) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n != kManifestName) names.insert(n);
  }
  json entries = json::array();
  for (const std::string& n : names) entries.push_back(n);
  return new_manifest(kind, std::move(entries));
}

// Lists name in the manifest m of dir (once) and writes it.
void add_entry(const fs::path& dir, json m, const std::string& name) {
  json& entries = m["entries"];
  if (std::find(entries.begin(), entries.end(), json(name)) == entries.end()) {
    entries.push_back(name);
  }
  write_file_atomically((dir / kManifestName).string(), m.dump(2) + "\n");
}

}  // namespace

const char* to_string(FolderKind kind) {
  static constexpr std::array kNames{"run", "montecarlo", "faults"};  // in FolderKind order
  static_assert(static_cast<std::size_t>(FolderKind::kFaults) + 1 == kNames.size());
  const auto i = static_cast<std::size_t>(kind);
  return i < kNames.size() ? kNames[i] : "run";
}

std::string why_not_ours(const std::string& dir) {
  const fs::path d = normalized_path(dir);
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(d, ec))) {
    return "it is not a directory";
  }
  std::string why;
  const json m = read_manifest(d, &why);
  if (m.is_null()) {
    // A run folder of a Skein from before manifests (runs/demo of an earlier ./skein demo).
    return fs::exists(d / kManifestName) ? why : why_not_legacy_run_folder(d);
  }
  std::set<std::string> listed;
  for (const json& e : m["entries"]) {
    if (e.is_string()) listed.insert(e.get<std::string>());
  }
  for (const auto& e : fs::directory_iterator(d, ec)) {
    const std::string n = e.path().filename().string();
    if (n == kManifestName) continue;
    if (!listed.contains(n)) {
      return "it holds " + named(e.path()) + ", which Skein did not write";
    }
    if (fs::is_directory(fs::symlink_status(e.path(), ec))) {
      // A folder Skein wrote inside its folder (a case of the fault matrix) is Skein's only if
      // everything in it is too.
      const std::string inner = why_not_ours(e.path().string());
      if (!inner.empty()) return "its subfolder " + named(e.path()) + " is not Skein's: " + inner;
    }
  }
  if (ec) return "it cannot be listed: " + ec.message();
  return "";
}

void prepare_output_folder(const std::string& dir, bool force,
                           const std::vector<std::string>& inputs,
                           const std::vector<Companion>& companions) {
  const fs::path target = normalized_path(dir);
  const std::string what = "output folder";
  if (target.empty() || !target.has_filename() || target.filename() == "." ||
      target.filename() == "..") {
    throw OutputError(what + " '" + dir + "': not a usable folder name");
  }
  refuse_inputs_within(target, inputs, what);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) {
      throw OutputError(what + " " + named(target) + " exists and is not a directory");
    }
    if (!fs::is_empty(target, ec)) {
      if (!force) {
        throw OutputError(what + " " + named(target) +
                          " exists and is not empty (choose another folder, or pass --force to "
                          "replace a folder Skein wrote)");
      }
      const std::string why = why_not_ours(target.string());
      if (!why.empty()) {
        throw OutputError(what + " " + named(target) +
                          ": --force replaces only a folder Skein wrote, and " + why +
                          "; nothing was changed (move it away or choose another folder)");
      }
    }
  }
  for (const Companion& c : companions) {
    if (fs::exists(fs::symlink_status(c.path, ec)) && force &&
        (!fs::is_regular_file(c.path, ec) || !c.is_ours || !c.is_ours(c.path))) {
      throw OutputError(what + " " + named(target) + ": its " + c.what + " " + named(c.path) +
                        " exists and is not one Skein wrote, so --force does not replace it");
    }
  }
  prepare_parent(target, what);
}

void prepare_output_file(const std::string& path, bool force,
                         const std::vector<std::string>& inputs) {
  const fs::path target = normalized_path(path);
  const std::string what = "output file";
  if (target.empty() || !target.has_filename()) {
    throw OutputError(what + " '" + path + "': not a usable file name");
  }
  refuse_inputs_within(target, inputs, what);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (fs::exists(st)) {
    if (fs::is_directory(st)) {
      throw OutputError(what + " " + named(target) + " is a directory");
    }
    if (!force) {
      throw OutputError(what + " " + named(target) +
                        " exists (choose another name, or pass --force to replace it)");
    }
  }
  prepare_parent(target, what);
}

void write_manifest(const std::string& dir, FolderKind kind) {
  const fs::path d = normalized_path(dir);
  write_file_atomically((d / kManifestName).string(), manifest_of(d, kind).dump(2) + "\n");
}

void list_in_manifest(const std::string& dir, FolderKind kind, const std::string& name) {
  const fs::path d = normalized_path(dir);
  std::string why;
  json m = read_manifest(d, &why);
  add_entry(d, m.is_null() ? new_manifest(kind, json::array()) : std::move(m), name);
}

void add_file_to_folder(const std::string& dir, const std::string& name, const std::string& text) {
  const fs::path d = normalized_path(dir);
  std::string why;
  json m = read_manifest(d, &why);
  if (m.is_null()) {
    throw std::runtime_error("cannot add " + name + " to " + d.string() + ": " + why);
  }
  write_file_atomically((d / name).string(), text);
  add_entry(d, std::move(m), name);
}

fs::path normalized_path(const std::string& path) {
  fs::path p(path);
  while (!p.empty() && !p.has_filename() && p.has_parent_path() && p != p.root_path()) {
    p = p.parent_path();
  }
  return p;
}

void write_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  }
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  int err = wrote ? 0 : errno;
  if (std::fclose(f) != 0 && err == 0) err = errno;
  if (!wrote || err != 0) {
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(err != 0 ? err : EIO));
  }
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const fs::path p(path);
  const fs::path tmp = p.parent_path() / ("." + p.filename().string() + ".tmp-" +
                                          std::to_string(static_cast<long>(::getpid())));
  std::error_code ec;
  try {
    write_file(tmp.string(), text);
  } catch (const std::runtime_error&) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, p, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path + ": " + ec.message());
  }
}

}  // namespace skein::sim
