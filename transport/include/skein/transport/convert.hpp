// Pure conversions between the wire types (idl/, skein::msg) and the guidance core's values.
//
// No DDS entities, no clocks, no I/O: every function here is deterministic and unit-tested with
// no network. Doubles are copied bit for bit (a lockstep run over DDS must reproduce the
// simulator exactly). Conversions that can meet a wire bound (sequence<…, N>, string<N>) return
// false when they had to cut something; the message then holds what fits.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "skein/guidance/group.hpp"
#include "skein/guidance/swarm_guidance.hpp"
#include "skein/guidance/types.hpp"
#include "skein/msg/AgentState.h"
#include "skein/msg/Control.h"
#include "skein/msg/Event.h"
#include "skein/msg/GroupDecision.h"
#include "skein/msg/RadarTrack.h"

namespace skein::transport {

// ---- scenario hash ----------------------------------------------------------------------------

// scenario::scenario_hash() gives 16 lower-case hex digits; the wire carries them as a number.
// nullopt unless hex is exactly 16 hex digits (either case).
std::optional<std::uint64_t> parse_scenario_hash(std::string_view hex);
// 16 lower-case hex digits, zero-padded: the inverse of parse_scenario_hash.
std::string format_scenario_hash(std::uint64_t hash);

// ---- AgentState ---------------------------------------------------------------------------------

// Everything one AgentState carries, as core values.
struct AgentStateValues {
  std::uint64_t tick = 0;           // lockstep tick k
  double t = 0.0;                   // sim time of tick k [s]
  std::uint64_t scenario_hash = 0;  // parse_scenario_hash(scenario_hash(scenario))
  std::uint64_t incarnation = 0;    // random per process start
  // id, state (p_W, V, γ, ψ) and arrived. alive is not on the wire (liveliness says it):
  // from_msg() sets it true.
  guidance::AgentSnapshot snapshot;
  guidance::VehicleCommand command;  // the command applied to reach this state
  double omega_cmd = 0.0;            // heading-rate command behind command.psi_c [rad/s]
  guidance::GroupMode mode = guidance::GroupMode::kCruise;
  guidance::GroupId group = 0;
  guidance::AgentId leader = guidance::kNoAgent;
  std::uint32_t group_epoch = 0;
  bool zeta = false;  // ζ used in this step
  // Own DG commands for both sides. On the wire an invalid set is sent as obstacle 0 with both
  // rates 0 (never NaN); from_msg() sets valid = (obstacle != kNoObstacle).
  guidance::OwnDgCommands dg;
  std::int64_t publish_time_ns = 0;  // CLOCK_REALTIME at publish [ns]
};

msg::AgentState to_msg(const AgentStateValues& v);
AgentStateValues from_msg(const msg::AgentState& m);

// ---- RadarTrack ---------------------------------------------------------------------------------

// One radar frame: every listed agent's tracks from its state of one tick.
struct RadarTrackValues {
  std::uint64_t tick = 0;
  double t = 0.0;  // [s]
  std::uint64_t scenario_hash = 0;
  std::uint64_t incarnation = 0;
  std::vector<guidance::TrackSet> agents;  // per agent: agent_id and its tracks
  std::int64_t publish_time_ns = 0;
};

// false: more than RADAR_TRACK_MAX_AGENTS agents or, for an agent, more than
// RADAR_TRACK_MAX_TRACKS tracks; out holds the first ones.
[[nodiscard]] bool to_msg(const RadarTrackValues& v, msg::RadarTrack& out);
RadarTrackValues from_msg(const msg::RadarTrack& m);

msg::ObstacleTrackMsg to_msg(const guidance::ObstacleTrack& t);
guidance::ObstacleTrack from_msg(const msg::ObstacleTrackMsg& m);

// ---- GroupDecision ------------------------------------------------------------------------------

struct GroupDecisionValues {
  std::uint64_t tick = 0;
  double t = 0.0;  // [s]
  std::uint64_t scenario_hash = 0;
  // On the wire: id, epoch, leader, members, mode, side, plane, commanding, obstacle, omega_lim,
  // goal_W. Not on the wire (every agent derives them itself): zeta_seen, mode_since,
  // latched_side, cruise_limit, track, track_time — from_msg() leaves them at their defaults.
  guidance::Group group;
};

// false: more than GROUP_DECISION_MAX_MEMBERS members; out holds the first ones.
[[nodiscard]] bool to_msg(const GroupDecisionValues& v, msg::GroupDecision& out);
GroupDecisionValues from_msg(const msg::GroupDecision& m);

// ---- Event --------------------------------------------------------------------------------------

// One event as the run folder's events.csv has it (the fields of sim::EventRecord, declared here
// so that transport does not depend on the simulator), plus who reported it.
struct EventValues {
  std::uint64_t tick = 0;
  double t = 0.0;  // [s]
  std::uint64_t scenario_hash = 0;
  std::string source;  // "agent 3", "radar", "supervisor", "launcher" (≤ 32 characters)
  std::string type;    // avoid_start, avoid_end, split, limit_clip, arrived, member_lost, ...
  guidance::GroupId group = 0;
  guidance::AgentId agent = guidance::kNoAgent;
  guidance::AgentId leader = guidance::kNoAgent;
  std::vector<guidance::AgentId> members;
  int side = 0;
  std::string plane;  // "horizontal", "vertical" or empty
  guidance::AgentId commanding = guidance::kNoAgent;
  double omega_c = 0.0;    // [rad/s]; NaN: none
  double omega_lim = 0.0;  // [rad/s]; NaN: none
  guidance::GroupId parent = 0;
  std::string detail;  // ≤ 256 characters
};

// false: a string or the member list was longer than the wire allows; out holds what fits.
[[nodiscard]] bool to_msg(const EventValues& v, msg::Event& out);
EventValues from_msg(const msg::Event& m);

// ---- Control ------------------------------------------------------------------------------------

enum class ControlCommand : std::uint8_t { kStart = 1, kStop = 2 };
enum class RunMode : std::uint8_t { kLockstep = 0, kRealtime = 1 };

struct ControlValues {
  ControlCommand command = ControlCommand::kStart;
  std::int64_t start_epoch_ns = 0;  // real time: common start [CLOCK_REALTIME ns]
  std::uint64_t scenario_hash = 0;
  RunMode mode = RunMode::kLockstep;
  double rate_hz = 100.0;  // real time: step rate [Hz]
  double speedup = 1.0;    // real time: speed-up factor [-]
};

msg::Control to_msg(const ControlValues& v);
// nullopt: an unknown command or mode byte (the receive gate rejects those first).
std::optional<ControlValues> from_msg(const msg::Control& m);

}  // namespace skein::transport
