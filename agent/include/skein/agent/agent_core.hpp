// One UAV of the distributed swarm, without DDS: the lockstep barrier and the guidance step.
//
// Tick k uses exactly every live agent's state of tick k and the radar tracks computed from
// them (DESIGN.md §2). Every agent runs the replicated group update of the guidance core on the
// same inputs, so all hold the same group table; each takes its own command and integrates its
// own vehicle. The result is bit-identical to the reference simulator (sim::Simulator), which
// performs the same computations in the same order.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "skein/guidance/sensing.hpp"
#include "skein/guidance/swarm_guidance.hpp"
#include "skein/membership/decision_check.hpp"
#include "skein/membership/peer_state.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein::agent {

using membership::PeerState;

struct StepResult {
  PeerState next;                               // to publish: tick + 1 (or final)
  std::vector<guidance::GuidanceEvent> events;  // this tick's group events (same on every agent)
  // The group decisions this agent sends for this tick (real time: on skein/group_decision, in
  // this order; lockstep with a link model: in next.decisions), see offer_decision().
  std::vector<guidance::Group> decisions;
  guidance::AgentOutput output;
  bool finished = false;  // the run ends at this tick (next.final is set)
  // What this tick used, for the timing report: per agent (scenario order) the publish time of
  // the state used (0 for self and for agents without a state), the tick of that state, and
  // the publish time of this agent's own radar tracks (0: none).
  std::vector<std::int64_t> state_publish_ns;
  std::vector<std::uint64_t> state_tick;
  std::int64_t track_publish_ns = 0;
};

// How the core is stepped: step() (lockstep, the barrier) or step_newest() (real time). With a
// link model the two emulate it differently: lockstep in ticks, here; real time in seconds, in
// the receive gate (app::realtime_link), with range-dependent loss here.
enum class Pace : std::uint8_t { kLockstep, kRealtime };

class AgentCore {
 public:
  // Throws std::invalid_argument when self is not an agent of the scenario.
  AgentCore(const scenario::Scenario& s, guidance::AgentId self, Pace pace = Pace::kLockstep);

  guidance::AgentId self() const { return self_; }
  std::uint64_t tick() const { return tick_; }
  const guidance::GroupTable& groups() const { return table_; }
  const guidance::SwarmGuidance& guidance() const { return guidance_; }
  const std::vector<guidance::AgentId>& agent_ids() const { return ids_; }

  // The sample of tick 0.
  PeerState initial_state() const;

  // Hands over a validated peer (or own) state, or the radar's tracks for one agent. Samples of
  // future ticks are kept until their tick comes; samples of past ticks are too late for the
  // lockstep barrier but update the newest data of the real-time step.
  void offer_state(const PeerState& s);
  void offer_tracks(std::uint64_t tick, const guidance::TrackSet& tracks,
                    std::int64_t publish_ns = 0);

  // The barrier: every agent in live has its state of the current tick, and (when the radar is
  // live) the radar's tracks of this tick for every live agent.
  bool ready(const std::set<guidance::AgentId>& live, bool radar_live) const;
  // Which of live are still missing (for diagnostics).
  std::vector<guidance::AgentId> missing(const std::set<guidance::AgentId>& live,
                                         bool radar_live) const;
  // How many inputs the barrier still waits for: live agents without their state of this tick,
  // and (radar live) live agents without their tracks. A loop sleeps until that many samples came.
  struct MissingInputs {
    std::size_t states = 0;
    std::size_t tracks = 0;
  };
  MissingInputs missing_inputs(const std::set<guidance::AgentId>& live, bool radar_live) const;

  // Lockstep: computes the current tick from exactly the states and tracks of this tick, and
  // advances to the next. With a link model (the scenario's network: section) it uses instead,
  // per peer, the newest state the model says has arrived by this tick, and the newest radar
  // frame likewise; its own state is never delayed (docs/network.md). Call only when ready(live,
  // radar_live). Agents not in live are lost (guidance drops them from their groups). With the
  // radar lost (radar_live false) an agent without tracks of this tick keeps its last tracks for
  // faults.radar_hold_s of simulated time, then has none (guidance then propagates the avoided
  // obstacle's last track, GUIDANCE.md §10).
  StepResult step(const std::set<guidance::AgentId>& live, bool radar_live = true);

