// ReceiveGate: the one receive path every sample passes before guidance sees it (DESIGN.md §4).
//
//   accept(msg, now) -> Verdict   validates the sample; a valid one is queued, an invalid one is
//                                 counted per reason (the first few are reported through the
//                                 application's RejectLog callback) and never used
//   release(now)     -> Released  the queued samples that are due at now, in arrival order
//
// Checks: the type's version constant, the scenario hash equal to ours (a mismatch names both
// hashes), known agent ids (the scenario's agent list), every real-number field as its wire
// list says (wire.hpp: finite, speed in [0, 2·v_max] of that agent, |γ| ≤ π/2, |ψ| ≤ π,
// position within a bound, ...), the tick not going backwards per (agent, incarnation) (per
// group for GroupDecision), enum bytes and sequence bounds.
//
// Who may say what (docs/distributed.md#who-may-say-what), when the caller passes the writer's
// GUID: a participant (the GUID's prefix) speaks for the one agent whose state it sent first,
// and for no other; an agent's states come from that participant only, until its writer's
// liveliness is lost (on_writer_lost) and a participant that asked to rejoin for it
// (rejoin_request) takes over. Decisions and events only from a participant bound to an agent
// (decisions: the one they name as publisher); radar tracks only from the first participant that
// sent them, never from an agent's. And what is physically possible: t_s = tick·dt, a position
// that follows from the last one within 2·v_max·Δt + kContinuitySlackM, a tick at most
// max_ticks_ahead beyond the receiver's (GateTime::tick), a publish time at most
// kMaxClockAheadNs beyond the receiver's clock.
//
// Link emulation (link_emulation.hpp, real time) sits between accept and release; off by
// default.
//
// Pure: no DDS, no clocks (the caller passes now), no logging (the callback does). Not
// thread-safe: call it from the application's loop thread only.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <numeric>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "skein/guidance/params.hpp"
#include "skein/guidance/types.hpp"
#include "skein/msg/AgentState.h"
#include "skein/msg/Event.h"
#include "skein/msg/GroupDecision.h"
#include "skein/msg/RadarTrack.h"
#include "skein/transport/guid_identity.hpp"
#include "skein/transport/link_emulation.hpp"
#include "skein/transport/topic_names.hpp"

