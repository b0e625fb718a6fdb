// The radar's frames: which agents' tracks go out together, and when (no DDS, no clocks).
//
// Lockstep (barrier): the frame of tick k goes out once every agent the radar still waits for
// has its tracks of tick k in it, or has already sent a later tick (its state of k will never
// come: a keep-last history overwrote it, or it rejoined past k). Frames go out in tick order.
// A state of a tick whose frame already went out (a straggler) gets a frame of its own at once,
// so no agent's tracks are ever withheld. A rejoined agent is waited for from its rejoin tick on.
// Real time (no barrier): every frame goes out as soon as it is asked for.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "skein/guidance/types.hpp"

namespace skein::obstacle_sensor {

struct Frame {
  std::uint64_t tick = 0;
  double t = 0.0;                          // simulation time of the tick [s]
  std::vector<guidance::TrackSet> agents;  // in agent id order
};

// A frame of more than max_agents agents as several frames of the same tick, in order (a sample
// holds at most msg::RADAR_TRACK_MAX_AGENTS). max_agents 0 is taken as 1.
std::vector<Frame> split_frame(Frame f, std::size_t max_agents);

class FrameAssembler {
 public:
  // waited_for(id): the radar still expects states from id (it is neither lost nor finished).
  using WaitedFor = std::function<bool(guidance::AgentId)>;

  FrameAssembler(std::vector<guidance::AgentId> ids, bool barrier);

  // The tracks computed from id's state of tick (tracks.agent_id is the agent).
  void add(std::uint64_t tick, double t, guidance::TrackSet tracks);
  // id rejoins the swarm at tick: waited for from that tick on.
  void rejoins_at(guidance::AgentId id, std::uint64_t tick);

  // The frames that can go out now, in tick order (stragglers' frames first).
  std::vector<Frame> take_ready(const WaitedFor& waited_for);
  // Every frame still gathering (the run is over): in tick order.
  std::vector<Frame> take_all();

  // How many agents the oldest gathering frame still waits for (0: none gathering).
  std::size_t missing_in_oldest(const WaitedFor& waited_for) const;
  std::size_t gathering() const { return gathering_.size(); }

 private:
  struct Gathering {
    double t = 0.0;
    std::map<guidance::AgentId, guidance::TrackSet> agents;
  };
  std::size_t missing(std::uint64_t tick, const Gathering& g, const WaitedFor& waited_for) const;
  // The stragglers' frames, then gathering frames in tick order: those complete for waited_for,
  // or all of them (nullptr).
  std::vector<Frame> take(const WaitedFor* waited_for);
  static Frame to_frame(std::uint64_t tick, Gathering&& g);

  const std::vector<guidance::AgentId> ids_;
  const bool barrier_;
  std::map<std::uint64_t, Gathering> gathering_;
  std::vector<Frame> stragglers_;
  std::map<guidance::AgentId, std::uint64_t> newest_tick_;
  std::map<guidance::AgentId, std::uint64_t> joins_at_;
  std::optional<std::uint64_t> sent_through_;  // newest tick whose frame went out
};

}  // namespace skein::obstacle_sensor
