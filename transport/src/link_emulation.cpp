#include "skein/transport/link_emulation.hpp"

#include <cmath>
#include <limits>

namespace skein::transport {

namespace {

// splitmix64: a well-mixed 64-bit hash step.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}

// A uniform draw in [0, 1) determined by its arguments alone.
double draw(std::uint64_t seed, TopicId topic, std::uint32_t sender, std::uint32_t receiver,
            std::uint64_t tick, std::uint64_t salt) {
  std::uint64_t h = mix(seed);
  for (const std::uint64_t x : {static_cast<std::uint64_t>(topic), std::uint64_t{sender},
                                std::uint64_t{receiver}, tick, salt}) {
    h = mix(h ^ x);
  }
  return static_cast<double>(h >> 11U) * 0x1.0p-53;
}

}  // namespace

std::vector<std::string> LinkEmulation::problems() const {
  std::vector<std::string> out;
  if (!(std::isfinite(delay) && delay >= 0.0)) {
    out.push_back("link.delay must be finite and >= 0, got " + std::to_string(delay));
  }
  if (!(std::isfinite(jitter) && jitter >= 0.0)) {
    out.push_back("link.jitter must be finite and >= 0, got " + std::to_string(jitter));
  }
  if (!(loss_probability >= 0.0 && loss_probability <= 1.0)) {
    out.push_back("link.loss_probability must be in [0, 1], got " +
                  std::to_string(loss_probability));
  }
  return out;
}

LinkEmulation::Fate LinkEmulation::fate(TopicId topic, std::uint32_t sender, std::uint64_t tick,
                                        double now_s) const {
  Fate f;
  if (!enabled() || (topic == TopicId::kEvent && !include_events)) {
    f.due_time = -std::numeric_limits<double>::infinity();  // due at once
    return f;
  }
  if (loss_probability > 0.0 && draw(seed, topic, sender, receiver, tick, 1) < loss_probability) {
    f.lost = true;
    return f;
  }
  const double extra = jitter > 0.0 ? jitter * draw(seed, topic, sender, receiver, tick, 2) : 0.0;
  if (unit == Unit::kTicks) {
    f.due_tick = tick + static_cast<std::uint64_t>(std::ceil(delay + extra));
  } else {
    f.due_time = now_s + delay + extra;
  }
  return f;
}

}  // namespace skein::transport