namespace skein::transport {

enum class RejectReason : std::uint8_t {
  kVersion,          // the type's version constant differs from ours
  kScenarioHash,     // the peer flies another scenario
  kUnknownAgent,     // an agent id not in the scenario (agent_id, leader, members, ...)
  kUnknownObstacle,  // an obstacle id not in the scenario
  kNonFinite,        // NaN or ±inf where a number must be finite
  kTickBackwards,    // tick lower than the last one of the same (agent, incarnation) / group
  kTickRepeated,     // the same tick again from the same (agent, incarnation)
  kSpeedRange,       // speed outside [0, 2·v_max]
  kAngleRange,       // |γ| > π/2 or |ψ| > π
  kPositionRange,    // a coordinate beyond the position bound
  kEnumRange,        // mode, plane, side, command byte out of range
  kBadMembers,       // member list empty, unsorted, duplicated, too long, or without its leader
  kTooManyTracks,    // more tracks (agents) in a radar frame than RADAR_TRACK_MAX_TRACKS (_AGENTS)
  kBadValue,         // any other field out of its range (group 0, negative radius, rate ≤ 0, ...)
  kForeignWriter,    // a participant speaking for an agent (or the radar) that is not its own
  kTickAhead,        // a tick further beyond the receiver's than a legitimate peer can be
  kTimeMismatch,     // t_s is not tick·dt
  kDiscontinuous,    // a position the agent cannot have reached from its last one
  kClockAhead,       // publish_time_ns beyond the receiver's clock by more than kMaxClockAheadNs
  kNotCoordinator,   // a rejoin announcement from an agent that is not the coordinator
};
inline constexpr std::size_t kRejectReasonCount = 20;
// A position may be this much beyond 2·v_max·Δt from the last one (rounding, a rejoin's dead
// reckoning) [m].
inline constexpr double kContinuitySlackM = 1.0;
// How far a sample's publish time may be ahead of the receiver's clock [ns] (clocks of hosts
// kept by NTP differ by milliseconds).
inline constexpr std::int64_t kMaxClockAheadNs = 5'000'000'000;
const char* to_string(RejectReason r);  // "version", "scenario_hash", ...

struct Verdict {
  enum class Kind : std::uint8_t {
    kAccepted,  // valid; queued for release()
    kRejected,  // invalid; counted under reason, never released
    kDropped,   // valid, but lost by the link emulation
    kHeld,      // from a participant that asked to rejoin for an agent whose writer is still
                // live: held until that writer's liveliness is lost (on_writer_lost), then admitted
    kAhead,     // an agent's state further ahead of the receiver than max_ticks_ahead, with
                // hold_ahead (lockstep): held, and checked again once the receiver is close
                // enough (release); never used before (issue 15's forged future tick)
  };
  Kind kind = Kind::kAccepted;
  RejectReason reason = RejectReason::kBadValue;  // meaningful for kRejected only
  bool accepted() const { return kind == Kind::kAccepted; }
};

// The receiver's notion of now.
struct GateTime {
  GateTime() = default;
  GateTime(double t, std::optional<std::uint64_t> k = std::nullopt,  // NOLINT: {0.5} reads well
           std::optional<std::int64_t> rt = std::nullopt)
      : time_s(t), tick(k), realtime_ns(rt) {}
  double time_s = 0.0;  // the receiver's clock [s] (e.g. steady clock since start)
  // The receiver's tick, where it has one (an agent): a sample more than max_ticks_ahead beyond
  // it is rejected (kTickAhead). nullopt: not checked (the radar, the supervisor, an agent that
  // is rejoining).
  std::optional<std::uint64_t> tick;
  // The receiver's CLOCK_REALTIME [ns]: a publish time more than kMaxClockAheadNs beyond it is
  // rejected. nullopt: not checked.
  std::optional<std::int64_t> realtime_ns;
};

struct GateConfig {
  std::uint64_t scenario_hash = 0;              // ours: parse_scenario_hash(scenario_hash(s))
  std::vector<guidance::AgentSpec> agents;      // the scenario's agents (ids, v_max)
  std::vector<guidance::ObstacleId> obstacles;  // the scenario's obstacle ids; empty: unchecked
  double position_bound_m = 1.0e6;              // |x|, |y|, |z| (and goals) must not exceed [m]
  double dt_s = 0.0;  // the scenario's step: t_s = tick·dt_s and continuity; 0: unchecked
  // The furthest a legitimate sample's tick can be beyond GateTime::tick (app::gate_config: in
  // lockstep one tick of the barrier plus a rejoin's lead; in real time a second of ticks).
  std::uint64_t max_ticks_ahead = 3;
  // What a state beyond it becomes: held until the receiver is close enough (lockstep: a peer
  // that wrongly declared this agent lost runs ahead, and its samples, delivered once, are needed
  // when this agent gets there), or rejected (real time: newer ones follow).
  bool hold_ahead = true;
  // The port plan's RTPS participant ids (app::swarm_participant_id), which Fast DDS writes into
  // bytes 8..11 of every GUID prefix: agent k's states, decisions and events must come from the
  // participant of id agent_participant_id(k), radar tracks from radar_participant_id. Unset: not
  // checked (only the first-speaker binding below). This one does not depend on who is heard
  // first: a forger that copies an agent's tick-0 sample can reach a reader before the agent does.
  std::function<std::uint32_t(std::uint32_t agent)> agent_participant_id;
  std::optional<std::uint32_t> radar_participant_id;
  // With DDS Security, instead: PKI-DH makes the first 47 bits of a participant's GUID prefix from
  // its certificate's subject and refuses to authenticate one whose prefix disagrees
  // (security::guid_prefix_bits), so they name the authenticated identity; the participant id
  // is hashed away. Agent k's states, decisions and events must come from a participant whose
  // prefix starts with agent_identity[k], radar tracks from radar_identity. An agent without an
  // entry: rejected. Empty and unset: not checked.
  using IdentityBits = transport::IdentityBits;
  std::map<std::uint32_t, IdentityBits> agent_identity;
  std::optional<IdentityBits> radar_identity;
  std::size_t log_first = 5;  // rejects reported per reason, the rest only counted
  LinkEmulation link;         // real time; off by default
};

// Problems with a config (empty when it is usable).
std::vector<std::string> validate(const GateConfig& c);

// One reported rejection.
struct Rejection {
  RejectReason reason = RejectReason::kBadValue;
  TopicId topic = TopicId::kAgentState;
  std::string message;  // e.g. "agent_state from agent 3: scenario hash 1f… differs from ours 0c…"
  std::uint64_t count = 0;  // rejections for this reason so far, this one included
};
using RejectLog = std::function<void(const Rejection&)>;

// Samples that are due, per stream, each in the order they were accepted (jitter can reorder).
struct Released {
  std::vector<msg::AgentState> agent_states;
  std::vector<msg::RadarTrack> radar_tracks;
  std::vector<msg::GroupDecision> group_decisions;
  std::vector<msg::Event> events;
  bool empty() const {
    return agent_states.empty() && radar_tracks.empty() && group_decisions.empty() &&
           events.empty();
  }
  // Empties every list, keeping its storage (a loop reuses one Released).
  void clear() {
    agent_states.clear();
    radar_tracks.clear();
    group_decisions.clear();
    events.clear();
  }
};

class ReceiveGate {
 public:
  // Throws std::invalid_argument listing validate(config)'s problems.
  explicit ReceiveGate(GateConfig config, RejectLog log = {});

