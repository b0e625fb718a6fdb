// Child processes of the launcher: start by fork/exec, signal by PID, reap, and clean up the
// shared-memory files that Fast DDS leaves behind when a process is killed.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace skein::launcher {

// The path of the running skein binary (/proc/self/exe, without the " (deleted)" the kernel adds
// once the file was replaced, e.g. by a rebuild).
std::string self_exe_path();

struct Child {
  std::string name;  // "agent 3", "radar", "supervisor"
  pid_t pid = -1;
  bool running = false;
  int status = 0;  // waitpid status once reaped
  std::chrono::steady_clock::time_point started;
  std::chrono::steady_clock::time_point ended{};  // once reaped
  double cpu_s = 0.0;                             // user + system CPU time, once reaped (wait4) [s]
  long max_rss_kb = 0;                            // peak resident set size, once reaped [KiB]
  // Largest proportional set size seen by sample_memory(): the resident pages with the shared
  // ones (library code, shared memory) divided among the processes sharing them [KiB].
  long max_pss_kb = 0;
};

class ProcessGroup {
 public:
  ProcessGroup();   // blocks SIGCHLD, SIGINT and SIGTERM in this thread (for sigtimedwait)
  ~ProcessGroup();  // SIGTERM then SIGKILL to every child still running, reaps them
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  // Starts argv[0] (a path) with argv; throws std::runtime_error when fork or exec fails. When
  // argv[0] is this very binary (self_exe_path()), the child execs /proc/self/exe instead: a
  // rebuild during a long run or fault matrix replaces the file, and a child started after that
  // (a restart, the next case) must still start, and from the same build as its launcher.
  pid_t spawn(const std::string& name, const std::vector<std::string>& argv);
  // From now on a child is started in the network namespace at netns_of(name) (a path such as
  // /run/netns/X; "" for the launcher's own): `skein run --hosts` (net_hosts.hpp).
  void set_netns(std::function<std::string(const std::string& name)> netns_of) {
    netns_of_ = std::move(netns_of);
  }

  // Waits for a child to end or for SIGINT/SIGTERM, up to timeout. Returns the name of the child
  // that ended ("" on timeout); *interrupted is set when a signal asked us to stop.
  std::string wait_any(std::chrono::milliseconds timeout, bool* interrupted);

  // Sends sig to the running child of that name (by its PID); its PID, or -1 if none runs.
  pid_t signal(const std::string& name, int sig);
  // Reads every running child's /proc/PID/smaps_rollup and keeps its largest PSS.
  void sample_memory();
  // SIGTERM, wait up to grace, then SIGKILL what is left; reaps all.
  void stop_all(std::chrono::milliseconds grace);
  // The same in two rounds: first every child whose name does not start with last_prefix, then
  // those that do, with last_grace (the supervisor, which writes the run folder when stopped).
  void stop_all(std::chrono::milliseconds grace, const std::string& last_prefix,
                std::chrono::milliseconds last_grace);

  const std::vector<Child>& children() const { return children_; }
  bool all_done() const;
  const Child* find(const std::string& name) const;
  // Exit code of a reaped child: its exit status, or 128 + signal.
  static int exit_code(const Child& c);

 private:
  bool reap(bool block);
  static bool reap_one(Child& c, bool block);  // true when c ended now
  // SIGTERM (and SIGCONT) to the running children pick() chooses, wait up to grace, then
  // SIGKILL and reap what is left of them.
  void stop_matching(const std::function<bool(const Child&)>& pick,
                     std::chrono::milliseconds grace);
  std::vector<Child> children_;
  std::function<std::string(const std::string&)> netns_of_;
  sigset_t signals_{};  // SIGCHLD, SIGINT, SIGTERM: blocked, and what wait_any waits for
  sigset_t old_mask_{};
};

// N processes that only burn CPU (load for tests), forked now; they die with the caller's thread
// (PR_SET_PDEATHSIG) if it ends without stopping them. Stopped, by PID, and reaped when this goes.
class CpuLoad {
 public:
  explicit CpuLoad(int n);
  ~CpuLoad();
  CpuLoad(const CpuLoad&) = delete;
  CpuLoad& operator=(const CpuLoad&) = delete;
  std::size_t size() const { return pids_.size(); }

 private:
  std::vector<pid_t> pids_;
};

// Names of the Fast DDS files in /dev/shm now.
std::set<std::string> shm_files();
// Removes the Fast DDS files of /dev/shm that appeared since `before` and that no process holds
// open any more (those of our killed children). Returns how many were removed.
int remove_stale_shm(const std::set<std::string>& before);

}  // namespace skein::launcher
