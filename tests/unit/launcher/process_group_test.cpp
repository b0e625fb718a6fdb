// ProcessGroup: the launcher's children, their exit codes, and the stop order of a run (the
// supervisor last, so that it still logs the others' final samples). Real child processes
// (/bin/sh), each ended by this test; nothing is left behind.
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "skein/app/exit_codes.hpp"
#include "skein/launcher/processes.hpp"

namespace skein::launcher {
namespace {

using std::chrono::milliseconds;

TEST(ProcessGroup, ReportsEachChildsExitCodeByName) {
  ProcessGroup pg;
  pg.spawn("ok", {"/bin/sh", "-c", "exit 0"});
  pg.spawn("violation", {"/bin/sh", "-c", "exit 3"});
  while (!pg.all_done()) {
    bool interrupted = false;
    pg.wait_any(milliseconds(5000), &interrupted);
    ASSERT_FALSE(interrupted);
  }
  EXPECT_EQ(ProcessGroup::exit_code(*pg.find("ok")), app::kExitOk);
  EXPECT_EQ(ProcessGroup::exit_code(*pg.find("violation")), app::kExitViolation);
}

TEST(ProcessGroup, StopsTheOthersFirstAndTheLastOneAfterThem) {
  ProcessGroup pg;
  // The agent ends on SIGTERM with 0 once its trap is set (it says so by creating a file); the
  // "supervisor" dies of it. The others go first.
  const std::filesystem::path ready =
      std::filesystem::temp_directory_path() / ("skein_pg_test_" + std::to_string(::getpid()));
  std::filesystem::remove(ready);
  pg.spawn("agent 1",
           {"/bin/sh", "-c",
            "trap 'exit 0' TERM; : > '" + ready.string() + "'; while :; do sleep 0.05; done"});
  pg.spawn("supervisor", {"/bin/sh", "-c", "while :; do sleep 0.05; done"});
  for (int i = 0; i < 500 && !std::filesystem::exists(ready); ++i) {
    std::this_thread::sleep_for(milliseconds(10));  // bounded: 5 s at most
  }
  ASSERT_TRUE(std::filesystem::exists(ready)) << "the agent's shell never set its trap";
  std::filesystem::remove(ready);
  pg.stop_all(milliseconds(3000), "supervisor", milliseconds(3000));
  ASSERT_TRUE(pg.all_done());
  const Child* agent = pg.find("agent 1");
  const Child* sup = pg.find("supervisor");
  EXPECT_EQ(ProcessGroup::exit_code(*agent), app::kExitOk);  // its TERM trap
  EXPECT_EQ(ProcessGroup::exit_code(*sup), app::kExitSignalBase + SIGTERM);
  EXPECT_LE(agent->ended, sup->ended) << "the supervisor is stopped after the others";
}

}  // namespace
}  // namespace skein::launcher
