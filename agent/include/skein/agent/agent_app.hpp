// `skein agent --id N --scenario FILE …`: one UAV as its own process.
//
// Lockstep (--mode lockstep): tick k waits for every agent's state of tick k and the radar's
// tracks computed from them; the run equals the reference simulator bit for bit.
// Real time (--mode realtime): tick k begins at epoch + k·Δt/speedup on CLOCK_REALTIME and uses
// the newest data received; the epoch is agreed without a coordinator (the latest publish time
// of the agents' tick-0 states plus a margin) unless --start-at-ns gives it.
//
// Either way the agent publishes its AgentState every tick (with the timing of the tick: state
// ages, lateness, missed deadline), the group events of the groups it leads, and a GroupDecision
// whenever a group it leads changes; it checks the decisions other leaders publish against its
// own replicated table and counts mismatches.
#pragma once

#include <cstdint>

#include "skein/app/options.hpp"
#include "skein/guidance/types.hpp"

namespace skein::agent {

struct AgentOptions {
  app::CommonOptions common;
  guidance::AgentId id = guidance::kNoAgent;
  bool expect_supervisor = true;  // wait for the supervisor before tick 0, so it misses nothing
  bool rejoin = false;            // a restarted agent: ask the swarm to let it back (lockstep)
};

// Margin between the last agent's tick-0 publish time and the agreed real-time epoch [ns].
inline constexpr std::int64_t kEpochMarginNs = 200'000'000;

// Flies until the run ends. Returns the process exit code (0 ok, 2 bad input, 1 failure,
// app::kExitLeftBehind: declared lost, asked to rejoin, and no answer within the stall timeout).
int run_agent(const AgentOptions& o);

}  // namespace skein::agent
