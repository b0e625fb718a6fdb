#include "skein/transport/link_emulation.hpp"

#include <cmath>
#include <limits>

#include "skein/guidance/sensing.hpp"

namespace skein::transport {

namespace {

// A uniform draw in [0, 1) determined by its arguments alone (guidance's counter-based draw).
double draw(std::uint64_t seed, TopicId topic, std::uint32_t sender, std::uint32_t receiver,
            std::uint64_t tick, std::uint32_t salt) {
  return guidance::uniform01(seed, (static_cast<std::uint64_t>(topic) << 32U) | sender,
                             (static_cast<std::uint64_t>(receiver) << 32U) | salt, tick);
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
