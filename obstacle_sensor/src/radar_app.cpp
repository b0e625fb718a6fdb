#include "skein/obstacle_sensor/radar_app.hpp"

#include <chrono>
#include <cstdio>
#include <set>
#include <vector>

#include "skein/guidance/sensing.hpp"
#include "skein/sim/simulator.hpp"

namespace skein::obstacle_sensor {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int run_radar(const RadarOptions& o) {
  const app::LoadedScenario ls = app::load(o.common);
  const std::size_t n = ls.s.agents.size();
  const guidance::RadarModel model = sim::radar_model(ls.s);
  transport::Participant part = app::make_participant(o.common, "radar", 0);
  auto wake = std::make_shared<transport::WakeSignal>();
  transport::Writer<msg::RadarTrack> tracks_w =
      part.make_writer<msg::RadarTrack>({.max_instances = n});
  transport::Reader<msg::AgentState> states_r = part.make_reader<msg::AgentState>(
      {.max_instances = n + app::kUnknownInstanceHeadroom, .wake = wake});
  transport::ReceiveGate gate(app::gate_config(ls), app::reject_logger("radar"));
  const std::uint64_t incarnation = app::random_incarnation();

  const Clock::time_point t_start = Clock::now();
  const int readers_needed = static_cast<int>(n);  // every agent reads the tracks
  for (;;) {
    const std::uint64_t gen = wake->generation();
    if (states_r.matched() >= static_cast<int>(n) && tracks_w.matched() >= readers_needed) {
      break;
    }
    if (seconds_since(t_start) > o.common.startup_timeout_s) {
      std::fprintf(stderr, "radar: discovery timed out: %d of %zu agents, %d of %d track readers\n",
                   states_r.matched(), n, tracks_w.matched(), readers_needed);
      return 1;
    }
    wake->wait_for_change(gen, std::chrono::milliseconds(20));
  }

  std::set<guidance::AgentId> done;
  std::vector<transport::Sample<msg::AgentState>> states;
  guidance::TrackSet set;
  Clock::time_point last_sample = Clock::now();
  while (done.size() < n) {
    const std::uint64_t gen = wake->generation();
    states.clear();
    states_r.drain(states);
    const transport::GateTime now{0, seconds_since(t_start)};
    for (const auto& s : states) {
      gate.accept(s.msg, now);
    }
    transport::Released released;
    gate.release(now, released);
    for (const msg::AgentState& m : released.agent_states) {
      const agent::PeerState p = app::peer_from_msg(m);
      if (p.final) {
        done.insert(p.id);
        continue;
      }
      guidance::radar_tracks_into(model, p.id, p.state, ls.s.obstacles, p.tick, p.t, set);
      transport::RadarTrackValues v;
      v.tick = p.tick;
      v.t = p.t;
      v.scenario_hash = ls.hash;
      v.incarnation = incarnation;
      v.tracks = set;
      v.publish_time_ns = app::realtime_ns();
      msg::RadarTrack out;
      if (!transport::to_msg(v, out)) {
        std::fprintf(stderr, "radar: %zu obstacles do not fit one RadarTrack\n",
                     v.tracks.tracks.size());
        return 2;
      }
      if (!app::write_reliably(tracks_w, out, o.common.stall_timeout_s)) {
        std::fprintf(stderr, "radar: could not publish tick %llu\n",
                     static_cast<unsigned long long>(p.tick));
        return 1;
      }
    }
    if (!states.empty()) {
      last_sample = Clock::now();
    } else if (seconds_since(last_sample) > o.common.stall_timeout_s) {
      std::fprintf(stderr, "radar: no agent state for %.0f s; %zu of %zu agents finished\n",
                   o.common.stall_timeout_s, done.size(), n);
      return 1;
    }
    if (states.empty()) {
      wake->wait_for_change(gen, std::chrono::milliseconds(100));
    }
  }
  tracks_w.wait_for_acknowledgments(std::chrono::seconds(5));
  return 0;
}

}  // namespace skein::obstacle_sensor
