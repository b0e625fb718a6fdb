#include "skein/agent/agent_app.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "skein/agent/agent_core.hpp"
#include "skein/agent/decision_check.hpp"
#include "skein/agent/peer_watch.hpp"
#include "skein/sim/run_record.hpp"

namespace skein::agent {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Sleeps until the CLOCK_REALTIME instant t_ns (the common clock of a real-time swarm).
void sleep_until_realtime(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

// One agent process: its DDS endpoints, receive gate and core, and the two time modes.
class AgentProcess {
 public:
  explicit AgentProcess(const AgentOptions& o)
      : o_(o),
        ls_(app::load(o.common)),
        core_(ls_.s, o.id),
        n_(ls_.s.agents.size()),
        who_("agent " + std::to_string(o.id)),
        part_(app::make_participant(o.common, "agent", o.id)),
        wake_(std::make_shared<transport::WakeSignal>()),
        state_w_(part_.make_writer<msg::AgentState>(
            {.max_instances = 1, .liveliness_lease_s = ls_.s.faults.lease_s})),
        event_w_(part_.make_writer<msg::Event>({})),
        decision_w_(part_.make_writer<msg::GroupDecision>({.max_instances = 64})),
        states_r_(app::make_state_reader(part_, ls_, wake_)),
        tracks_r_(part_.make_reader<msg::RadarTrack>(
            {.liveliness_lease_s = ls_.s.faults.lease_s, .wake = wake_})),
        decisions_r_(part_.make_reader<msg::GroupDecision>({.max_instances = 64, .wake = wake_})),
        gate_(app::gate_config(ls_), app::reject_logger(who_)),
        incarnation_(app::random_incarnation()),
        watch_(core_.agent_ids()) {}

  int run() {
    if (o_.rejoin && o_.common.mode != app::TimeMode::kLockstep) {
      std::fprintf(stderr, "%s: --rejoin works in lockstep only\n", who_.c_str());
      return 2;
    }
    if (!discover()) {
      return 1;
    }
    if (o_.rejoin) {
      // A restarted agent: its state died with its predecessor. It asks to rejoin (its initial
      // sample carries the request) and takes the state the coordinator announces.
      PeerState hello = core_.initial_state();
      hello.rejoin_request = true;
      rejoining_ = true;
      rejoin_asked_ = Clock::now();
      std::fprintf(stderr, "%s: restarted: asking to rejoin the swarm\n", who_.c_str());
      if (!write_state(hello, {})) {
        return 1;
      }
      return run_lockstep();
    }
    if (!write_state(core_.initial_state(), {})) {
      return 1;
    }
    return o_.common.mode == app::TimeMode::kRealtime ? run_realtime() : run_lockstep();
  }

 private:
  // Every agent's state writer (ours included), the radar, and the readers of all peers, the
  // radar and (if expected) the supervisor.
  bool discover() {
    const int writers_needed = static_cast<int>(n_);
    const int readers_needed = static_cast<int>(n_) + 1 + (o_.expect_supervisor ? 1 : 0);
    for (;;) {
      const std::uint64_t gen = wake_->generation();
      if (states_r_.matched() >= writers_needed && tracks_r_.matched() >= 1 &&
          state_w_.matched() >= readers_needed) {
        return true;
      }
      if (seconds_since(t_start_) > o_.common.startup_timeout_s) {
        std::fprintf(stderr,
                     "%s: discovery timed out after %.0f s: %d of %d agent-state writers, %d "
                     "radar, %d of %d state readers matched (domain %d)\n",
                     who_.c_str(), o_.common.startup_timeout_s, states_r_.matched(), writers_needed,
                     tracks_r_.matched(), state_w_.matched(), readers_needed, o_.common.domain_id);
        return false;
      }
      wake_->wait_for_change(gen, std::chrono::milliseconds(20));
    }
  }

  // Hands everything received so far through the receive gate to the core; returns whether
  // anything arrived. Tracks the latest tick-0 publish time (the real-time epoch).
  bool pump() {
    states_.clear();
    tracks_.clear();
    decisions_.clear();
    states_r_.drain(states_);
    tracks_r_.drain(tracks_);
    decisions_r_.drain(decisions_);
    const transport::GateTime now{core_.tick(), seconds_since(t_start_)};
    for (const auto& s : states_) {
      // A rejoin request does not make its writer the agent's current one: a restarted agent's
      // dead predecessor must still be declared lost (its expiry is the loss) before it rejoins.
      if (gate_.accept(s.msg, now).accepted() && !s.msg.rejoin_request()) {
        watch_.on_sample(s.msg.agent_id(), s.writer_guid, s.msg.tick(), s.msg.publish_time_ns(),
                         s.msg.last_sample());
        // Live peers only: a lost agent that was let back publishes its first sample at its
        // rejoin tick, ahead of us, before we count it live again (CI caught a healthy agent
        // taking that for "the swarm moved on without me").
        if (s.msg.agent_id() != o_.id && !watch_.lost(s.msg.agent_id())) {
          newest_peer_tick_ = std::max<std::uint64_t>(newest_peer_tick_, s.msg.tick());
        }
      }
    }
    for (const auto& t : tracks_) {
      gate_.accept(t.msg, now);
    }
    for (const auto& d : decisions_) {
      gate_.accept(d.msg, now);
    }
    released_ = transport::Released{};
    gate_.release(now, released_);
    for (const msg::AgentState& m : released_.agent_states) {
      const PeerState p = app::peer_from_msg(m);
      if (p.tick == 0) {
        latest_tick0_ns_ = std::max(latest_tick0_ns_, p.publish_ns);
      }
      if (p.rejoin_request && p.id != o_.id && watch_.lost(p.id)) {
        core_.request_rejoin(p.id);  // only the coordinator's core answers
      }
      if (p.rejoin_agent == o_.id && rejoining_ && p.rejoin_tick > core_.tick()) {
        rejoin_offer_ = p;
      }
      core_.offer_state(p);
    }
    for (const msg::RadarTrack& m : released_.radar_tracks) {
      const transport::RadarTrackValues v = transport::from_msg(m);
      for (const guidance::TrackSet& set : v.agents) {
        core_.offer_tracks(v.tick, set, v.publish_time_ns);
      }
    }
    for (const msg::GroupDecision& m : released_.group_decisions) {
      const transport::GroupDecisionValues v = transport::from_msg(m);
      // An agent that rejoined knows only its own group: it cannot check the others'; one that
      // is rejoining never computed the ticks those decisions are about.
      if (v.group.leader != o_.id && !core_.partial_table() && !rejoining_) {
        pending_decisions_.push_back(v);
      }
    }
    check_decisions();
    handle_liveliness();
    return !states_.empty() || !tracks_.empty() || !decisions_.empty();
  }

  // Losses of peers (their state writer's lease expired) and of the radar (its track writer's):
  // the barrier stops waiting for them, and every detection is logged and published as an event.
  void handle_liveliness() {
    for (const Loss& l : app::take_losses(states_r_, watch_)) {
      if (l.id == o_.id) {
        continue;
      }
      std::fprintf(stderr,
                   "%s: agent %u lost at tick %llu: silent for %.0f ms since its sample of "
                   "tick %llu (lease %.0f ms)\n",
                   who_.c_str(), l.id, static_cast<unsigned long long>(core_.tick()),
                   static_cast<double>(l.silence_ns) / 1e6,
                   static_cast<unsigned long long>(l.last_tick), ls_.s.faults.lease_s * 1e3);
      sim::EventRecord ev;
      ev.type = "agent_lost";
      ev.tick = core_.tick();
      ev.t = static_cast<double>(core_.tick()) * ls_.s.dt;
      ev.agent = l.id;
      ev.detail = "silent_ms=" + std::to_string(l.silence_ns / 1'000'000) +
                  " last_tick=" + std::to_string(l.last_tick) + " by " + who_;
      publish_fault_event(ev);
    }
    events_.clear();
    tracks_r_.drain_events(events_);
    for (const transport::ReaderEvent& e : events_) {
      if (e.kind == transport::ReaderEventKind::kWriterLost && radar_live_) {
        radar_live_ = false;
        std::fprintf(stderr,
                     "%s: the radar is silent at tick %llu: holding the last tracks for "
                     "%.1f s, then flying on without (guidance keeps the avoided obstacle's "
                     "last track)\n",
                     who_.c_str(), static_cast<unsigned long long>(core_.tick()),
                     ls_.s.faults.radar_hold_s);
        sim::EventRecord ev;
        ev.type = "radar_silent";
        ev.tick = core_.tick();
        ev.t = static_cast<double>(core_.tick()) * ls_.s.dt;
        ev.detail = "hold_s=" + app::number_text(ls_.s.faults.radar_hold_s) + " by " + who_;
        publish_fault_event(ev);
      } else if (e.kind == transport::ReaderEventKind::kWriterAlive && !radar_live_) {
        radar_live_ = true;
        std::fprintf(stderr, "%s: the radar is back at tick %llu\n", who_.c_str(),
                     static_cast<unsigned long long>(core_.tick()));
      }
    }
  }

  // A fault event (agent_lost, radar_silent): every agent that detects it says so, so its index
  // within the tick comes after the group events, by detector.
  void publish_fault_event(const sim::EventRecord& ev) {
    app::write_reliably(
        event_w_,
        app::to_msg(ev, ls_, who_, app::kFaultEventIndexBase + o_.id + 1000U * fault_events_++),
        o_.common.stall_timeout_s);
  }

  // While waiting, say we are alive: MANUAL_BY_TOPIC liveliness is renewed by every write, and a
  // lockstep swarm waiting for a lost peer writes nothing for up to a lease. DataWriter::
  // assert_liveliness() alone did not renew it across processes here (peers waiting for a killed
  // agent were declared lost with it in 3 of 15 runs), so the last sample is written again: a
  // duplicate that every reader ignores (same agent, same tick).
  void keep_alive() {
    const auto now = Clock::now();
    if (last_written_ &&
        now - last_assert_ > std::chrono::duration<double>(ls_.s.faults.lease_s / 4.0)) {
      state_w_.write(*last_written_);
      last_assert_ = now;
    }
  }

  void check_decisions() {
    auto it = pending_decisions_.begin();
    while (it != pending_decisions_.end()) {
      std::string why;
      const DecisionCheck::Verdict v = check_.check(it->tick, key_of(it->group), &why);
      if (v == DecisionCheck::Verdict::kPending) {
        ++it;
        continue;
      }
      if (v == DecisionCheck::Verdict::kMismatch) {
        check_.count_mismatch();
        std::fprintf(stderr, "%s: group decision differs (%u so far): %s\n", who_.c_str(),
                     check_.mismatches(), why.c_str());
      }
      it = pending_decisions_.erase(it);
    }
  }

  bool write_state(const PeerState& p, const app::TickTiming& timing) {
    last_written_ = app::to_msg(p, ls_, incarnation_, timing);
    last_assert_ = Clock::now();
    if (app::write_reliably(state_w_, *last_written_, o_.common.stall_timeout_s)) {
      return true;
    }
    std::fprintf(stderr, "%s: could not publish tick %llu for %.0f s\n", who_.c_str(),
                 static_cast<unsigned long long>(p.tick), o_.common.stall_timeout_s);
    return false;
  }

  // Publishes what step k produced: the next state, the events and decisions of the groups
  // this agent leads.
  bool publish(std::uint64_t k, const StepResult& r, app::TickTiming timing) {
    timing.decision_mismatches = check_.mismatches();
    if (!write_state(r.next, timing)) {
      return false;
    }
    // Each group event is published once, by the leader of the group it names.
    const std::uint32_t base = core_.partial_table() ? app::kRejoinedEventIndexBase : 0U;
    for (std::size_t i = 0; i < r.events.size(); ++i) {
      if (r.events[i].leader == o_.id) {
        app::write_reliably(event_w_,
                            app::to_msg(sim::to_record(r.events[i], k), ls_, who_,
                                        base + static_cast<std::uint32_t>(i)),
                            o_.common.stall_timeout_s);
      }
    }
    for (const guidance::Group* g : check_.record(k, core_.groups(), o_.id)) {
      transport::GroupDecisionValues v;
      v.tick = k;
      v.t = static_cast<double>(k) * ls_.s.dt;
      v.scenario_hash = ls_.hash;
      v.group = *g;
      msg::GroupDecision m;
      if (transport::to_msg(v, m)) {
        app::write_reliably(decision_w_, m, o_.common.stall_timeout_s);
      }
    }
    check_decisions();
    return true;
  }

  int finish() {
    // Linger until every reader has acknowledged the final samples (bounded).
    state_w_.wait_for_acknowledgments(std::chrono::seconds(5));
    event_w_.wait_for_acknowledgments(std::chrono::seconds(5));
    decision_w_.wait_for_acknowledgments(std::chrono::seconds(5));
    return 0;
  }

  // How many more samples the lockstep barrier needs at least: one per missing state, and one
  // radar frame if any agent's tracks are missing. Samples the gate still holds (link emulation)
  // are due without a new arrival: then any sample, or the timeout, wakes the loop.
  std::uint64_t samples_needed() const {
    if (gate_.pending() > 0) {
      return 1;
    }
    const AgentCore::MissingInputs m = core_.missing_inputs(watch_.live(), radar_live_);
    return std::max<std::uint64_t>(1, m.states + (m.tracks > 0 ? 1 : 0));
  }

  std::string missing_text() const {
    std::string miss;
    for (guidance::AgentId id : core_.missing(watch_.live(), radar_live_)) {
      miss += ' ';
      miss += std::to_string(id);
    }
    return miss;
  }

  int run_lockstep() {
    Clock::time_point tick_started = Clock::now();
    for (;;) {
      const std::uint64_t gen = wake_->generation();
      pump();
      // In lockstep no peer can be more than one tick ahead of us, unless it stopped waiting for
      // us: we were frozen (SIGSTOP) or cut off longer than the lease and declared lost. Then we
      // ask to rejoin, and wait for the coordinator's answer without stepping.
      if (!rejoining_ && newest_peer_tick_ > core_.tick() + 1 && last_written_) {
        std::fprintf(stderr,
                     "%s: the swarm is at tick %llu and this agent at %llu: it was declared lost "
                     "while frozen or cut off; asking to rejoin\n",
                     who_.c_str(), static_cast<unsigned long long>(newest_peer_tick_),
                     static_cast<unsigned long long>(core_.tick()));
        rejoining_ = true;
        rejoin_asked_ = Clock::now();
        pending_decisions_.clear();           // about ticks this agent will never compute
        last_written_->rejoin_request(true);  // keep_alive() writes it again until answered
        state_w_.write(*last_written_);
        last_assert_ = Clock::now();
      }
      if (rejoining_) {
        if (rejoin_offer_) {
          const PeerState first = core_.rejoin_self(*rejoin_offer_);
          std::fprintf(stderr,
                       "%s: rejoining at tick %llu as group %u of its own (answered by agent %u); "
                       "its vehicle flew blind on its last command until then\n",
                       who_.c_str(), static_cast<unsigned long long>(first.tick),
                       rejoin_offer_->rejoin_group, rejoin_offer_->id);
          rejoining_ = false;
          rejoin_offer_.reset();
          if (!write_state(first, {})) {
            return 1;
          }
          tick_started = Clock::now();
        } else {
          if (seconds_since(rejoin_asked_) > o_.common.stall_timeout_s) {
            std::fprintf(stderr, "%s: no answer to the rejoin request in %.0f s: leaving the run\n",
                         who_.c_str(), o_.common.stall_timeout_s);
            return kExitLeftBehind;
          }
          keep_alive();
          wake_->wait_for_change(gen, std::chrono::milliseconds(20));
          continue;
        }
      }
      bool progressed = false;
      while (core_.ready(watch_.live(), radar_live_)) {
        const std::uint64_t k = core_.tick();
        const StepResult r = core_.step(watch_.live(), radar_live_);
        for (guidance::AgentId id : core_.take_rejoined()) {
          watch_.revive(id);
          if (id != o_.id) {
            std::fprintf(stderr, "%s: agent %u rejoined at tick %llu, as a group of its own\n",
                         who_.c_str(), id, static_cast<unsigned long long>(k));
          }
        }
        if (!publish(k, r, app::timing_of(r, app::realtime_ns(), k))) {
          return 1;
        }
        progressed = true;
        tick_started = Clock::now();
        if (r.finished) {
          return finish();
        }
      }
      if (!progressed && seconds_since(tick_started) > o_.common.stall_timeout_s) {
        std::fprintf(stderr, "%s: tick %llu waited %.0f s for agents%s (states or radar tracks)\n",
                     who_.c_str(), static_cast<unsigned long long>(core_.tick()),
                     o_.common.stall_timeout_s, missing_text().c_str());
        return 1;
      }
      if (!progressed) {
        keep_alive();
        wake_->wait_for_change(gen, std::chrono::milliseconds(20), samples_needed());
      }
    }
  }

  int run_realtime() {
    // Tick 0 is a barrier (every agent's initial state and its tracks), which also agrees the
    // epoch: every agent sees the same tick-0 samples, hence the same latest publish time.
    const Clock::time_point t0 = Clock::now();
    for (;;) {
      const std::uint64_t gen = wake_->generation();
      pump();
      if (core_.ready(watch_.live(), radar_live_)) {
        break;
      }
      keep_alive();
      if (seconds_since(t0) > o_.common.stall_timeout_s) {
        std::fprintf(stderr, "%s: real-time start waited %.0f s for the tick-0 states of%s\n",
                     who_.c_str(), o_.common.stall_timeout_s, missing_text().c_str());
        return 1;
      }
      wake_->wait_for_change(gen, std::chrono::milliseconds(50));
    }
    const std::int64_t epoch =
        o_.common.start_at_ns > 0 ? o_.common.start_at_ns : latest_tick0_ns_ + kEpochMarginNs;
    const double period_ns = ls_.s.dt / o_.common.speedup * 1e9;
    for (;;) {
      const std::uint64_t k = core_.tick();
      const std::int64_t boundary =
          epoch + static_cast<std::int64_t>(static_cast<double>(k) * period_ns);
      sleep_until_realtime(boundary);
      pump();
      const std::int64_t now = app::realtime_ns();
      const StepResult r = core_.step_newest(watch_.live(), radar_live_);
      app::TickTiming timing = app::timing_of(r, now, k);
      timing.lateness_us = (now - boundary) / 1000;
      timing.deadline_missed = static_cast<double>(now - boundary) >= period_ns;
      if (!publish(k, r, timing)) {
        return 1;
      }
      if (r.finished) {
        return finish();
      }
    }
  }

  const AgentOptions o_;
  const app::LoadedScenario ls_;
  AgentCore core_;
  const std::size_t n_;
  const std::string who_;
  const Clock::time_point t_start_ = Clock::now();
  transport::Participant part_;
  std::shared_ptr<transport::WakeSignal> wake_;
  transport::Writer<msg::AgentState> state_w_;
  transport::Writer<msg::Event> event_w_;
  transport::Writer<msg::GroupDecision> decision_w_;
  transport::Reader<msg::AgentState> states_r_;
  transport::Reader<msg::RadarTrack> tracks_r_;
  transport::Reader<msg::GroupDecision> decisions_r_;
  transport::ReceiveGate gate_;
  const std::uint64_t incarnation_;
  PeerWatch watch_;
  bool radar_live_ = true;
  Clock::time_point last_assert_ = Clock::now();
  std::uint32_t fault_events_ = 0;
  std::uint64_t newest_peer_tick_ = 0;
  bool rejoining_ = false;  // declared lost, asked to rejoin, not answered yet
  Clock::time_point rejoin_asked_{};
  std::optional<PeerState> rejoin_offer_;  // the coordinator's answer
  std::optional<msg::AgentState> last_written_;
  std::vector<transport::ReaderEvent> events_;
  DecisionCheck check_;
  std::vector<transport::GroupDecisionValues> pending_decisions_;
  std::int64_t latest_tick0_ns_ = 0;
  std::vector<transport::Sample<msg::AgentState>> states_;
  std::vector<transport::Sample<msg::RadarTrack>> tracks_;
  std::vector<transport::Sample<msg::GroupDecision>> decisions_;
  transport::Released released_;
};

}  // namespace

int run_agent(const AgentOptions& o) {
  AgentProcess p(o);
  return p.run();
}

}  // namespace skein::agent
