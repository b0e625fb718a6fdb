// The one mapping of each wire type (idl/, skein::msg) to the type the rest of Skein uses, and
// the list of its real-number fields that the receive gate checks.
//
//   AgentState    ⇄ membership::PeerState
//   RadarTrack    ⇄ RadarTrackValues (a frame: guidance::TrackSet per agent)
//   GroupDecision ⇄ GroupDecisionValues (a guidance::Group at a tick)
//   Event         ⇄ sim::EventRecord (a line of events.csv) + its source and index in the tick
//
// No DDS entities, no clocks, no I/O. Doubles are copied bit for bit (a lockstep run over DDS
// must reproduce the simulator exactly). Conversions that can meet a wire bound (sequence<…, N>,
// string<N>) return false when they had to cut something; the message then holds what fits.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "skein/guidance/group.hpp"
#include "skein/guidance/types.hpp"
#include "skein/membership/peer_state.hpp"
#include "skein/msg/AgentState.h"
#include "skein/msg/Event.h"
#include "skein/msg/GroupDecision.h"
#include "skein/msg/RadarTrack.h"
#include "skein/sim/run_record.hpp"

namespace skein::transport {

// ---- scenario hash ----------------------------------------------------------------------------

// scenario::scenario_hash() gives 16 lower-case hex digits; the wire carries them as a number.
// nullopt unless hex is exactly 16 hex digits (either case).
std::optional<std::uint64_t> parse_scenario_hash(std::string_view hex);
// 16 lower-case hex digits, zero-padded: the inverse of parse_scenario_hash.
std::string format_scenario_hash(std::uint64_t hash);

// ---- the real-number fields -------------------------------------------------------------------

// What the receive gate requires of a real-number field.
enum class RealCheck : std::uint8_t {
  kFinite,       // any finite number
  kTime,         // finite and ≥ 0 [s]
  kPosition,     // finite and |x| ≤ the gate's position bound [m]
  kSpeed,        // finite and in [0, 2·v_max] of the sending agent [m/s]
  kFlightPath,   // finite and |γ| ≤ π/2 [rad]
  kHeading,      // finite and |ψ| ≤ π [rad]
  kNonNegative,  // finite and ≥ 0 (a radius, a range)
  kNotNaN,       // ±inf allowed (ω_lim: no limit), NaN not
  kAny,          // not checked: the event log is informational, never guidance (NaN: none)
};

template <class Msg>
struct RealField {
  std::string_view name;  // the IDL field name
  double (*get)(const Msg&);
  void (*set)(Msg&, double);
  RealCheck check;
};

// Every double field of each wire type, in IDL order. The gate checks exactly these, and
// tests/unit/transport checks each list against its .idl file: a new field cannot skip the check.
std::span<const RealField<msg::AgentState>> real_fields(const msg::AgentState*);
std::span<const RealField<msg::ObstacleTrackMsg>> real_fields(const msg::ObstacleTrackMsg*);
std::span<const RealField<msg::RadarTrack>> real_fields(const msg::RadarTrack*);
std::span<const RealField<msg::GroupDecision>> real_fields(const msg::GroupDecision*);
std::span<const RealField<msg::Event>> real_fields(const msg::Event*);
template <class Msg>
std::span<const RealField<Msg>> real_fields() {
  return real_fields(static_cast<const Msg*>(nullptr));
}

// ---- AgentState ---------------------------------------------------------------------------------

// Every field of p, with the version and scenario_hash. The timing ages beyond
// AGENT_STATE_MAX_PEERS and the reject counts beyond GATE_REJECT_REASONS are cut. An invalid DG set
// goes out as obstacle 0 with both rates 0 (never NaN); from_msg() sets dg.valid = (obstacle !=
// kNoObstacle).
msg::AgentState to_msg(const membership::PeerState& p, std::uint64_t scenario_hash);
membership::PeerState from_msg(const msg::AgentState& m);

// ---- RadarTrack ---------------------------------------------------------------------------------

// One radar frame: every listed agent's tracks from its state of one tick.
struct RadarTrackValues {
  std::uint64_t tick = 0;
  double t = 0.0;  // [s]
  std::uint64_t scenario_hash = 0;
  std::uint64_t incarnation = 0;
  std::vector<guidance::TrackSet> agents;  // per agent: agent_id and its tracks
  std::int64_t publish_time_ns = 0;
  std::vector<std::uint64_t> gate_rejects;  // the radar's receive gate: rejections per reason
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
  guidance::AgentId publisher = guidance::kNoAgent;  // who wrote it (GroupDecision.idl)
};

// false: more than GROUP_DECISION_MAX_MEMBERS members; out holds the first ones.
[[nodiscard]] bool to_msg(const GroupDecisionValues& v, msg::GroupDecision& out);
GroupDecisionValues from_msg(const msg::GroupDecision& m);

// ---- Event --------------------------------------------------------------------------------------

// source: who reports it ("agent 3", "radar", "supervisor", "launcher"; ≤ 32 characters);
// index: its position in its tick's list (membership::k*EventIndexBase).
// false: a string or the member list was longer than the wire allows; out holds what fits.
[[nodiscard]] bool to_msg(const sim::EventRecord& e, std::uint64_t scenario_hash,
                          std::string_view source, std::uint32_t index, msg::Event& out);
sim::EventRecord from_msg(const msg::Event& m, std::uint32_t* index = nullptr);

}  // namespace skein::transport
