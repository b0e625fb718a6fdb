#include "skein/agent/agent_app.hpp"

#include <chrono>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "skein/agent/agent_core.hpp"
#include "skein/sim/simulator.hpp"

namespace skein::agent {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int run_agent(const AgentOptions& o) {
  const app::LoadedScenario ls = app::load(o.common);
  AgentCore core(ls.s, o.id);
  const std::size_t n = ls.s.agents.size();
  const std::string who = "agent " + std::to_string(o.id);

  transport::Participant part = app::make_participant(o.common, "agent", o.id);
  auto wake = std::make_shared<transport::WakeSignal>();
  transport::Writer<msg::AgentState> state_w =
      part.make_writer<msg::AgentState>({.max_instances = 1});
  transport::Writer<msg::Event> event_w = part.make_writer<msg::Event>({});
  transport::Reader<msg::AgentState> states_r = part.make_reader<msg::AgentState>(
      {.max_instances = n + app::kUnknownInstanceHeadroom, .wake = wake});
  transport::Reader<msg::RadarTrack> tracks_r = part.make_reader<msg::RadarTrack>(
      {.max_instances = n + app::kUnknownInstanceHeadroom, .wake = wake});
  transport::ReceiveGate gate(app::gate_config(ls), app::reject_logger(who));
  const std::uint64_t incarnation = app::random_incarnation();

  // Discovery: every agent's state writer (ours included), the radar, and the readers of all
  // peers, the radar and (if expected) the supervisor.
  const int writers_needed = static_cast<int>(n);
  const int readers_needed = static_cast<int>(n) + 1 + (o.expect_supervisor ? 1 : 0);
  const Clock::time_point t_start = Clock::now();
  for (;;) {
    const std::uint64_t gen = wake->generation();
    if (states_r.matched() >= writers_needed && tracks_r.matched() >= 1 &&
        state_w.matched() >= readers_needed) {
      break;
    }
    if (seconds_since(t_start) > o.common.startup_timeout_s) {
      std::fprintf(stderr,
                   "%s: discovery timed out after %.0f s: %d of %d agent-state writers, %d radar, "
                   "%d of %d state readers matched (domain %d)\n",
                   who.c_str(), o.common.startup_timeout_s, states_r.matched(), writers_needed,
                   tracks_r.matched(), state_w.matched(), readers_needed, o.common.domain_id);
      return 1;
    }
    wake->wait_for_change(gen, std::chrono::milliseconds(20));
  }

  std::set<guidance::AgentId> live(core.agent_ids().begin(), core.agent_ids().end());
  std::vector<transport::Sample<msg::AgentState>> states;
  std::vector<transport::Sample<msg::RadarTrack>> tracks;
  transport::Released released;
  state_w.write(app::to_msg(core.initial_state(), ls, incarnation));
  Clock::time_point tick_started = Clock::now();
  for (;;) {
    const std::uint64_t gen = wake->generation();
    states.clear();
    tracks.clear();
    states_r.drain(states);
    tracks_r.drain(tracks);
    const transport::GateTime now{core.tick(), seconds_since(t_start)};
    for (const auto& s : states) {
      gate.accept(s.msg, now);
    }
    for (const auto& t : tracks) {
      gate.accept(t.msg, now);
    }
    released = transport::Released{};
    gate.release(now, released);
    for (const msg::AgentState& m : released.agent_states) {
      core.offer_state(app::peer_from_msg(m));
    }
    for (const msg::RadarTrack& m : released.radar_tracks) {
      const transport::RadarTrackValues v = transport::from_msg(m);
      core.offer_tracks(v.tick, v.tracks);
    }
    bool progressed = false;
    while (core.ready(live, true)) {
      const std::uint64_t k = core.tick();
      const StepResult r = core.step(live);
      if (!app::write_reliably(state_w, app::to_msg(r.next, ls, incarnation),
                               o.common.stall_timeout_s)) {
        std::fprintf(stderr, "%s: could not publish tick %llu for %.0f s\n", who.c_str(),
                     static_cast<unsigned long long>(r.next.tick), o.common.stall_timeout_s);
        return 1;
      }
      // Each group event is published once, by the leader of the group it names.
      for (std::size_t i = 0; i < r.events.size(); ++i) {
        if (r.events[i].leader == o.id) {
          app::write_reliably(
              event_w,
              app::to_msg(sim::to_record(r.events[i], k), ls, who, static_cast<std::uint32_t>(i)),
              o.common.stall_timeout_s);
        }
      }
      progressed = true;
      tick_started = Clock::now();
      if (r.finished) {
        // Linger until every reader has acknowledged the final sample (bounded).
        state_w.wait_for_acknowledgments(std::chrono::seconds(5));
        event_w.wait_for_acknowledgments(std::chrono::seconds(5));
        return 0;
      }
    }
    if (!progressed && seconds_since(tick_started) > o.common.stall_timeout_s) {
      std::string miss;
      for (guidance::AgentId id : core.missing(live, true)) {
        miss += " " + std::to_string(id);
      }
      std::fprintf(stderr, "%s: tick %llu waited %.0f s for agents%s (states or radar tracks)\n",
                   who.c_str(), static_cast<unsigned long long>(core.tick()),
                   o.common.stall_timeout_s, miss.c_str());
      return 1;
    }
    if (!progressed) {
      wake->wait_for_change(gen, std::chrono::milliseconds(100));
    }
  }
}

}  // namespace skein::agent
