#include "skein/obstacle_sensor/radar_app.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "skein/app/exit_codes.hpp"
#include "skein/app/role.hpp"
#include "skein/guidance/sensing.hpp"
#include "skein/obstacle_sensor/frame_assembler.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein::obstacle_sensor {
namespace {

// The radar process: the agents' states in, their tracks out.
class RadarProcess {
 public:
  // rebuilds: participants this process built and dropped before (app::StuckDiscovery).
  RadarProcess(const RadarOptions& o, int rebuilds, app::Clock::time_point started)
      : o_(o),
        rebuilds_(rebuilds),
        started_(started),
        ls_(app::load(o.common)),
        model_(scenario::radar_model(ls_.s)),
        ids_(app::agent_ids(ls_.s)),
        part_(app::make_participant(o.common, ls_, "radar", 0)),
        track_seats_(ls_.s, part_.secure(), {.radar = false, .supervisor = false}),
        tracks_w_(
            part_.make_writer<msg::RadarTrack>(
                {.heartbeat_period_s = app::per_tick_heartbeat_s(o.common, ls_.s.agents.size())}),
            ls_.s.faults.lease_s),
        inbox_(part_, ls_, "radar", {}),
        incarnation_(app::random_incarnation()),
        // Lockstep: one frame per tick, once every live agent's state of the tick is in. Real
        // time: a frame of whatever came since the radar last woke.
        frames_(ids_, o.common.mode == app::TimeMode::kLockstep) {
    inbox_.set_start_grace(app::start_grace_s(o.common));
  }

  int run() {
    const int n = static_cast<int>(ids_.size());  // every agent writes states and reads tracks
    const auto progress = [&] {
      return std::to_string(inbox_.states_matched()) + " of " + std::to_string(n) + " agents, " +
             track_seats_.describe(tracks_w_.writer().matched_readers(), "agents' track readers");
    };
    const app::StuckDiscovery::Setup setup =
        app::StuckDiscovery::setup_of(o_.common, ls_.s, part_.secure());
    app::StuckDiscovery stuck(setup, "radar", rebuilds_);
    app::GoneLook gone_look(setup);
    bool rebuild = false;
    std::vector<guidance::AgentId> gone;
    if (!inbox_.wait_until(o_.common.startup_timeout_s - app::seconds_since(started_), [&] {
          // Every agent's own track reader: the supervisor's is not one of them.
          const bool complete = inbox_.states_matched() >= n &&
                                track_seats_.empty(tracks_w_.writer().matched_readers()).empty();
          rebuild = stuck.stuck(progress(), complete);
          if (!complete &&
              gone_look.due(rebuild, /*settled=*/stuck.unchanged_s() > stuck.stuck_s())) {
            gone = gone_agents(app::gone_s(setup));
            if (!gone.empty()) {
              rebuild = false;
              return true;
            }
          }
          return rebuild || complete;
        })) {
      const std::string known = app::participants_of(part_, inbox_, inbox_.agents_unmatched());
      std::fprintf(stderr, "radar: discovery timed out: %s%s%s\n", progress().c_str(),
                   known.empty() ? "" : "; ", known.c_str());
      return app::kExitInternal;
    }
    if (!gone.empty()) {
      std::fprintf(stderr,
                   "radar: discovery complete after %.2f s without agents %s: %s and their "
                   "endpoints did not match (%s): each is lost a lease from now unless heard\n",
                   app::seconds_since(started_), app::id_list(gone).c_str(),
                   app::gone_reason(app::gone_s(setup)).c_str(), progress().c_str());
      inbox_.give_up_on(gone);
    }
    if (rebuild) {  // nothing written yet
      std::fprintf(stderr, "radar: %s\n", stuck.why().c_str());
      return app::kRebuildParticipant;
    }
    app::Clock::time_point last_sample = app::Clock::now();
    while (remaining() > 0) {
      const std::uint64_t gen = inbox_.generation();
      const app::Inbox::Pumped& in = inbox_.pump();
      for (const membership::Loss& l : in.losses) {
        std::fprintf(stderr, "radar: agent %u lost (%s): no more tracks for it\n", l.id,
                     membership::describe_silence(l).c_str());
      }
      // The radar writes only when agents step: while the swarm waits, it renews its liveliness.
      tracks_w_.keep_alive();
      for (const msg::AgentState& m : in.released.agent_states) {
        track(transport::from_msg(m));
      }
      if (const int rc = publish(frames_.take_ready(waited_for())); rc != 0) {
        return rc;
      }
      if (in.received > 0) {
        last_sample = app::Clock::now();
        continue;
      }
      if (app::seconds_since(last_sample) > o_.common.stall_timeout_s) {
        std::fprintf(
            stderr, "radar: no agent state for %.0f s; %zu of %zu agents finished, %zu lost\n",
            o_.common.stall_timeout_s, done_.size(), ids_.size(), inbox_.watch().losses().size());
        return app::kExitInternal;
      }
      // Sleep until the oldest frame can be complete (one state per agent it waits for).
      inbox_.wait(gen, std::chrono::milliseconds(20),
                  std::max<std::size_t>(1, frames_.missing_in_oldest(waited_for())));
    }
    if (const int rc = publish(frames_.take_all()); rc != 0) {
      return rc;
    }
    tracks_w_.writer().wait_for_acknowledgments(std::chrono::seconds(5));
    return app::kExitOk;
  }

