// What every role knows about a peer at one tick: the contents of one AgentState sample as
// plain values (transport/wire.hpp is the one mapping between the two), and the fault events
// every role reports alike. No DDS, no clocks.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "skein/guidance/swarm_guidance.hpp"
#include "skein/guidance/types.hpp"

namespace skein::membership {

inline constexpr std::uint32_t kNoAge = 0xFFFFFFFFU;  // TickTiming::track_age_us: no track used

// The timing of the tick whose command a sample carries, as the agent saw it (for the
// supervisor's timing report). Ages are publish → use on CLOCK_REALTIME [µs].
struct TickTiming {
  std::vector<std::uint32_t> state_age_us;  // per peer state used, scenario order
  std::uint32_t track_age_us = kNoAge;
  std::uint32_t stale_states = 0;         // peer states used that were older than the tick
  std::int64_t lateness_us = 0;           // real time: the step began this late
  bool deadline_missed = false;           // real time: a full period or more late
  std::uint32_t decision_mismatches = 0;  // cumulative
};

// One AgentState sample. Sample k holds the state at tick k and the decisions of tick k − 1 (the
// command that was applied to reach it, mode and group).
struct PeerState {
  guidance::AgentId id = guidance::kNoAgent;
  std::uint64_t tick = 0;
  double t = 0.0;
  std::uint64_t incarnation = 0;  // random per process start
  guidance::VehicleState state;
  guidance::VehicleCommand command;  // computed at tick − 1 (zero at tick 0)
  double omega_cmd = 0.0;
  guidance::GroupMode mode = guidance::GroupMode::kCruise;
  guidance::GroupId group = 0;
  guidance::AgentId leader = guidance::kNoAgent;
  std::uint32_t group_epoch = 0;
  bool arrived = false;
  bool final = false;  // the last sample of the run: state unchanged, command of the last tick
  guidance::OwnDgCommands dg;
  bool zeta = false;
  std::uint32_t event_count = 0;  // group events this agent publishes for tick − 1 (as leader)
  std::int64_t publish_ns = 0;    // CLOCK_REALTIME at publish (timing only, not guidance)
  TickTiming timing;
  std::vector<std::uint64_t> gate_rejects;  // the sender's receive gate: rejections per reason
  // Rejoining (lockstep, see AgentState.idl): a request from a lost agent, or the coordinator's
  // announcement that agent rejoin_agent is live again from rejoin_tick as group rejoin_group.
  bool rejoin_request = false;
  guidance::AgentId rejoin_agent = guidance::kNoAgent;
  std::uint64_t rejoin_tick = 0;
  guidance::GroupId rejoin_group = 0;
  guidance::VehicleState rejoin_state;  // its state at rejoin_tick (announcement only)
  bool rejoin_arrived = false;
  // With a link model (lockstep and skein sim): the sender's group decisions of tick − 1 (the
  // group it leads, and the groups its group's members went to; AgentState.idl,
  // docs/network.md). Only the fields a GroupDecision carries (membership::decision_fields).
  std::vector<guidance::Group> decisions;
};

// Fault events: what a role detects about a peer (group events are guidance::GuidanceEvent).
enum class FaultEvent : std::uint8_t {
  kAgentLost,    // an agent's state writer went silent for a lease
  kRadarSilent,  // the radar's track writer did
};
// "agent_lost", "radar_silent": events.csv's type.
constexpr std::string_view to_string(FaultEvent e) {
  return e == FaultEvent::kAgentLost ? "agent_lost" : "radar_silent";
}
constexpr std::optional<FaultEvent> parse_fault_event(std::string_view type) {
  for (const FaultEvent e : {FaultEvent::kAgentLost, FaultEvent::kRadarSilent}) {
    if (type == to_string(e)) {
      return e;
    }
  }
  return std::nullopt;
}

// Event.index_in_tick: the group events of a tick in the order every agent computed them, then
// by publisher (with a link model two agents whose views differ may both publish an event at
// one position: both are kept, in a fixed order); those of an agent that rejoined (it knows only
// its own group) come after the swarm's; fault events come last, ordered by detector.
inline constexpr std::uint32_t kRejoinedEventIndexBase = 1U << 24U;
inline constexpr std::uint32_t kFaultEventIndexBase = 1U << 28U;
constexpr std::uint32_t group_event_index(std::size_t position, guidance::AgentId publisher,
                                          bool rejoined) {
  return (rejoined ? kRejoinedEventIndexBase : 0U) + (static_cast<std::uint32_t>(position) << 12U) +
         (publisher & 0xFFFU);
}

}  // namespace skein::membership
