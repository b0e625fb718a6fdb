// Where Skein writes: one rule for every command that writes a folder or a file (sim, run,
// supervisor, montecarlo, faults, swarm-bench), checked before any work starts.
//
//   * Missing parent folders of an output path are created; a parent that cannot be created, or
//     a place that cannot be written, is refused with the path named.
//   * An output folder that does not exist or is empty is used as it is.
//   * An output folder that holds anything is refused, unless --force is given and it is a folder
//     that Skein wrote: it has Skein's manifest (kManifestName), and every entry in it is one the
//     manifest lists (a notes file or a subfolder someone added makes it not Skein's any more).
//     --force never destroys what Skein did not write.
//   * An output path that is, or contains, one of the command's inputs (its scenario) is refused.
//
// Every refusal is an OutputError (a std::invalid_argument, so exit code 2, nothing written).
#pragma once

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace skein::sim {

class OutputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The manifest Skein writes into each of its folders: its kind and the entries it wrote.
inline constexpr const char* kManifestName = ".skein-folder.json";

enum class FolderKind { kRun, kMonteCarlo, kFaults };
const char* to_string(FolderKind kind);

// A file beside the output folder that the command writes too (the supervisor's DIR.journal).
struct Companion {
  std::string path;
  // Whether the existing file at path is one Skein wrote (so that --force may replace it).
  std::function<bool(const std::string& path)> is_ours;
  std::string what;  // "journal", for messages
};

// Checks that the command may write the folder dir (replacing a folder Skein wrote if force),
// given the files it reads (inputs: its scenario) and writes beside it (companions), and creates
// dir's missing parent folders. Throws OutputError naming the path and the problem. Writes
// nothing else.
void prepare_output_folder(const std::string& dir, bool force,
                           const std::vector<std::string>& inputs,
                           const std::vector<Companion>& companions = {});

// The same for a single output file (a JSON report): parents created, the place probed, an
// existing file refused unless force.
void prepare_output_file(const std::string& path, bool force,
                         const std::vector<std::string>& inputs = {});

// "" when dir is a folder Skein wrote that holds only what Skein wrote; otherwise why not
// (naming the first entry that is not Skein's).
std::string why_not_ours(const std::string& dir);

// Writes dir's manifest, listing every entry dir holds now (used on a folder Skein has just
// filled, before it is renamed into place).
void write_manifest(const std::string& dir, FolderKind kind);

// Writes one file into a folder Skein wrote, atomically (a temporary renamed into place), and
// lists it in the folder's manifest. Throws std::runtime_error naming the file on failure (the
// temporary is removed).
void add_file_to_folder(const std::string& dir, const std::string& name, const std::string& text);

// Lists an entry that the caller created in dir (a case folder of the fault matrix) in dir's
// manifest, creating the manifest of that kind if there is none.
void list_in_manifest(const std::string& dir, FolderKind kind, const std::string& name);

// path without trailing separators ("runs/a/" → "runs/a").
std::filesystem::path normalized_path(const std::string& path);

// Writes path (a file in a folder that is itself written atomically); throws std::runtime_error
// naming the path and the cause (e.g. "No space left on device").
void write_file(const std::string& path, const std::string& text);

// Writes path atomically: a temporary beside it, renamed into place; on failure the temporary is
// removed and std::runtime_error names the path and the cause (e.g. "No space left on device").
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace skein::sim
