#include "skein/obstacle_sensor/radar_app.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <set>
#include <vector>

#include "skein/agent/peer_watch.hpp"
#include "skein/guidance/sensing.hpp"
#include "skein/obstacle_sensor/frame_assembler.hpp"
#include "skein/scenario/scenario.hpp"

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
  const guidance::RadarModel model = scenario::radar_model(ls.s);
  transport::Participant part = app::make_participant(o.common, "radar", 0);
  auto wake = std::make_shared<transport::WakeSignal>();
  transport::Writer<msg::RadarTrack> tracks_w =
      part.make_writer<msg::RadarTrack>({.liveliness_lease_s = ls.s.faults.lease_s});
  transport::Reader<msg::AgentState> states_r = app::make_state_reader(part, ls, wake);
  const std::vector<guidance::AgentId> ids = app::agent_ids(ls.s);
  agent::PeerWatch watch(ids);
  Clock::time_point last_assert = Clock::now();
  std::optional<msg::RadarTrack> last_written;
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
  Clock::time_point last_sample = Clock::now();
  // Lockstep: one frame per tick, once every live agent's state of the tick is in. Real time:
  // a frame of whatever came since the radar last woke.
  FrameAssembler frames(ids, o.common.mode == app::TimeMode::kLockstep);
  const FrameAssembler::WaitedFor waited_for = [&](guidance::AgentId id) {
    return done.count(id) == 0 && !watch.lost(id);
  };
  // Runs until every agent has ended its run or is lost.
  auto remaining = [&] {
    std::size_t r = 0;
    for (guidance::AgentId id : ids) {
      r += waited_for(id) ? 1U : 0U;
    }
    return r;
  };
  // Writes the frames; a frame of more agents than one sample holds goes out in pieces.
  auto publish = [&](std::vector<Frame> ready) -> int {
    for (Frame& whole : ready) {
      for (Frame& f : split_frame(std::move(whole), msg::RADAR_TRACK_MAX_AGENTS)) {
        transport::RadarTrackValues v;
        v.tick = f.tick;
        v.t = f.t;
        v.scenario_hash = ls.hash;
        v.incarnation = incarnation;
        v.agents = std::move(f.agents);
        v.publish_time_ns = app::realtime_ns();
        msg::RadarTrack out;
        if (!transport::to_msg(v, out)) {
          std::fprintf(stderr, "radar: more than %u obstacles do not fit one agent's tracks\n",
                       msg::RADAR_TRACK_MAX_TRACKS);
          return 2;
        }
        last_written = out;
        last_assert = Clock::now();
        if (!app::write_reliably(tracks_w, out, o.common.stall_timeout_s)) {
          std::fprintf(stderr, "radar: could not publish the frame of tick %llu\n",
                       static_cast<unsigned long long>(v.tick));
          return 1;
        }
      }
    }
    return 0;
  };
  while (remaining() > 0) {
    const std::uint64_t gen = wake->generation();
    states.clear();
    states_r.drain(states);
    const transport::GateTime now{0, seconds_since(t_start)};
    for (const auto& s : states) {
      if (gate.accept(s.msg, now).accepted() && !s.msg.rejoin_request()) {
        watch.on_sample(s.msg.agent_id(), s.writer_guid, s.msg.tick(), s.msg.publish_time_ns(),
                        s.msg.last_sample());
      }
    }
    for (const agent::Loss& l : app::take_losses(states_r, watch)) {
      std::fprintf(stderr, "radar: agent %u lost (silent %.0f ms): no more tracks for it\n", l.id,
                   static_cast<double>(l.silence_ns) / 1e6);
    }
    // The radar writes only when agents step: while the swarm waits, it writes its last frame
    // again (a duplicate readers ignore) to renew its liveliness (assert_liveliness() alone did
    // not, across processes; see the agent).
    if (last_written &&
        Clock::now() - last_assert > std::chrono::duration<double>(ls.s.faults.lease_s / 4.0)) {
      tracks_w.write(*last_written);
      last_assert = Clock::now();
    }
    transport::Released released;
    gate.release(now, released);
    for (const msg::AgentState& m : released.agent_states) {
      const agent::PeerState p = app::peer_from_msg(m);
      if (p.rejoin_agent != guidance::kNoAgent) {
        watch.revive(p.rejoin_agent);  // a lost agent rejoins: the radar runs until it ends too
        frames.rejoins_at(p.rejoin_agent, p.rejoin_tick);
      }
      if (p.rejoin_request) {
        continue;  // a repeat of a lost agent's last sample: no new tracks
      }
      if (p.final) {
        done.insert(p.id);
        continue;
      }
      guidance::TrackSet set;
      guidance::radar_tracks_into(model, p.id, p.state, ls.s.obstacles, p.tick, p.t, set);
      frames.add(p.tick, p.t, std::move(set));
    }
    if (const int rc = publish(frames.take_ready(waited_for)); rc != 0) {
      return rc;
    }
    if (!states.empty()) {
      last_sample = Clock::now();
    } else if (seconds_since(last_sample) > o.common.stall_timeout_s) {
      std::fprintf(stderr,
                   "radar: no agent state for %.0f s; %zu of %zu agents finished, %zu lost\n",
                   o.common.stall_timeout_s, done.size(), n, watch.losses().size());
      return 1;
    }
    if (states.empty()) {
      // Sleep until the oldest frame can be complete (one state per agent it waits for).
      wake->wait_for_change(gen, std::chrono::milliseconds(20),
                            std::max<std::size_t>(1, frames.missing_in_oldest(waited_for)));
    }
  }
  if (const int rc = publish(frames.take_all()); rc != 0) {
    return rc;
  }
  tracks_w.wait_for_acknowledgments(std::chrono::seconds(5));
  return 0;
}

}  // namespace skein::obstacle_sensor
