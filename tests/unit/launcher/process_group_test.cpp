// ProcessGroup: the launcher's children, their exit codes, and the stop order of a run (the
// supervisor last, so that it still logs the others' final samples). Real child processes
// (/bin/sh), each ended by this test; nothing is left behind.
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "skein/app/exit_codes.hpp"
#include "skein/launcher/net_hosts.hpp"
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

// A launcher killed with SIGKILL takes its children with it: each gets SIGTERM (and ends as when
// the launcher stops it). This test is the grandchildren's subreaper, so it reaps the child and
// reads what ended it.
TEST(ProcessGroup, ChildGetsSigtermWhenItsLauncherDies) {
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t launcher = fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {
    close(fds[0]);
    ProcessGroup pg;
    const pid_t child = pg.spawn("agent 1", {"/bin/sh", "-c", "exec sleep 60"});
    (void)!write(fds[1], &child, sizeof child);
    for (;;) {
      pause();  // until the test kills this "launcher"
    }
  }
  close(fds[1]);
  pid_t child = -1;
  ASSERT_EQ(read(fds[0], &child, sizeof child), static_cast<ssize_t>(sizeof child));
  close(fds[0]);
  ASSERT_EQ(kill(launcher, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(launcher, &status, 0), launcher);
  ASSERT_EQ(waitpid(child, &status, 0), child);  // reparented to this test, then ended
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 0), 0);
}

// --hosts: which host each process of the launcher goes to.
TEST(NetHosts, EachProcessHasItsHostPerProcessOrPerRoleAndARestartKeepsIt) {
  EXPECT_EQ(parse_host_layout("per-process"), HostLayout::kPerProcess);
  EXPECT_EQ(parse_host_layout("per-role"), HostLayout::kPerRole);
  EXPECT_EQ(parse_host_layout("per-host"), std::nullopt);
  EXPECT_EQ(host_of("agent 3", HostLayout::kPerProcess), "agent-3");
  EXPECT_EQ(host_of("agent 3 (restarted)", HostLayout::kPerProcess), "agent-3");
  EXPECT_EQ(host_of("agent 12", HostLayout::kPerRole), "agents");
  EXPECT_EQ(host_of("supervisor (restarted)", HostLayout::kPerRole), "supervisor");
  EXPECT_EQ(host_of("radar", HostLayout::kPerRole), "radar");
  EXPECT_EQ(netns_name(57, "agent-3"), "skein-d57-agent-3");
  EXPECT_EQ(bridge_name(57), "skd57br");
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
