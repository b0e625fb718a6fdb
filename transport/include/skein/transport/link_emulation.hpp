// Link emulation on the receive path: a delay, a uniform jitter and a loss probability, all
// seeded, between the receive gate's validation and the samples' release.
//
// Every draw is a function of (seed, topic, sender, receiver, tick), never of arrival order, so
// a lockstep run with emulation is as repeatable as one without; and in ticks a sample of tick k
// is due at the receiver's tick k + delay (+ jitter), whenever it happened to arrive. Off by
// default: pass-through. No scenario key or flag reaches it yet (issue 12 wires the link model).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "skein/transport/topic_names.hpp"

namespace skein::transport {

struct LinkEmulation {
  enum class Unit : std::uint8_t {
    kTicks,    // delay and jitter in ticks (lockstep): due at receiver tick ≥ sample tick + delay
    kSeconds,  // delay and jitter in seconds (real time): due at arrival time + delay
  };
  Unit unit = Unit::kTicks;
  double delay = 0.0;             // fixed delay [ticks or s], ≥ 0
  double jitter = 0.0;            // extra delay drawn uniformly in [0, jitter] [ticks or s], ≥ 0
  double loss_probability = 0.0;  // probability that a sample is lost [-], in [0, 1]
  std::uint64_t seed = 1;         // seed of the loss and jitter draws
  std::uint32_t receiver = 0;     // the receiving process (agent id; 0: radar or supervisor)
  bool include_events = false;    // also delay/lose Event samples

  bool enabled() const { return delay > 0.0 || jitter > 0.0 || loss_probability > 0.0; }
  // Problems with the values ("link.delay must be …"); empty when usable.
  std::vector<std::string> problems() const;

  // When a sample of tick `tick` from `sender`, arriving at now_s, is due; lost: dropped.
  struct Fate {
    bool lost = false;
    std::uint64_t due_tick = 0;  // Unit::kTicks
    double due_time = 0.0;       // Unit::kSeconds
  };
  Fate fate(TopicId topic, std::uint32_t sender, std::uint64_t tick, double now_s) const;
  bool due(const Fate& f, std::uint64_t now_tick, double now_s) const {
    return unit == Unit::kTicks ? now_tick >= f.due_tick : now_s >= f.due_time;
  }
};

}  // namespace skein::transport