  // writer: the sample's writer GUID as text ("<prefix>|<entity>", transport::guid_string);
  // empty: unknown, and who may say what is not checked.
  Verdict accept(const msg::AgentState& m, const GateTime& now, std::string_view writer = {});
  Verdict accept(const msg::RadarTrack& m, const GateTime& now, std::string_view writer = {});
  Verdict accept(const msg::GroupDecision& m, const GateTime& now, std::string_view writer = {});
  Verdict accept(const msg::Event& m, const GateTime& now, std::string_view writer = {});

  // The readers reported that this writer's liveliness was lost. When it was an agent's current
  // state writer, a participant that asked to rejoin for that agent may now take over: the
  // first one whose samples are held does at once (they are admitted now). Returns how many
  // held samples were admitted.
  std::size_t on_writer_lost(std::string_view writer, const GateTime& now);
  // The agent whose own participant writer's is: the one of the port plan's id
  // (GateConfig::agent_participant_id), or with DDS Security of the authenticated identity
  // (agent_identity). nullopt: neither is configured, or it is no agent's. Whether that
  // participant ever spoke is not asked: a writer a reader matched but never heard from has an
  // owner too (PeerWatch::on_unheard_writer_lost).
  std::optional<std::uint32_t> agent_of(std::string_view writer) const;
  // Counts a rejection found by the application (kNotCoordinator: it knows who coordinates).
  void count_reject(TopicId s, RejectReason r, const std::string& message) {
    reject(s, r, message);
  }
  // The receiver's time mode decides how far a peer can lead and what a state beyond becomes
  // (GateConfig::max_ticks_ahead, hold_ahead).
  void set_ahead_policy(std::uint64_t max_ticks, bool hold) {
    config_.max_ticks_ahead = max_ticks;
    config_.hold_ahead = hold;
  }
  std::size_t held_ahead() const { return ahead_.size(); }

  // Moves the samples due at now into out (appending); returns how many.
  std::size_t release(const GateTime& now, Released& out);
  Released release(const GateTime& now) {
    Released r;
    release(now, r);
    return r;
  }

  std::uint64_t rejected(RejectReason r) const { return rejects_[static_cast<std::size_t>(r)]; }
  std::uint64_t rejected_total() const {
    return std::accumulate(rejects_.begin(), rejects_.end(), std::uint64_t{0});
  }
  // The count of every reason, in RejectReason order (what a process's samples carry).
  std::vector<std::uint64_t> rejects() const { return {rejects_.begin(), rejects_.end()}; }
  std::uint64_t accepted(TopicId s) const { return accepted_[static_cast<std::size_t>(s)]; }
  std::uint64_t dropped(TopicId s) const { return dropped_[static_cast<std::size_t>(s)]; }
  std::size_t pending() const;  // accepted, not released yet
  const GateConfig& config() const { return config_; }

 private:
  template <class Msg>
  struct Pending {
    Msg msg;
    double due_s = 0.0;  // released at GateTime::time_s >= due_s
  };

  Verdict reject(TopicId s, RejectReason r, const std::string& message);
  // The first real-number field of m that fails its check (wire.hpp), as a rejection; v_top is
  // the top speed allowed (kSpeed fields). who() names the sample: built only for a rejection.
  template <class Msg, class Who>
  std::optional<Verdict> check_reals(TopicId s, const Msg& m, double v_top, const Who& who);
  // Applies the link emulation (not to tick 0 or a last sample); queues the sample or drops it.
  template <class Msg>
  Verdict admit(TopicId s, std::uint32_t sender, std::uint64_t tick, bool last, const Msg& m,
                const GateTime& now, std::deque<Pending<Msg>>& queue);
  template <class Msg>
  void release_queue(const GateTime& now, std::deque<Pending<Msg>>& queue, std::vector<Msg>& out,
                     std::size_t& n) const;

