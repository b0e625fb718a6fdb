// skein sim with a link model (the scenario's network: section): one AgentCore per agent, each
// acting on its own view — what the model says it has received — with its own copy of the
// group table, exactly as the agent processes of `skein run --mode lockstep` do; the record is
// assembled as the supervisor assembles it. Same scenario and seed: the same run, bit for bit.
// Without a network: section `skein sim` keeps the reference simulator (sim::Simulator).
#pragma once

#include <cstdint>
#include <vector>

#include "skein/scenario/scenario.hpp"
#include "skein/sim/run_record.hpp"

namespace skein::launcher {

// What the views were like: how often the tables disagreed and how old the states were.
struct LinkedStats {
  // Ticks at which some agent's own group differed (membership, leader, mode, side, commanding
  // vehicle, obstacle or epoch: membership::DecisionKey) from the same group in its leader's
  // table, and the longest run of such ticks [s].
  std::uint64_t mismatch_ticks = 0;
  double longest_disagreement_s = 0.0;
  // Leaders' decisions adopted by members whose copy differed, and members that left a leader
  // whose decision no longer counted them (agent::AgentCore::Consistency, summed).
  std::uint64_t adopted = 0;
  std::uint64_t left = 0;
  // Peer states on the agent_state stream: sent, and lost by the model before their content.
  std::uint64_t states_sent = 0;
  std::uint64_t states_lost = 0;
  // Age of every peer state used, in ticks (index: age; value: how many agent-peer-ticks).
  std::vector<std::uint64_t> age_ticks;
  // The age below which a share q of the used peer states was [s].
  double age_quantile_s(double q, double dt) const;
};

// Throws std::invalid_argument when the scenario has no network: section.
sim::RunRecord fly_linked(const scenario::Scenario& s, LinkedStats* stats = nullptr);

}  // namespace skein::launcher
