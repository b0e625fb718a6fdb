#include "skein/agent/agent_app.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "skein/agent/agent_core.hpp"
#include "skein/app/exit_codes.hpp"
#include "skein/app/role.hpp"
#include "skein/membership/decision_check.hpp"
#include "skein/sim/run_record.hpp"

namespace skein::agent {
namespace {

using app::Clock;
using app::seconds_since;

// Sleeps until the CLOCK_REALTIME instant t_ns (the common clock of a real-time swarm).
void sleep_until_realtime(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

// One agent process: its DDS endpoints and receive path around AgentCore, and the two time modes.
class AgentProcess {
 public:
  // rebuilds: participants this process built and dropped before (StuckDiscovery); started:
  // when the first one was built.
  AgentProcess(const AgentOptions& o, int rebuilds, Clock::time_point started)
      : o_(o),
        rebuilds_(rebuilds),
        started_(started),
        ls_(app::load(o.common)),
        core_(app::core_scenario(o.common, ls_), o.id,
              realtime() ? Pace::kRealtime : Pace::kLockstep),
        n_(ls_.s.agents.size()),
        who_("agent " + std::to_string(o.id)),
        part_(app::make_participant(o.common, ls_, "agent", o.id)),
        state_seats_(ls_.s, part_.secure(), {.supervisor = o.expect_supervisor}),
        supervisor_seat_(ls_.s, part_.secure(),
                         {.agents = false, .radar = false, .supervisor = o.expect_supervisor}),
        stuck_setup_(app::StuckDiscovery::setup_of(o.common, ls_.s, part_.secure())),
        state_w_(
            part_.make_writer<msg::AgentState>(
                {.max_instances = 1,
                 .heartbeat_period_s = app::per_tick_heartbeat_s(o.common, ls_.s.agents.size())}),
            ls_.s.faults.lease_s),
        event_w_(part_.make_writer<msg::Event>({})),
        decision_w_(part_.make_writer<msg::GroupDecision>({.max_instances = app::kGroupInstances})),
        inbox_(part_, ls_, who_, {.tracks = true, .decisions = true, .events = false},
               realtime() && o.common.link_layer == app::LinkLayer::kApp
                   ? app::realtime_link(ls_.s, o.id, o.common.speedup)
                   : transport::LinkEmulation{}),
        incarnation_(app::random_incarnation()),
        rejoin_(o.id) {
    inbox_.set_start_grace(app::start_grace_s(o.common));
    inbox_.set_lost_on_rejoin_request(!realtime());
    if (realtime()) {
      // Real time: peers step by their clocks, so a peer can lead by what clocks and a start
      // differ: a second of ticks, beyond the lockstep allowance.
      inbox_.set_ahead_policy(static_cast<std::uint64_t>(std::ceil(o.common.speedup / ls_.s.dt)) +
                                  transport::GateConfig{}.max_ticks_ahead,
                              /*hold=*/false);
    }
  }

  int run() {
    if (o_.rejoin && o_.common.mode != app::TimeMode::kLockstep) {
      std::fprintf(stderr, "%s: --rejoin works in lockstep only\n", who_.c_str());
      return app::kExitBadInput;
    }
    if (const Discovery d = discover(); d != Discovery::kComplete) {
      return d == Discovery::kRebuild ? app::kRebuildParticipant : app::kExitInternal;
    }
    PeerState first = core_.initial_state();
    if (o_.rejoin) {
      // A restarted agent: its state died with its predecessor. It asks to rejoin (its initial
      // sample carries the request) and takes the state the coordinator announces.
      first.rejoin_request = true;
      ask_to_rejoin();
      std::fprintf(stderr, "%s: restarted: asking to rejoin the swarm\n", who_.c_str());
    }
    if (!write_state(first) || !first_state_acknowledged()) {
      return app::kExitInternal;
    }
    return realtime() ? run_realtime() : run_lockstep();
  }

 private:
  bool realtime() const { return o_.common.mode == app::TimeMode::kRealtime; }

  // Every agent's state writer (ours included), the radar, and the readers of all peers, the
  // radar and (if expected) the supervisor, each known by its participant (app::ReaderSeats: a
  // bystander's reader does not stand in for a missing one). A discovery that takes longer than
  // a second says where it stands, and again whenever that changes. kRebuild: a discovery that
  // stopped moving (app::StuckDiscovery), before this agent wrote anything.
  // Lockstep: a discovery that stopped moving while the swarm flies on without this agent ends
  // without the agents it still waits for (flown_on_without()), instead of a rebuild: those
  // agents are gone, and their endpoints will never match. Seen twice: an agent whose peer was
  // SIGKILLed before it had matched the peer's writer rebuilt three times and timed out
  // (docs/known-problems.md#dies-during-discovery), and an agent restarted after another
  // agent's loss waited for the lost one's writer (`kill:2@1s,kill:3@2s,restart:3@4s`: it never
  // rejoined). Such an agent is lost to the others, and asks to rejoin once it sees them ahead.
  enum class Discovery { kComplete, kTimedOut, kRebuild };
  Discovery discover() {
    const int writers_needed = static_cast<int>(n_);
    std::string said;
    const auto progress = [&] {
      return std::to_string(inbox_.states_matched()) + " of " + std::to_string(writers_needed) +
             " agent-state writers, " + std::to_string(inbox_.tracks_matched()) + " of 1 radar, " +
             state_seats_.describe(state_w_.writer().matched_readers(), "state readers");
    };
    const auto complete = [&] {
      return inbox_.states_matched() >= writers_needed && inbox_.tracks_matched() >= 1 &&
             all_state_readers_matched();
    };
    app::StuckDiscovery stuck(stuck_setup_, who_, rebuilds_);
    app::GoneLook gone_look(stuck_setup_);
    bool rebuild = false;
    std::optional<FlownOn> without;
    app::Clock::time_point last_look{};
    const double left_s = o_.common.startup_timeout_s - app::seconds_since(started_);
    if (inbox_.wait_until(left_s, [&] {
          std::string now = progress();
          if (app::seconds_since(started_) > 1.0 && now != said) {
            said = now;
            std::fprintf(stderr, "%s: discovery: %s\n", who_.c_str(), said.c_str());
          }
          const bool done = complete();
          rebuild = stuck.stuck(now, done);
          if (done) {
            return true;
          }
          const bool settled = stuck.unchanged_s() > stuck.stuck_s();
          // At most every 200 ms: the peers' ticks are read from every state waiting.
          if (settled && app::seconds_since(last_look) > 0.2) {
            last_look = app::Clock::now();
            without = flown_on_without();
          }
          if (!without && gone_look.due(rebuild, settled)) {
            without = gone_without();
          }
          if (without) {
            rebuild = false;
            return true;
          }
          return rebuild;
        })) {
      if (without) {
        const std::string ids = app::id_list(without->agents);
        const std::string why = without->gone ? app::gone_reason(app::gone_s(stuck_setup_)) +
                                                    " and their endpoints did not match"
                                              : "the swarm flew on without them (peers at tick " +
                                                    std::to_string(without->peers_at) +
                                                    ") and their endpoints did not match for " +
                                                    app::number_text(stuck.stuck_s()) + " s";
        std::fprintf(stderr,
                     "%s: discovery complete after %.2f s without agents %s: %s (%s): each is "
                     "lost a lease from now unless heard\n",
                     who_.c_str(), app::seconds_since(started_), ids.c_str(), why.c_str(),
                     progress().c_str());
        inbox_.give_up_on(without->agents);
        return Discovery::kComplete;
      }
      if (rebuild) {
        std::fprintf(stderr, "%s: %s\n", who_.c_str(), stuck.why().c_str());
        return Discovery::kRebuild;
      }
      // One stable line per agent: the figure discovery is measured by (docs/distributed.md).
      const std::string after = rebuilds_ == 0
                                    ? std::string{}
                                    : ", after " + std::to_string(rebuilds_) +
                                          " participant rebuild" + (rebuilds_ > 1 ? "s" : "");
      std::fprintf(stderr, "%s: discovery complete after %.2f s (%s discovery): %s%s\n",
                   who_.c_str(), app::seconds_since(started_),
                   o_.common.discovery.server       ? "server"
                   : o_.common.discovery.static_edp ? "static"
                                                    : "simple",
                   progress().c_str(), after.c_str());
      return Discovery::kComplete;
    }
    const std::string known = app::participants_of(part_, inbox_, inbox_.agents_unmatched());
    std::fprintf(stderr, "%s: discovery timed out after %.0f s: %s (domain %d)%s%s\n", who_.c_str(),
                 o_.common.startup_timeout_s, progress().c_str(), o_.common.domain_id,
                 known.empty() ? "" : "; ", known.c_str());
    return Discovery::kTimedOut;
  }

  bool all_state_readers_matched() const {
    return state_seats_.empty(state_w_.writer().matched_readers()).empty();
  }

  // The agents whose endpoints this agent's discovery still waits for, when the swarm has flown
  // on without them (and without this agent): at least half of the peers whose states wait in
  // the reader are past tick 1, which in lockstep no peer can be while an agent is at tick 0
  // unless it stopped waiting for it (RejoinTracker's rule). nullopt: not so; or something
  // besides agents' endpoints is missing (the radar's and the supervisor's are waited for as
  // before), or this agent's own; or an agent is missing on one side only (its writer matched
  // and its reader not, or the other way): that is a one-sided match of a live peer
  // (docs/known-problems.md#one-sided-matches), which a rebuild repairs, not a dead one. Lockstep
  // only: real time has no rejoin; nor with a link model, unless this agent is a restarted one,
  // since there "left behind" is no tick gap and only a restarted agent asks without it.
  struct FlownOn {
    std::vector<guidance::AgentId> agents;  // given up
    std::uint64_t peers_at = 0;             // the newest tick of a peer waiting here
    bool gone = false;                      // gone_without(): their participants are gone
  };
  std::optional<FlownOn> flown_on_without() const {
    const std::optional<std::vector<guidance::AgentId>> missing = missing_agents();
    if (!missing) {
      return std::nullopt;
    }
    RejoinTracker peers(o_.id);
    for (const auto& [id, tick] : inbox_.newest_waiting_ticks()) {
      peers.on_sample(id, tick, /*lost=*/false);
    }
    if (!peers.left_behind(0)) {
      return std::nullopt;
    }
    return FlownOn{*missing, peers.newest_peer_tick()};
  }
  // The same where nobody flew on: the agents it waits for are gone (app::all_gone: their
  // participants were discovered here, then left or their leases expired, app::gone_s ago or more).
  // Seen: a peer SIGKILLed while every process was still discovering held them all: each
  // rebuilt three times and timed out (docs/known-problems.md#dies-during-discovery). An agent
  // never discovered is waited for as before: it may be one that has not started yet.
  std::optional<FlownOn> gone_without() const {
    const std::optional<std::vector<guidance::AgentId>> missing = missing_agents();
    if (!missing || !app::all_gone(part_, inbox_, *missing, app::gone_s(stuck_setup_))) {
      return std::nullopt;
    }
    return FlownOn{*missing, 0, /*gone=*/true};
  }
  // The agents whose endpoints are all that this agent's discovery still waits for, each missing
  // on both sides; nullopt otherwise, and where giving up on them is not for this agent to do
  // (the conditions of flown_on_without above).
  std::optional<std::vector<guidance::AgentId>> missing_agents() const {
    if (!app::may_give_up_at_start(o_.common, ls_.s, o_.rejoin) || inbox_.tracks_matched() < 1) {
      return std::nullopt;
    }
    std::optional<std::vector<guidance::AgentId>> missing =
        app::missing_on_both_sides(state_seats_, state_w_.writer().matched_readers(), inbox_);
    if (!missing || std::count(missing->begin(), missing->end(), o_.id) > 0) {
      return std::nullopt;
    }
    return missing;
  }

  // Waits until every reader our state writer matched has acknowledged our first sample (tick 0).
  // Discovery is asymmetric: our writer can match a reader (the supervisor's, say) before that
  // reader has matched our writer, and until then the reader drops what we send. On a busy host
  // that second match can come seconds later (a lost discovery datagram waits for the builtin
  // heartbeat), when the keep-last history no longer holds tick 0: the supervisor then reported
  // the samples lost and its record stalled at tick 0 (docs/known-problems.md). The supervisor is
  // outside the lockstep barrier, so nothing else held the swarm back for it. A reader
  // acknowledges only once it has matched our writer, so from here on every reader has tick 0.
  // A process can rebuild its participant at the start (app::StuckDiscovery): its reader leaves
  // and another comes. A rebuilt agent or radar holds the swarm at tick 0 by itself (the
  // barrier waits for its state or its frame), but the supervisor is outside the barrier: its
  // reader must be matched again, or it would find the swarm gone on without it. Only the
  // supervisor's: an agent killed at the start (a fault at 0 s) never comes back, and waiting
  // for its reader would fail the start. Nor does a supervisor killed there (`kill:supervisor`,
  // which the swarm is to fly through): a seat empty for longer than a rebuild takes (the
  // rebuild's grace and 10 s more) is given up, saying so.
  bool first_state_acknowledged() {
    const app::Clock::time_point start = app::Clock::now();
    const bool peers_may_rebuild = app::StuckDiscovery::may_rebuild(stuck_setup_);
    const double back_s = app::StuckDiscovery::grace_s(stuck_setup_) + 10.0;
    std::optional<app::Clock::time_point> seat_empty_since;
    bool given_up = false;
    bool said = false;
    const auto all_acknowledged = [&] {
      if (!state_w_.writer().wait_for_acknowledgments(std::chrono::milliseconds(100))) {
        return false;
      }
      if (!peers_may_rebuild || given_up ||
          supervisor_seat_.empty(state_w_.writer().matched_readers()).empty()) {
        return true;
      }
      if (!seat_empty_since) {
        seat_empty_since = app::Clock::now();
      } else if (app::seconds_since(*seat_empty_since) > back_s) {
        std::fprintf(stderr,
                     "%s: the supervisor's state reader left and has not come back in %.0f s: "
                     "flying on without it\n",
                     who_.c_str(), back_s);
        given_up = true;
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a reader to come back
      return false;
    };
    // "the 8 readers its state writer matched (7 of 7 state readers matched, and 1 other)": the
    // swarm's seats, and readers outside them (the launcher's watcher, a bystander).
    const auto readers = [&] {
      const std::vector<std::string> matched = state_w_.writer().matched_readers();
      const std::size_t seated = state_seats_.size() - state_seats_.empty(matched).size();
      const std::size_t others = matched.size() > seated ? matched.size() - seated : 0;
      return "the " + std::to_string(matched.size()) + " readers its state writer matched (" +
             state_seats_.describe(matched, "state readers") +
             (others == 0   ? std::string{}
              : others == 1 ? std::string{", and 1 other"}
                            : ", and " + std::to_string(others) + " others") +
             ")";
    };
    while (!all_acknowledged()) {
      state_w_.keep_alive();  // a long wait must not look like a dead agent to the peers
      const double waited = app::seconds_since(start);
      if (waited > o_.common.startup_timeout_s) {
        std::fprintf(stderr,
                     "%s: tick 0 not acknowledged by every one of %s after %.0f s (a reader that "
                     "never matched this agent's writer: domain %d)\n",
                     who_.c_str(), readers().c_str(), o_.common.startup_timeout_s,
                     o_.common.domain_id);
        return false;
      }
      if (!said && waited > 1.0) {
        said = true;
        std::fprintf(stderr,
                     "%s: tick 0 not yet acknowledged by every one of %s: waiting (up to %.0f "
                     "s)\n",
                     who_.c_str(), readers().c_str(), o_.common.startup_timeout_s);
      }
    }
    if (said) {
      std::fprintf(stderr, "%s: tick 0 acknowledged by every state reader after %.1f s\n",
                   who_.c_str(), app::seconds_since(start));
    }
    return true;
  }

  // Hands everything received so far through the receive path to the core; tracks the latest
  // tick-0 publish time (the real-time epoch).
  void pump() {
    const app::Inbox::Pumped& in = inbox_.pump(late_, tick_reference());
    for (const auto& [id, tick] : in.ahead) {
      rejoin_.on_sample(id, tick, inbox_.watch().lost(id));
    }
    for (const auto& [id, tick] : in.heard) {
      rejoin_.on_sample(id, tick, inbox_.watch().lost(id));
      if (realtime() && id != o_.id && inbox_.watch().lost(id)) {
        // A false loss (starved, or behind a lossy link): heard again, admitted again.
        inbox_.watch().revive(id);
        core_.readmit(id);
        std::fprintf(stderr,
                     "%s: agent %u heard again at tick %llu (its tick %llu): admitted again\n",
                     who_.c_str(), id, static_cast<unsigned long long>(core_.tick()),
                     static_cast<unsigned long long>(tick));
      }
    }
    for (const msg::AgentState& m : in.released.agent_states) {
      const PeerState p = transport::from_msg(m);
      if (p.tick == 0) {
        latest_tick0_ns_ = std::max(latest_tick0_ns_, p.publish_ns);
      }
      // A live peer's own request is its loss (Inbox::set_lost_on_rejoin_request), already.
      if (p.rejoin_request && p.id != o_.id && inbox_.watch().lost(p.id)) {
        core_.request_rejoin(p.id);  // only the coordinator's core answers
      }
      rejoin_.on_released(p, core_.tick());
      core_.offer_state(p);
    }
    for (const msg::RadarTrack& m : in.released.radar_tracks) {
      const transport::RadarTrackValues v = transport::from_msg(m);
      for (const guidance::TrackSet& set : v.agents) {
        core_.offer_tracks(v.tick, set, v.publish_time_ns);
      }
    }
    for (const msg::GroupDecision& m : in.released.group_decisions) {
      const transport::GroupDecisionValues v = transport::from_msg(m);
      // Its own (a participant's readers get its own writers' samples). An agent that
      // rejoined knows only its own group: it cannot check the others'; one that is rejoining
      // never computed the ticks those decisions are about.
      if (v.publisher == o_.id || core_.partial_table() || rejoin_.rejoining()) {
        continue;
      }
      if (!realtime()) {
        pending_decisions_.push_back(v);
        continue;
      }
      // Real time: the leader is the authority on its group (AgentCore::offer_decision); only a
      // member's copy has to agree with it.
      core_.offer_decision(v.tick, v.publisher, v.group);
      if (std::find(v.group.members.begin(), v.group.members.end(), o_.id) !=
          v.group.members.end()) {
        pending_decisions_.push_back(v);
      }
    }
    check_decisions();
    report_liveliness(in);
  }

  // The tick the receive gate measures a peer's lead from (transport::GateTime::tick): in
  // lockstep this agent's, in real time the clock's once the epoch is agreed; none while
  // rejoining, since the answer comes from a swarm far ahead.
  std::optional<std::uint64_t> tick_reference() const {
    if (rejoin_.rejoining()) {
      return std::nullopt;
    }
    std::uint64_t t = core_.tick();
    if (epoch_ns_) {
      const double since = static_cast<double>(app::realtime_ns() - *epoch_ns_);
      if (since > 0.0) {
        t = std::max(t, static_cast<std::uint64_t>(since / period_ns()));
      }
    }
    return t;
  }

  // Real time: one tick on the wall clock [ns].
  double period_ns() const { return ls_.s.dt / o_.common.speedup * 1e9; }

  // Rejoin announcements from an agent that is not the coordinator: ignored by the core,
  // counted by the gate.
  void count_foreign_announcements() {
    for (const auto& [sender, who] : core_.take_foreign_announcements()) {
      inbox_.count_reject(transport::TopicId::kAgentState, transport::RejectReason::kNotCoordinator,
                          "agent_state from agent " + std::to_string(sender) +
                              ": announces the rejoin of agent " + std::to_string(who) +
                              ", but agent " + std::to_string(core_.coordinator()) +
                              " coordinates");
    }
  }

  // Losses of peers (their state writer's lease expired) and of the radar (its track writer's):
  // the barrier stops waiting for them, and every detection is logged and published as an event.
  void report_liveliness(const app::Inbox::Pumped& in) {
    for (const membership::Loss& l : in.losses) {
      report_loss(l);
    }
    if (!in.radar_changed) {
      return;
    }
    if (inbox_.radar_live()) {
      std::fprintf(stderr, "%s: the radar is back at tick %llu\n", who_.c_str(),
                   static_cast<unsigned long long>(core_.tick()));
      return;
    }
    std::fprintf(stderr,
                 "%s: the radar is silent at tick %llu: holding the last tracks for %.1f s, then "
                 "flying on without (guidance keeps the avoided obstacle's last track)\n",
                 who_.c_str(), static_cast<unsigned long long>(core_.tick()),
                 ls_.s.faults.radar_hold_s);
    sim::EventRecord ev = fault_event(membership::FaultEvent::kRadarSilent);
    ev.detail = "hold_s=" + app::number_text(ls_.s.faults.radar_hold_s) + " by " + who_;
    publish_event(ev, membership::kFaultEventIndexBase + o_.id + 1000U * fault_events_++);
  }

  void report_loss(const membership::Loss& l) {
    if (l.id == o_.id) {
      return;
    }
    std::fprintf(stderr, "%s: agent %u lost at tick %llu: %s (lease %.0f ms)\n", who_.c_str(), l.id,
                 static_cast<unsigned long long>(core_.tick()),
                 membership::describe_silence(l).c_str(), ls_.s.faults.lease_s * 1e3);
    sim::EventRecord ev = fault_event(membership::FaultEvent::kAgentLost);
    ev.agent = l.id;
    ev.detail = (l.asked_to_rejoin ? std::string("asked_to_rejoin")
                 : l.heard         ? "silent_ms=" + std::to_string(l.silence_ns / 1'000'000)
                                   : std::string("never_heard")) +
                " last_tick=" + std::to_string(l.last_tick) + " by " + who_;
    publish_event(ev, membership::kFaultEventIndexBase + o_.id + 1000U * fault_events_++);
  }

  // A fault event of this tick: every agent that detects it says so, so its index within the
  // tick comes after the group events, by detector.
  sim::EventRecord fault_event(membership::FaultEvent type) const {
    sim::EventRecord ev;
    ev.type = std::string(membership::to_string(type));
    ev.tick = core_.tick();
    ev.t = static_cast<double>(core_.tick()) * ls_.s.dt;
    return ev;
  }

  void publish_event(const sim::EventRecord& ev, std::uint32_t index) {
    msg::Event m;
    if (!transport::to_msg(ev, ls_.hash, who_, index, m)) {
      throw std::runtime_error("event " + ev.type + " does not fit the Event type's bounds");
    }
    app::write_reliably(event_w_, m, o_.common.stall_timeout_s);
  }

  void check_decisions() {
    auto it = pending_decisions_.begin();
    while (it != pending_decisions_.end()) {
      std::string why;
      const auto v = check_.check(it->tick, membership::key_of(it->group), &why);
      if (v == membership::DecisionCheck::Verdict::kPending) {
        ++it;
        continue;
      }
      if (v == membership::DecisionCheck::Verdict::kMismatch) {
        check_.count_mismatch();
        std::fprintf(stderr, "%s: group decision differs (%u so far): %s\n", who_.c_str(),
                     check_.mismatches(), why.c_str());
      }
      it = pending_decisions_.erase(it);
    }
  }

  bool write_state(PeerState p, const membership::TickTiming& timing = {}) {
    p.incarnation = incarnation_;
    p.gate_rejects = inbox_.gate().rejects();
    p.timing = timing;
    p.publish_ns = app::realtime_ns();
    if (state_w_.write(transport::to_msg(p, ls_.hash), o_.common.stall_timeout_s)) {
      return true;
    }
    std::fprintf(stderr, "%s: could not publish tick %llu for %.0f s\n", who_.c_str(),
                 static_cast<unsigned long long>(p.tick), o_.common.stall_timeout_s);
    return false;
  }

  // Publishes what step k produced: the next state, the events and decisions of the groups
  // this agent leads.
  bool publish(std::uint64_t k, const StepResult& r, membership::TickTiming timing) {
    timing.decision_mismatches = check_.mismatches();
    if (!write_state(r.next, timing)) {
      return false;
    }
    // Each group event is published once, by the leader of the group it names.
    for (std::size_t i = 0; i < r.events.size(); ++i) {
      if (r.events[i].leader == o_.id) {
        publish_event(sim::to_record(r.events[i], k),
                      membership::group_event_index(i, o_.id, core_.partial_table()));
      }
    }
    std::vector<const guidance::Group*> decided = check_.record(k, core_.groups(), o_.id);
    if (realtime()) {
      // Real time: the core says what to send (its group when it changed and every second, the
      // other half of its split first), so that members adopt it (docs/network.md).
      decided.clear();
      for (const guidance::Group& g : r.decisions) {
        decided.push_back(&g);
      }
    }
    for (const guidance::Group* g : decided) {
      transport::GroupDecisionValues v;
      v.tick = k;
      v.t = static_cast<double>(k) * ls_.s.dt;
      v.scenario_hash = ls_.hash;
      v.group = *g;
      v.publisher = o_.id;
      msg::GroupDecision m;
      if (transport::to_msg(v, m)) {
        app::write_reliably(decision_w_, m, o_.common.stall_timeout_s);
      }
    }
    check_decisions();
    return true;
  }

  int finish() {
    const membership::PeerWatch& w = inbox_.watch();
    if (w.suspected() > 0) {
      std::fprintf(stderr,
                   "%s: %llu lease expiries while a peer or this agent was late were suspected, "
                   "not declared; %llu of them were heard again in time (this agent went %llu "
                   "times half a lease or more without reading its inputs)\n",
                   who_.c_str(), static_cast<unsigned long long>(w.suspected()),
                   static_cast<unsigned long long>(w.cleared()),
                   static_cast<unsigned long long>(w.starved()));
    }
    if (const AgentCore::Consistency& c = core_.consistency();
        c.adopted + c.left + c.readmitted > 0) {
      std::fprintf(stderr,
                   "%s: consistency: %llu leaders' decisions adopted, left a leader that no longer "
                   "counted it %llu times, %llu peers admitted again\n",
                   who_.c_str(), static_cast<unsigned long long>(c.adopted),
                   static_cast<unsigned long long>(c.left),
                   static_cast<unsigned long long>(c.readmitted));
    }
    if (const std::optional<transport::DatagramCounts> d = part_.datagram_counts()) {
      std::fprintf(stderr,
                   "%s: dds link: %llu datagrams received, %llu dropped, %llu held for their "
                   "delay\n",
                   who_.c_str(), static_cast<unsigned long long>(d->received),
                   static_cast<unsigned long long>(d->dropped),
                   static_cast<unsigned long long>(d->delayed));
    }
    const membership::RadarWatch& r = inbox_.radar_watch();
    if (r.suspected() > 0) {
      std::fprintf(stderr,
                   "%s: the radar's lease expired %llu times while this agent was late: "
                   "suspected, not declared; alive again in time %llu times\n",
                   who_.c_str(), static_cast<unsigned long long>(r.suspected()),
                   static_cast<unsigned long long>(r.cleared()));
    }
    // Linger until every reader has acknowledged the final samples (bounded).
    state_w_.writer().wait_for_acknowledgments(std::chrono::seconds(5));
    event_w_.wait_for_acknowledgments(std::chrono::seconds(5));
    decision_w_.wait_for_acknowledgments(std::chrono::seconds(5));
    return app::kExitOk;
  }

  // How many more samples the lockstep barrier needs at least: one per missing state, and one
  // radar frame if any agent's tracks are missing. Samples the gate still holds (link emulation)
  // are due without a new arrival: then any sample, or the timeout, wakes the loop.
  std::uint64_t samples_needed() const {
    if (inbox_.gate().pending() > 0) {
      return 1;
    }
    const AgentCore::MissingInputs m = core_.missing_inputs(live(), inbox_.radar_live());
    return std::max<std::uint64_t>(1, m.states + (m.tracks > 0 ? 1 : 0));
  }

  const std::set<guidance::AgentId>& live() const { return inbox_.watch().live(); }

  std::string missing_text() const {
    std::string miss;
    for (guidance::AgentId id : core_.missing(live(), inbox_.radar_live())) {
      miss += ' ';
      miss += std::to_string(id);
    }
    return miss;
  }

  void ask_to_rejoin() {
    rejoin_.ask();
    rejoin_asked_ = Clock::now();
  }

  // Rejoining: the answer (then this agent is back at the announced tick), or a wait. Returns
  // false while still waiting; rc is set when the agent gives up or cannot publish.
  bool rejoined(std::optional<int>& rc) {
    if (const std::optional<PeerState> answer = rejoin_.take_answer()) {
      const PeerState first = core_.rejoin_self(*answer);
      std::fprintf(stderr,
                   "%s: rejoining at tick %llu as group %u of its own (answered by agent %u); its "
                   "vehicle flew blind on its last command until then\n",
                   who_.c_str(), static_cast<unsigned long long>(first.tick), answer->rejoin_group,
                   answer->id);
      if (!write_state(first)) {
        rc = app::kExitInternal;
      }
      return true;
    }
    if (seconds_since(rejoin_asked_) > o_.common.stall_timeout_s) {
      std::fprintf(stderr, "%s: no answer to the rejoin request in %.0f s: leaving the run\n",
                   who_.c_str(), o_.common.stall_timeout_s);
      rc = app::kExitLeftBehind;
    }
    return false;
  }

  int run_lockstep() {
    Clock::time_point tick_started = Clock::now();
    for (;;) {
      const std::uint64_t gen = inbox_.generation();
      pump();
      // With a link model live peers may lead by the link's delay, or more while this agent's
      // samples to them are lost: there "left behind" is not a tick gap (docs/network.md).
      if (!ls_.s.network.enabled && rejoin_.left_behind(core_.tick()) && state_w_.last()) {
        std::fprintf(stderr,
                     "%s: the swarm is at tick %llu and this agent at %llu: it was declared lost "
                     "while frozen or cut off; asking to rejoin\n",
                     who_.c_str(), static_cast<unsigned long long>(rejoin_.newest_peer_tick()),
                     static_cast<unsigned long long>(core_.tick()));
        ask_to_rejoin();
        pending_decisions_.clear();             // about ticks this agent will never compute
        state_w_.last()->rejoin_request(true);  // keep_alive() writes it again until answered
        state_w_.rewrite();
      }
      if (rejoin_.rejoining()) {
        std::optional<int> rc;
        if (!rejoined(rc)) {
          if (rc) {
            return *rc;
          }
          state_w_.keep_alive();
          inbox_.wait(gen, std::chrono::milliseconds(20));
          continue;
        }
        if (rc) {
          return *rc;
        }
        tick_started = Clock::now();
      }
      bool progressed = false;
      while (core_.ready(live(), inbox_.radar_live())) {
        const std::uint64_t k = core_.tick();
        const StepResult r = core_.step(live(), inbox_.radar_live());
        count_foreign_announcements();
        for (guidance::AgentId id : core_.take_rejoined()) {
          inbox_.watch().revive(id);
          if (id != o_.id) {
            std::fprintf(stderr, "%s: agent %u rejoined at tick %llu, as a group of its own\n",
                         who_.c_str(), id, static_cast<unsigned long long>(k));
          }
        }
        if (!publish(k, r, timing_of(r, app::realtime_ns(), k))) {
          return app::kExitInternal;
        }
        progressed = true;
        tick_started = Clock::now();
        if (r.finished) {
          return finish();
        }
      }
      if (progressed) {
        continue;
      }
      if (seconds_since(tick_started) > o_.common.stall_timeout_s) {
        std::fprintf(stderr, "%s: tick %llu waited %.0f s for agents%s (states or radar tracks)\n",
                     who_.c_str(), static_cast<unsigned long long>(core_.tick()),
                     o_.common.stall_timeout_s, missing_text().c_str());
        return app::kExitInternal;
      }
      state_w_.keep_alive();
      inbox_.wait(gen, std::chrono::milliseconds(20), samples_needed());
    }
  }

  int run_realtime() {
    // Tick 0 is a barrier (every agent's initial state and its tracks), which also agrees the
    // epoch: every agent sees the same tick-0 samples, hence the same latest publish time.
    const Clock::time_point t0 = Clock::now();
    for (;;) {
      const std::uint64_t gen = inbox_.generation();
      pump();
      if (core_.ready(live(), inbox_.radar_live())) {
        break;
      }
      state_w_.keep_alive();
      if (seconds_since(t0) > o_.common.stall_timeout_s) {
        std::fprintf(stderr, "%s: real-time start waited %.0f s for the tick-0 states of%s\n",
                     who_.c_str(), o_.common.stall_timeout_s, missing_text().c_str());
        return app::kExitInternal;
      }
      inbox_.wait(gen, std::chrono::milliseconds(50));
    }
    const std::int64_t epoch =
        o_.common.start_at_ns > 0 ? o_.common.start_at_ns : latest_tick0_ns_ + kEpochMarginNs;
    epoch_ns_ = epoch;
    const double period_ns = this->period_ns();
    for (;;) {
      const std::uint64_t k = core_.tick();
      const std::int64_t boundary =
          epoch + static_cast<std::int64_t>(static_cast<double>(k) * period_ns);
      sleep_until_realtime(boundary);
      pump();
      const std::int64_t now = app::realtime_ns();
      const std::uint64_t left = core_.consistency().left;
      const StepResult r = core_.step_newest(live(), inbox_.radar_live());
      if (core_.consistency().left > left) {
        std::fprintf(stderr,
                     "%s: its leader no longer counts it (it was declared lost): flying on as "
                     "group %u of its own from tick %llu\n",
                     who_.c_str(), AgentCore::kReadmittedGroupBase + o_.id,
                     static_cast<unsigned long long>(k));
      }
      membership::TickTiming timing = timing_of(r, now, k);
      timing.lateness_us = (now - boundary) / 1000;
      timing.deadline_missed = static_cast<double>(now - boundary) >= period_ns;
      late_ = timing.deadline_missed;
      if (!publish(k, r, timing)) {
        return app::kExitInternal;
      }
      if (r.finished) {
        return finish();
      }
    }
  }

  const AgentOptions o_;
  const int rebuilds_;
  const Clock::time_point started_;
  const app::LoadedScenario ls_;
  AgentCore core_;
  const std::size_t n_;
  const std::string who_;
  transport::Participant part_;
  const app::ReaderSeats state_seats_;
  const app::ReaderSeats supervisor_seat_;        // none without a supervisor
  const app::StuckDiscovery::Setup stuck_setup_;  // the swarm's, for every rebuild
  app::LiveWriter<msg::AgentState> state_w_;
  transport::Writer<msg::Event> event_w_;
  transport::Writer<msg::GroupDecision> decision_w_;
  app::Inbox inbox_;
  const std::uint64_t incarnation_;
  RejoinTracker rejoin_;
  Clock::time_point rejoin_asked_{};
  std::uint32_t fault_events_ = 0;
  membership::DecisionCheck check_;
  std::vector<transport::GroupDecisionValues> pending_decisions_;
  std::int64_t latest_tick0_ns_ = 0;
  std::optional<std::int64_t> epoch_ns_;  // real time: tick 0 on the clock, once agreed
  bool late_ = false;  // real time: this agent's last step began a period or more late
};

}  // namespace

int run_agent(const AgentOptions& o) { return app::run_with_rebuilds<AgentProcess>(o); }

}  // namespace skein::agent
