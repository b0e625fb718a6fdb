// Link emulation on the receive path (real time): between the receive gate's validation and the
// samples' release, each sample is lost, or held for a delay counted from its arrival.
//
// The caller supplies the draws (the agent: the scenario's link model, app::realtime_link), so
// they are a function of (seed, topic, sender, receiver, tick) alone, never of arrival order or
// of the clock. The start of a run (tick 0) and a writer's last sample pass untouched: they are
// the handshake and the end of the run, which the link model never loses (docs/network.md).
// Off by default: pass-through. Lockstep emulates the link in AgentCore instead, in ticks.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "skein/transport/topic_names.hpp"

namespace skein::transport {

struct LinkEmulation {
  // The fate of the sample of `tick` from `sender` (agent id; 0 for the radar and events; the
  // leader for a group decision): nullopt when it is lost, else its delay from arrival [s].
  using Draw =
      std::function<std::optional<double>(TopicId topic, std::uint32_t sender, std::uint64_t tick)>;
  Draw draw;  // empty: off
  bool enabled() const { return static_cast<bool>(draw); }
};

}  // namespace skein::transport
