// The one rule for output paths (sim/output_paths.hpp): parents created, --force replaces only
// what Skein wrote, inputs never inside the output, refusals before anything is written.
#include "skein/sim/output_paths.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "skein/sim/run_folder.hpp"

namespace skein::sim {
namespace {

namespace fs = std::filesystem;

class OutputPaths : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("skein-output-paths-" + std::to_string(static_cast<long>(::getpid())) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  static void touch(const fs::path& p, const std::string& text = "x\n") {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }
  // A folder written the way every Skein folder is.
  void write_skein_folder(const fs::path& dir) {
    write_folder_atomically(dir.string(), FolderKind::kRun, true, [](const std::string& partial) {
      touch(fs::path(partial) / "summary.json", "{}\n");
      touch(fs::path(partial) / "states.csv", "tick\n");
    });
  }
  static std::string refusal(const std::string& dir, bool force = false,
                             const std::vector<std::string>& inputs = {},
                             const std::vector<Companion>& companions = {}) {
    try {
      prepare_output_folder(dir, force, inputs, companions);
    } catch (const OutputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path root_;
};

TEST_F(OutputPaths, MissingParentsAreCreated) {
  const fs::path out = root_ / "runs" / "demo" / "paper_split";
  EXPECT_EQ(refusal(out.string()), "");
  EXPECT_TRUE(fs::is_directory(out.parent_path()));
  EXPECT_FALSE(fs::exists(out));  // the folder itself is written later, atomically
  EXPECT_EQ(std::distance(fs::directory_iterator(out.parent_path()), fs::directory_iterator()),
            0);  // the writability probe is gone
}

TEST_F(OutputPaths, AParentThatIsAFileIsRefusedWithItsPath) {
  touch(root_ / "file");
  const std::string why = refusal((root_ / "file" / "sub" / "run").string());
  EXPECT_NE(why.find((root_ / "file").string()), std::string::npos) << why;
  EXPECT_NE(why.find("not a directory"), std::string::npos) << why;
}

TEST_F(OutputPaths, ANonEmptyFolderNeedsForceAndMustBeSkeins) {
  const fs::path out = root_ / "run";
  write_skein_folder(out);
  EXPECT_TRUE(fs::exists(out / kManifestName));
  EXPECT_NE(refusal(out.string()).find("--force"), std::string::npos);
  EXPECT_EQ(refusal(out.string(), true), "");
  EXPECT_EQ(why_not_ours(out.string()), "");

  // Someone's notes in it: no longer only Skein's, so --force refuses and nothing is removed.
  touch(out / "notes.txt");
  const std::string why = refusal(out.string(), true);
  EXPECT_NE(why.find("notes.txt"), std::string::npos) << why;
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_THROW(write_skein_folder(out), std::runtime_error);  // the writer checks again
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

TEST_F(OutputPaths, AFolderWithoutManifestOrWithAForeignSubfolderIsNotSkeins) {
  const fs::path plain = root_ / "plain";
  touch(plain / "summary.json");
  EXPECT_NE(refusal(plain.string(), true).find("manifest"), std::string::npos);

  // A run folder of a Skein from before manifests is still recognised, by its files alone.
  const fs::path legacy = root_ / "legacy";
  touch(legacy / "summary.json", R"({"schema_version": 1, "producer": "sim"})");
  touch(legacy / "states.csv");
  touch(legacy / "trajectory.png");
  EXPECT_EQ(refusal(legacy.string(), true), "");
  touch(legacy / "notes.txt");
  EXPECT_NE(refusal(legacy.string(), true).find("notes.txt"), std::string::npos);

  const fs::path faults = root_ / "faults";
  fs::create_directories(faults);
  list_in_manifest(faults.string(), FolderKind::kFaults, "kill1-during");
  write_skein_folder(faults / "kill1-during");
  EXPECT_EQ(why_not_ours(faults.string()), "");
  touch(faults / "kill1-during" / "mine.txt");
  EXPECT_NE(why_not_ours(faults.string()).find("mine.txt"), std::string::npos);
}

TEST_F(OutputPaths, AnOutputThatContainsAnInputIsRefused) {
  const fs::path scenario = root_ / "proj" / "scenarios" / "a.yaml";
  touch(scenario);
  for (const fs::path& out : {root_ / "proj" / "scenarios", root_ / "proj", root_}) {
    const std::string why = refusal(out.string(), true, {scenario.string()});
    EXPECT_NE(why.find("contains the input"), std::string::npos) << out << ": " << why;
  }
  // Through another spelling of the same place.
  const std::string dotted = (root_ / "proj" / "scenarios" / ".." / "scenarios").string();
  EXPECT_NE(refusal(dotted, false, {scenario.string()}), "");
  EXPECT_EQ(refusal((root_ / "proj" / "runs").string(), false, {scenario.string()}), "");
}

TEST_F(OutputPaths, ACompanionFileIsReplacedOnlyIfSkeinWroteIt) {
  const fs::path out = root_ / "run";
  const fs::path journal = root_ / "run.journal";
  touch(journal, "not a journal");
  Companion c{journal.string(), [](const std::string&) { return false; }, "journal"};
  const std::string why = refusal(out.string(), true, {}, {c});
  EXPECT_NE(why.find("run.journal"), std::string::npos) << why;
  c.is_ours = [](const std::string&) { return true; };
  EXPECT_EQ(refusal(out.string(), true, {}, {c}), "");
}

TEST_F(OutputPaths, OutputFiles) {
  const fs::path report = root_ / "bench" / "results" / "swarm.json";
  EXPECT_NO_THROW(prepare_output_file(report.string(), false));
  EXPECT_TRUE(fs::is_directory(report.parent_path()));
  write_file_atomically(report.string(), "{}\n");
  EXPECT_THROW(prepare_output_file(report.string(), false), OutputError);
  EXPECT_NO_THROW(prepare_output_file(report.string(), true));
  EXPECT_THROW(prepare_output_file(report.parent_path().string(), true), OutputError);
}

TEST_F(OutputPaths, AddedFilesAreListedInTheManifest) {
  const fs::path out = root_ / "run";
  write_skein_folder(out);
  add_file_to_folder(out.string(), "processes.json", "[]\n");
  EXPECT_EQ(why_not_ours(out.string()), "");
  EXPECT_THROW(add_file_to_folder((root_ / "nope").string(), "x.json", "{}"), std::runtime_error);
}

// A folder whose fill fails (a full disk: the process test output_full_disk makes one) is not
// left half-written, and the error says why.
TEST_F(OutputPaths, AFailedFillLeavesNothing) {
  const fs::path out = root_ / "half";
  EXPECT_THROW(write_folder_atomically(out.string(), FolderKind::kRun, false,
                                       [](const std::string& partial) {
                                         touch(fs::path(partial) / "a.csv");
                                         throw std::runtime_error("disk full");
                                       }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(std::distance(fs::directory_iterator(root_), fs::directory_iterator()), 0);
}

}  // namespace
}  // namespace skein::sim