 private:
  // Lockstep: the agents this discovery waits for when each is missing on both sides (its state
  // writer and its track reader) and its participant is gone (app::all_gone), as an agent's
  // discovery gives up on them (agent_app.cpp, gone_without); empty otherwise. Seen: the radar
  // still waiting for a dead agent's track reader rebuilt three times and timed out, and the
  // agents that had started waited at tick 0 for its frames.
  std::vector<guidance::AgentId> gone_agents(double gone_s) const {
    if (!app::may_give_up_at_start(o_.common, ls_.s, /*restarted=*/false)) {
      return {};
    }
    const std::optional<std::vector<guidance::AgentId>> missing =
        app::missing_on_both_sides(track_seats_, tracks_w_.writer().matched_readers(), inbox_);
    if (!missing || !app::all_gone(part_, inbox_, *missing, gone_s)) {
      return {};
    }
    return *missing;
  }
  // The agents whose states a frame still waits for: not finished and not lost.
  FrameAssembler::WaitedFor waited_for() const {
    return
        [this](guidance::AgentId id) { return done_.count(id) == 0 && !inbox_.watch().lost(id); };
  }
  // Runs until every agent has ended its run or is lost.
  std::size_t remaining() const {
    const FrameAssembler::WaitedFor w = waited_for();
    return static_cast<std::size_t>(std::count_if(ids_.begin(), ids_.end(), w));
  }

  void track(const membership::PeerState& p) {
    if (p.rejoin_agent != guidance::kNoAgent) {
      inbox_.watch().revive(p.rejoin_agent);  // a lost agent rejoins: run until it ends too
      frames_.rejoins_at(p.rejoin_agent, p.rejoin_tick);
    }
    if (p.rejoin_request) {
      return;  // a repeat of a lost agent's last sample: no new tracks
    }
    if (p.final) {
      done_.insert(p.id);
      return;
    }
    guidance::TrackSet set;
    guidance::radar_tracks_into(model_, p.id, p.state, ls_.s.obstacles, p.tick, p.t, set);
    frames_.add(p.tick, p.t, std::move(set));
  }

  // Writes the frames; a frame of more agents than one sample holds goes out in pieces.
  int publish(std::vector<Frame> ready) {
    for (Frame& whole : ready) {
      for (Frame& f : split_frame(std::move(whole), msg::RADAR_TRACK_MAX_AGENTS)) {
        transport::RadarTrackValues v;
        v.tick = f.tick;
        v.t = f.t;
        v.scenario_hash = ls_.hash;
        v.incarnation = incarnation_;
        v.agents = std::move(f.agents);
        v.publish_time_ns = app::realtime_ns();
        v.gate_rejects = inbox_.gate().rejects();
        msg::RadarTrack out;
        if (!transport::to_msg(v, out)) {
          std::fprintf(stderr, "radar: more than %u obstacles do not fit one agent's tracks\n",
                       msg::RADAR_TRACK_MAX_TRACKS);
          return app::kExitBadInput;
        }
        if (!tracks_w_.write(out, o_.common.stall_timeout_s)) {
          std::fprintf(stderr, "radar: could not publish the frame of tick %llu\n",
                       static_cast<unsigned long long>(v.tick));
          return app::kExitInternal;
        }
      }
    }
    return 0;
  }

  const RadarOptions o_;
  const int rebuilds_;
  const app::Clock::time_point started_;
  const app::LoadedScenario ls_;
  const guidance::RadarModel model_;
  const std::vector<guidance::AgentId> ids_;
  transport::Participant part_;
  const app::ReaderSeats track_seats_;
  app::LiveWriter<msg::RadarTrack> tracks_w_;
  app::Inbox inbox_;
  const std::uint64_t incarnation_;
  FrameAssembler frames_;
  std::set<guidance::AgentId> done_;
};

}  // namespace

int run_radar(const RadarOptions& o) { return app::run_with_rebuilds<RadarProcess>(o); }

}  // namespace skein::obstacle_sensor
