// The launcher's fault plan (scenario faults.plan, or skein run --faults): fires each fault at
// its simulated time on the process itself, by PID (SIGKILL; SIGSTOP then SIGCONT), and records
// what happened: when it fired (tick, wall clock) and when each agent reported the loss
// (agent_lost events), so detection latency is measured from the signal, not guessed.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "skein/app/role.hpp"
#include "skein/launcher/processes.hpp"
#include "skein/scenario/faults.hpp"

namespace skein::launcher {

class FaultInjector {
 public:
  // Throws std::invalid_argument for a fault the launcher cannot carry out (restart of an agent
  // or of the radar: not yet).
  FaultInjector(const app::CommonOptions& common, const app::LoadedScenario& ls);

  // How to start `process` again for a restart fault: the new child is named
  // restarted_name(process). restart kills the process if it still runs, waits until it is
  // reaped, then starts argv.
  void restartable(const std::string& process, std::vector<std::string> argv);
  static std::string restarted_name(const std::string& process) { return process + " (restarted)"; }

  bool empty() const { return faults_.empty(); }
  // Reads the swarm's progress and fires every fault that is due. Call often.
  void poll(ProcessGroup& pg);
  // Whether this child was hit by a fault (its exit, whatever the code, is expected).
  bool affected(const std::string& child) const;

  // [{fault, process, fired, fired_tick, fired_t_s, pid, restarted_pid, lease_s,
  //   detections: [{by, tick, latency_ms}]}], and a restart's rejoined_t_s (null: never).
  nlohmann::json report() const;
  void print_report() const;

 private:
  struct Detection {
    std::string by;
    std::uint64_t tick = 0;
    double latency_ms = 0.0;  // from the signal to the event's arrival here
  };
  struct Planned {
    scenario::Fault fault;
    std::string process;  // "agent 4", "radar", "supervisor"
    bool fired = false;
    std::uint64_t fired_tick = 0;
    std::int64_t fired_ns = 0;
    pid_t pid = -1;
    bool resumed = false;  // stop: SIGCONT sent; restart: started again
    pid_t new_pid = -1;    // restart: the new process
    // Restart: the tick its agent rejoined at (its first state after the restart that is no
    // rejoin request), once one came.
    std::optional<std::uint64_t> rejoined_tick{};
    // One per process that reported the loss, the first report of each: a restarted agent's
    // late report of a loss its predecessor saw is not a second detection.
    std::vector<Detection> detections{};
  };
  void pump();

  const app::LoadedScenario& ls_;
  std::vector<Planned> faults_;
  // The watcher's participant and readers: rebuilt when a secure start stops moving
  // (app::StuckDiscovery), since a reader of it that never matches an agent's writer never
  // acknowledges that agent's tick 0, and the swarm waits.
  struct Watcher {
    Watcher(const app::CommonOptions& common, const app::LoadedScenario& ls);
    transport::Participant part;
    transport::Reader<msg::AgentState> states_r;
    transport::Reader<msg::Event> events_r;
  };
  void rebuild_if_stuck();
  const app::CommonOptions common_;
  std::optional<Watcher> watcher_;
  int rebuilds_ = 0;
  app::StuckDiscovery::Setup stuck_setup_;  // the watcher's, the same for every rebuild
  app::StuckDiscovery stuck_;
  std::map<std::string, std::vector<std::string>> restart_argv_;
  std::uint64_t tick_ = 0;           // the newest tick any agent reached
  std::set<std::uint32_t> flown_;    // the agents heard past tick 0
  std::set<std::uint32_t> written_;  // the agents heard at all (their state of tick 0 came)
  // Every agent has flown its first tick, or a fired kill struck it: timed faults may fire.
  bool past_start() const;
  std::vector<transport::Sample<msg::AgentState>> states_;
  std::vector<transport::Sample<msg::Event>> events_;
};

}  // namespace skein::launcher