  // Real time: computes the current tick from the newest state of every agent and the newest
  // tracks received so far (of this tick or earlier; later ones wait for their tick), its own
  // state being exact. An agent never heard from keeps its initial state. With a link model a
  // peer's state is carried to this tick by dead reckoning, as in lockstep. Never blocks.
  StepResult step_newest(const std::set<guidance::AgentId>& live, bool radar_live = true);

  // Consistency (docs/network.md), in real time and with a link model in lockstep. Each agent
  // computes the group update on its own view; the leader of a group is the authority on it.
  // A decision a leader published for tick `tick` is adopted at this agent's next step (real
  // time) or at the tick the link model delivers it (lockstep) when this agent is a member and
  // its own copy differs, unless its copy changed after that tick (a newer decision of its own
  // the leader cannot have seen yet). A decision of its own group's leader that no longer counts
  // it makes it leave, as a group of its own (kReadmittedGroupBase + id).
  // A leader also sends, once, the groups its members went to when they changed (the other half
  // of its split: that half's leader may not have computed the split), before its own; a member
  // leaves whenever its leader's decision no longer counts it. A decision older than one already
  // taken from the same publisher is ignored. StepResult::decisions says what to send.
  // Real time: offer_decision() hands over a GroupDecision sample (not one this agent wrote).
  // Lockstep: the decisions travel in the sender's next state sample (PeerState::decisions), so
  // the barrier, which waits for every live peer's state, has every decision sent by then.
  static constexpr guidance::GroupId kReadmittedGroupBase = 1U << 16U;
  void offer_decision(std::uint64_t tick, guidance::AgentId publisher,
                      const guidance::Group& theirs);
  // A leader publishes its group's decision when it changes and again every kDecisionRepeatS of
  // simulated time, so that a member that missed one (a lossy link), or was wrongly declared
  // lost, learns it. repeats_decision(k): tick k is such a repetition.
  static constexpr double kDecisionRepeatS = 1.0;
  // A decision naming this agent the leader of a group another agent decided waits this long
  // (simulated time) for this agent's own computation of it, which emits the group's events in
  // full (adopting it emits only its split and avoidance start, without ω_c).
  static constexpr double kOwnHalfGraceS = 0.5;
  bool repeats_decision(std::uint64_t k) const { return k % decision_repeat_ticks_ == 0; }
  // Real time: a peer this agent declared lost is heard again: at the next step it is admitted
  // again, as a group of its own (kReadmittedGroupBase + id) unless it is in one already.
  void readmit(guidance::AgentId id);
  struct Consistency {
    std::uint64_t adopted = 0;     // decisions adopted
    std::uint64_t left = 0;        // times this agent left a group whose leader dropped it
    std::uint64_t readmitted = 0;  // peers admitted again
  };
  const Consistency& consistency() const { return consistency_; }

