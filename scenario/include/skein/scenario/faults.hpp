// Fault injection: the faults: section of a scenario file (docs/scenario-reference.md).
//
// A fault plan is a list of items "ACTION:TARGET@TIME[+DURATION]", TIME in simulated time, e.g.
// "kill:4@30s" (SIGKILL agent 4 at t = 30 s), "stop:1@25s+5s" (SIGSTOP agent 1 at 25 s, SIGCONT 5 s
// later), "restart:4@40s" (start agent 4 again), "kill:3@start" (SIGKILL agent 3 as soon as every
// agent's first state, of tick 0, is heard: it dies at the start, before anyone steps on). The
// targets are agent ids 1..N, "radar" and "supervisor". The parsers check each item and the order
// of the whole plan; they never look at processes: carrying the plan out is the launcher's job.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "skein/guidance/types.hpp"

namespace skein::scenario {

enum class FaultAction {
  kKill,     // SIGKILL of the target's process
  kStop,     // SIGSTOP, then SIGCONT after duration_s
  kRestart,  // start the target's role again (it must have been killed before)
};

struct Fault {
  FaultAction action = FaultAction::kKill;
  std::string target;           // "4" (an agent id), "radar" or "supervisor"
  guidance::AgentId agent = 0;  // the agent id when the target is an agent, else 0
  double at_s = 0.0;            // simulated time of the fault [s]
  // kill of an agent only ("@start"): at the start instead, once every agent's state of tick 0
  // is heard (before anyone steps on); at_s is 0.
  bool at_start = false;
  double duration_s = 0.0;  // stop only: how long until SIGCONT [s] (> 0); 0 otherwise
  std::string text;         // canonical text, e.g. "stop:1@25s+5s"
};

struct FaultConfig {
  std::vector<Fault> plan;    // sorted by at_s (stable)
  double lease_s = 0.5;       // liveliness lease of each agent's state: silent longer = lost [s]
  double radar_hold_s = 2.0;  // agents keep the last radar track this long when the radar is
                              // silent [s]
};

// Parses one item ("kill:4@30s", "stop:1@25s+5s", "restart:3@40s", "kill:radar@20s",
// "kill:supervisor@10s", "restart:supervisor@15s", "kill:3@start"; the unit "s" is optional,
// numbers may have decimals) or a comma-separated list of items (spaces around the items are
// ignored; an empty or blank text is an empty plan). agent_count: N, agent targets must be 1..N.
// Throws std::invalid_argument with a message naming the item and what is wrong
// (e.g. "fault 'kil:4@30s': unknown action 'kil' (kill, stop, restart)").
// parse_fault checks the item alone; parse_fault_plan also checks the order rules of
// check_fault_plan() and returns the plan sorted by at_s (stable).
std::vector<Fault> parse_fault_plan(const std::string& text, int agent_count);
Fault parse_fault(const std::string& item, int agent_count);

std::string to_string(const Fault& f);  // canonical text
const char* to_string(FaultAction a);   // "kill", "stop", "restart"

// A fault of a plan that breaks an order rule: its index in the plan as given, and the message
// ("fault 'restart:3@40s': agent 3 is not killed before 40 s ...").
struct FaultPlanProblem {
  std::size_t index = 0;
  std::string message;
};

// The order rules, over the faults taken by at_s (stable; plan may be in any order): a restart
// needs the same target killed at an earlier time and not restarted since; a kill needs the target
// not killed already; a stop needs the target not killed and not stopped already (a stop ends
// at_s + duration_s; a kill during a stop ends the stop). The first fault, in that order, that
// breaks one; nullopt when the plan is fine.
std::optional<FaultPlanProblem> check_fault_plan(const std::vector<Fault>& plan);

// plan stably sorted by at_s.
std::vector<Fault> sorted_fault_plan(std::vector<Fault> plan);

}  // namespace skein::scenario