  const guidance::AgentSpec* agent(std::uint32_t id) const;
  bool known_agent_or_none(std::uint32_t id) const;
  bool known_obstacle(std::uint32_t id) const;
  // The rejection of another version or another scenario's hash; nullopt when both are ours.
  // who() names the sender: built only for a rejection.
  template <class Msg, class Who>
  std::optional<Verdict> check_origin(TopicId s, const Msg& m, std::uint32_t version,
                                      const Who& who);

  // The checks of a group decision's content (a GroupDecision sample, or the one an AgentState
  // carries): its group, members, enumerations, commanding vehicle, obstacle and reals. s is
  // the topic it came on; from() names it: built only for a rejection.
  template <class From>
  std::optional<Verdict> check_decision(TopicId s, const msg::GroupDecision& m, const From& from);

  // Who may say what, once its participant is the agent's (check_participant_id): nullopt when
  // it may, else the rejection (or kHeld).
  std::optional<Verdict> check_writer(const msg::AgentState& m, std::string_view participant);
  // "agent_state for agent A tick K from participant P", for a rejection's message.
  static std::string state_from(const msg::AgentState& m, std::string_view participant);
  // The port plan's participant id of agent (or, nullopt, of the radar) against the one in the
  // participant's GUID prefix; nullopt when it matches or is not checked.
  template <class From>
  std::optional<Verdict> check_participant_id(TopicId s, std::optional<std::uint32_t> agent,
                                              std::string_view participant, const From& from);
  // The physical checks of an agent's state: its tick ahead, t_s, continuity, clock.
  std::optional<Verdict> check_physics(const msg::AgentState& m, const guidance::AgentSpec& spec,
                                       const GateTime& now);
  template <class Msg, class Who>
  std::optional<Verdict> check_time(TopicId s, const Msg& m, const GateTime& now, const Who& who);
  Verdict admit_state(const msg::AgentState& m, const GateTime& now);

  // Last admitted tick per (agent, incarnation of the sample's writer).
  using TickLog = std::map<std::pair<std::uint32_t, std::uint64_t>, std::uint64_t>;
  // The rejection of a tick that goes back from, or (unless repeat_ok) repeats, the last one
  // logged for key; nullopt when it is in order. prefix() names the sample: built only for a
  // rejection.
  template <class Prefix>
  std::optional<Verdict> out_of_order(TopicId s, const TickLog& log, const TickLog::key_type& key,
                                      std::uint64_t tick, bool repeat_ok, const Prefix& prefix);

  GateConfig config_;
  RejectLog log_;
  std::array<std::uint64_t, kRejectReasonCount> rejects_{};
  std::array<std::uint64_t, kTopicCount> accepted_{};
  std::array<std::uint64_t, kTopicCount> dropped_{};

  // Last tick per (agent, incarnation), per (agent, radar incarnation), per (group, publisher).
  TickLog agent_ticks_;
  TickLog radar_ticks_;
  TickLog group_ticks_;

  // Who may say what, by participant (a writer GUID's prefix).
  struct Speaker {
    std::string current;                  // the participant whose states are the agent's
    bool open = false;                    // its writer's liveliness was lost: another may take over
    std::vector<std::string> candidates;  // participants that asked to rejoin for it
    std::deque<msg::AgentState> held;     // a candidate's states while `current` is live
    std::string held_from;
  };
  std::map<std::uint32_t, Speaker> speakers_;                // per agent
  std::map<std::string, std::uint32_t, std::less<>> bound_;  // participant -> agent
  std::string radar_participant_;
  // Last admitted position per agent (not rejoin requests), for continuity.
  struct Fix {
    std::uint64_t tick = 0;
    double x = 0.0, y = 0.0, z = 0.0;
  };
  std::map<std::uint32_t, Fix> fixes_;
  // States held as ahead (hold_ahead), in arrival order, with their writers.
  std::deque<std::pair<msg::AgentState, std::string>> ahead_;

  std::deque<Pending<msg::AgentState>> agent_states_;
  std::deque<Pending<msg::RadarTrack>> radar_tracks_;
  std::deque<Pending<msg::GroupDecision>> group_decisions_;
  std::deque<Pending<msg::Event>> events_;
};

}  // namespace skein::transport