  // Rejoining (lockstep only).  // Rejoining (lockstep only). A lost agent that comes back (frozen
  // longer than the lease, then resumed) asks to rejoin (PeerState::rejoin_request); the app hands
  // the request over here. The coordinator — the live agent with the smallest id that never
  // rejoined (an agent that rejoined knows only its own group) — answers in its next sample: the
  // agent is live again from kRejoinLeadTicks after that sample, as a group of its own. Every
  // agent reads that sample at the same tick, reserves the group id then, and applies the rejoin
  // (guidance rejoin, an agent_rejoined event) at the announced tick, so all tables stay equal.
  static constexpr std::uint64_t kRejoinLeadTicks = 2;
  void request_rejoin(guidance::AgentId id);
  // This agent was declared lost, and the swarm let it back: `answer` is the coordinator's
  // sample. Its vehicle flew blind on its last command while its process was frozen or dead;
  // the announced state at the rejoin tick is exactly that, computed by the coordinator from
  // the agent's last sample (a frozen agent would compute the same; a restarted one has no
  // other). It keeps only its own group (partial_table(): it never saw the others' decisions
  // meanwhile) and is at the rejoin tick. Returns the sample of that tick, to publish.
  // The rejoins announced in the samples it holds below that tick are kept, each from the
  // rejoin tick on at the earliest (take_late_announcement).
  PeerState rejoin_self(const PeerState& answer);
  bool partial_table() const { return partial_table_; }
  // With a link model: the peer states drawn so far and how many of them the model lost
  // (before their content; range-dependent losses are not counted).
  std::pair<std::uint64_t, std::uint64_t> link_counts() const { return {link_sent_, link_lost_}; }
  // The agents that became live again in the steps since the last call: the app revives them
  // in its PeerWatch (until their rejoin tick they are not live; at that tick the core counts
  // them in itself).
  std::vector<guidance::AgentId> take_rejoined();
  // The rejoin announcements ignored since the last call because their sender was not the
  // coordinator (sender, the agent it announced): the app counts them (kNotCoordinator).
  std::vector<std::pair<guidance::AgentId, guidance::AgentId>> take_foreign_announcements();
  // The coordinator of the last step's live set: the live agent with the smallest id that never
  // rejoined (kNoAgent before the first step).
  guidance::AgentId coordinator() const;

 private:
  struct TimedTracks {
    guidance::TrackSet tracks;
    std::int64_t publish_ns = 0;
    std::uint64_t tick = 0;
  };
  struct TickInbox {
    std::map<guidance::AgentId, PeerState> states;
    std::map<guidance::AgentId, TimedTracks> tracks;
  };
  // The newest state and tracks of one agent (real time).
  struct Newest {
    std::optional<PeerState> state;
    std::optional<TimedTracks> tracks;
  };

  // Lockstep with a link model: one sender's samples on their way to this agent.
  struct Channel {
    std::map<std::uint64_t, std::uint64_t> in_flight;  // sample tick → tick it is usable from
    std::optional<std::uint64_t> used;                 // the newest sample tick used
  };
  // Lockstep with a link model: the model is emulated here, in ticks.
  bool linked() const { return network_ && pace_ == Pace::kLockstep; }
  // Lockstep with a link model: a peer's sample carried decisions: their fate (group_decision
  // stream, drawn for the decisions' tick), and if they are not lost, on their way until due.
  void note_decisions(const PeerState& s);
  // Real time, or lockstep with a link model: the decisions to send for tick k (see
  // offer_decision); before: the table before this tick's group update.
  std::vector<guidance::Group> decisions_to_send(std::uint64_t k,
                                                 const guidance::GroupTable& before);
  // Lockstep with a link model: the decisions due by tick_ from live senders, in (due tick,
  // decision tick, sender, group) order, as offered decisions; range-dependent loss applied.
  void take_due_decisions(const std::set<guidance::AgentId>& live);
  // Remembers this agent's position at tick_ (range-dependent loss), for as long as a sample
  // can be late.
  void note_own_position();
  // Draws the fates of every sender's samples up to tick_ (called whenever tick_ moves on).
  void draw_fates();
  // The newest sample of a channel usable at tick_, newer than the one used; nullopt: none.
  std::optional<std::uint64_t> newest_due(const Channel& c) const;
  // A radar frame's tracks carried to tick_ (each obstacle along its velocity).
  guidance::TrackSet carried(const TimedTracks& t) const;
  // A peer's state of an earlier tick carried to tick k (constant velocity).
  guidance::VehicleState predicted(const PeerState& p, std::uint64_t k) const;
  // The state of agent i to use at tick_: the newest delivered one that range-dependent loss
  // does not drop; waiting: it is delivered by now but not received yet.
  struct Pick {
    std::optional<std::uint64_t> m;
    bool waiting = false;
  };
  Pick pick_state(std::size_t i) const;
  // The network mode's barrier inputs of one agent: (has its state, has its tracks).
  std::pair<bool, bool> linked_inputs(std::size_t i, bool radar_live) const;
  StepResult step_linked(const std::set<guidance::AgentId>& live, bool radar_live);

  struct Rejoin {
    std::uint64_t tick = 0;  // live again from this tick
    guidance::GroupId group = 0;
  };
  // live and the agents whose announced rejoin tick is now.
  std::set<guidance::AgentId> effective(const std::set<guidance::AgentId>& live) const;
  // Calls f(id, has its state, has its tracks) for every effective live agent of this tick.
  template <class F>
  void for_each_live_input(const std::set<guidance::AgentId>& live, bool radar_live, F&& f) const;
  // Lockstep, tick tick_: the announcements in this tick's samples.
  void read_announcements(const TickInbox& box);
  // A rejoin announced in sample s of a tick below this agent's, which it will never step
  // through: only an agent that rejoined meets one. The coordinator answers one request a tick,
  // so the agent let back just after this one was announced in a sample below this one's rejoin
  // tick, and the one let back just before it too; this agent, rejoining, had declared both
  // lost (they asked to rejoin), and without this would have counted them lost for good. Taken
  // as from this agent's tick on at the earliest.
  void take_late_announcement(const PeerState& s);
  // Agent who is live again from tick, as group `group`, whose id is reserved from now on.
  void reserve_rejoin(guidance::AgentId who, std::uint64_t tick, guidance::GroupId group);

  // The last tracks are still usable at tick_: the radar was lost at most radar_hold_s ago.
  bool track_held() const;
  // Remembers the tick at which the radar was first seen lost (cleared when it is live).
  void note_radar(bool radar_live);
  // Real time: applies the decisions and readmissions offered since the last step.
  void reconcile(std::vector<guidance::GuidanceEvent>& events);
  // The guidance step of tick tick_ on the given inputs (both modes); advances tick_.
  StepResult compute(const std::vector<guidance::AgentSnapshot>& agents,
                     const std::vector<guidance::TrackSet>& tracks);

  scenario::Scenario scenario_;
  Pace pace_;
  guidance::SwarmGuidance guidance_;
  guidance::AgentId self_;
  std::size_t self_index_;
  std::vector<guidance::AgentId> ids_;
  std::uint64_t tick_ = 0;
  std::uint64_t last_tick_ = 0;
  guidance::GroupTable table_;
  std::vector<guidance::AgentSnapshot> last_known_;  // every agent's latest state
  std::map<std::uint64_t, TickInbox> inbox_;
  std::vector<Newest> newest_;                           // real time
  std::vector<std::optional<TimedTracks>> last_tracks_;  // lockstep: each agent's last tracks
  guidance::VehicleState own_;
  bool own_arrived_ = false;
  std::set<guidance::AgentId> rejoin_requests_;  // lost agents asking to come back
  std::map<guidance::AgentId, Rejoin> rejoins_;  // announced, not yet applied
  std::set<guidance::AgentId> live_at_step_;     // effective live of the current step
  std::vector<guidance::AgentId> rejoined_;      // applied since take_rejoined()
  std::set<guidance::AgentId> partial_;          // agents that rejoined (partial tables)
  std::vector<std::pair<guidance::AgentId, guidance::AgentId>> foreign_announcements_;
  std::vector<std::uint64_t> last_tick_of_;  // lockstep: tick of each agent\'s last state used
  std::vector<guidance::VehicleCommand> last_command_of_;  // and the command in that sample
  bool partial_table_ = false;
  std::optional<std::uint64_t> radar_lost_tick_;  // first tick stepped with the radar lost
  // Consistency: decisions offered (tick, group), peers to admit again, and the tick at which
  // this agent's own group last changed in its own computation.
  struct Offered {
    std::uint64_t tick = 0;
    guidance::AgentId publisher = guidance::kNoAgent;
    guidance::Group group;
  };
  std::vector<Offered> decisions_;
  // Per publisher, the newest decision tick taken: an older one that comes later (jitter
  // reorders) says nothing new.
  std::map<guidance::AgentId, std::uint64_t> newest_decision_;
  std::vector<Offered> in_grace_;  // decisions naming this agent leader, in their grace
  std::uint64_t own_half_ticks_ = 0;
  std::vector<guidance::AgentId> readmit_;
  std::uint64_t own_changed_tick_ = 0;
  Consistency consistency_;
  // With a link model (network_ set), lockstep: the senders' channels (scenario order; self's
  // unused), the radar's, every sample held until it is used or superseded; both paces: this
  // agent's positions by tick (range-dependent loss).
  std::optional<scenario::LinkModel> network_;
  std::uint64_t drawn_ = 0;  // fates are drawn for sample ticks < drawn_
  std::vector<Channel> state_ch_;
  Channel radar_ch_;
  std::vector<std::map<std::uint64_t, PeerState>> held_;
  std::map<std::uint64_t, std::map<guidance::AgentId, TimedTracks>> held_frames_;
  std::map<std::uint64_t, Eigen::Vector3d> own_p_;
  // Real time: the distance from p to this agent's remembered position nearest tick (NaN before
  // any): range-dependent loss of what the gate let through.
  double distance_near(const Eigen::Vector3d& p, std::uint64_t tick) const;
  // Decisions on their way (lockstep with a link model), by (tick usable from, decision tick,
  // sender, group): the group, the tick of the sample that carried it and the sender's
  // position then.
  struct DecisionInFlight {
    guidance::Group group;
    std::uint64_t sample_tick = 0;
    Eigen::Vector3d sender_p = Eigen::Vector3d::Zero();
  };
  std::map<std::tuple<std::uint64_t, std::uint64_t, guidance::AgentId, guidance::GroupId>,
           DecisionInFlight>
      decisions_in_flight_;
  // The decision this agent last sent as its group's leader (nullopt: it does not lead).
  std::optional<membership::DecisionKey> sent_key_;
  std::uint64_t decision_repeat_ticks_ = 1;
  std::vector<std::uint64_t> final_tick_;  // per sender, the tick of its final sample
  std::vector<bool> final_arrived_;        // and whether it had arrived then
  std::uint64_t link_sent_ = 0;
  std::uint64_t link_lost_ = 0;
};

// The ages and staleness of what a step used, measured at now_ns (CLOCK_REALTIME).
membership::TickTiming timing_of(const StepResult& r, std::int64_t now_ns, std::uint64_t tick);

// "The swarm moved on without me" (lockstep): an agent that was frozen or cut off longer than
// the lease was declared lost, and the others went on without it. In lockstep no live peer can
// be more than one tick ahead of an agent unless it stopped waiting for it; then the agent asks
// to rejoin and waits for the coordinator's answer without stepping. No DDS, no clocks.
class RejoinTracker {
 public:
  explicit RejoinTracker(guidance::AgentId self) : self_(self) {}
  // An accepted sample (not a rejoin request) of agent id, which this process counts lost or
  // not. Only live peers count: a lost agent that was let back publishes its first sample at
  // its rejoin tick, ahead of everyone (CI caught a healthy agent taking that for being left
  // behind).
  // The same for a state the gate rejected as too far ahead of this agent's tick.
  void on_sample(guidance::AgentId id, std::uint64_t tick, bool lost);
  // Whether this agent, at own_tick and not rejoining yet, was left behind: at least half of
  // the live peers heard are more than one tick ahead. One peer alone cannot make the others
  // believe they were dropped (a lying or forged sample far in the future).
  bool left_behind(std::uint64_t own_tick) const;
  // Asking to rejoin (left behind, or a restarted process).
  void ask() { rejoining_ = true; }
  bool rejoining() const { return rejoining_; }
  // A released sample: kept when it is the coordinator's answer to this agent's request.
  void on_released(const PeerState& p, std::uint64_t own_tick);
  // The answer, once: the rejoin is then done.
  std::optional<PeerState> take_answer();
  std::uint64_t newest_peer_tick() const { return newest_peer_tick_; }

 private:
  guidance::AgentId self_;
  std::map<guidance::AgentId, std::uint64_t> newest_;  // per live peer heard
  std::uint64_t newest_peer_tick_ = 0;
  bool rejoining_ = false;  // declared lost, asked to rejoin, not answered yet
  std::optional<PeerState> answer_;
};

}  // namespace skein::agent
