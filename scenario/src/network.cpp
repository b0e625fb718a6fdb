#include "skein/scenario/network.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "skein/guidance/sensing.hpp"

namespace skein::scenario {

namespace {

// The salts of the independent draws of one sample.
enum Salt : std::uint32_t {
  kLossDraw = 1,
  kJitterDraw = 2,  // normal jitter uses 2·c and 2·c + 1 of its own counter
  kGeTransition = 3,
  kGeLoss = 4,
  kRangeDraw = 5,
  kDuplicateDraw = 6,
  kDuplicateJitter = 7,
  kReorderDraw = 8,
};

std::uint64_t link_key(Stream s, guidance::AgentId from, guidance::AgentId to) {
  return (static_cast<std::uint64_t>(s) << 48U) | (static_cast<std::uint64_t>(from) << 24U) | to;
}

double smoothstep(double x) {
  const double c = std::clamp(x, 0.0, 1.0);
  return c * c * (3.0 - 2.0 * c);
}

}  // namespace

bool Link::impaired() const {
  return delay_s > 0.0 || jitter_s > 0.0 || loss > 0.0 || ge_p > 0.0 || range_loss() ||
         duplicate > 0.0 || reorder > 0.0;
}

const Link& NetworkConfig::link(Stream s, guidance::AgentId from, guidance::AgentId to) const {
  for (auto it = pairs.rbegin(); it != pairs.rend(); ++it) {
    if (it->from == from && it->to == to && (it->all_streams || it->stream == s)) {
      return it->link;
    }
  }
  return streams[static_cast<std::size_t>(s)];
}

double NetworkConfig::max_delay_s() const {
  auto bound = [](const Link& l) {
    return l.delay_s + (l.jitter_shape == JitterShape::kNormal ? 4.0 : 1.0) * l.jitter_s;
  };
  double out = 0.0;
  for (const Link& l : streams) out = std::max(out, bound(l));
  for (const PairLink& p : pairs) out = std::max(out, bound(p.link));
  return out;
}

double LinkModel::draw(Stream s, guidance::AgentId from, guidance::AgentId to, std::uint64_t tick,
                       std::uint32_t salt) const {
  return guidance::uniform01(c_.seed, link_key(s, from, to), salt, tick);
}

bool LinkModel::ge_bad(Stream s, const Link& l, guidance::AgentId from, guidance::AgentId to,
                       std::uint64_t tick) {
  Chain& ch = chains_[{static_cast<std::uint8_t>(s), from, to}];
  if (!ch.started || ch.tick > tick) {
    ch = Chain{0, false, true};  // good at tick 0; transitions from tick 1 on
  }
  while (ch.tick < tick) {
    ++ch.tick;
    const double u = draw(s, from, to, ch.tick, kGeTransition);
    ch.bad = ch.bad ? !(u < l.ge_r) : u < l.ge_p;
  }
  return ch.bad;
}

Fate LinkModel::fate_before_content(Stream s, guidance::AgentId from, guidance::AgentId to,
                                    std::uint64_t tick) {
  Fate f;
  const Link& l = c_.link(s, from, to);
  if (!l.impaired()) {
    return f;
  }
  if (l.loss > 0.0 && draw(s, from, to, tick, kLossDraw) < l.loss) {
    f.lost = true;
    return f;
  }
  if (l.ge_p > 0.0) {
    const double p = ge_bad(s, l, from, to, tick) ? l.ge_loss_bad : l.ge_loss_good;
    if (p > 0.0 && draw(s, from, to, tick, kGeLoss) < p) {
      f.lost = true;
      return f;
    }
  }
  auto delay = [&](std::uint32_t salt) {
    if (l.jitter_s <= 0.0) {
      return l.delay_s;
    }
    if (l.jitter_shape == JitterShape::kUniform) {
      return l.delay_s + l.jitter_s * draw(s, from, to, tick, salt);
    }
    return std::max(0.0, l.delay_s + l.jitter_s * guidance::standard_normal(
                                                      c_.seed, link_key(s, from, to), salt, tick));
  };
  f.delay_s = l.reorder > 0.0 && draw(s, from, to, tick, kReorderDraw) < l.reorder
                  ? 0.0
                  : delay(kJitterDraw);
  if (l.duplicate > 0.0 && draw(s, from, to, tick, kDuplicateDraw) < l.duplicate) {
    f.duplicate_delay_s = delay(kDuplicateJitter);
    f.delay_s = std::min(f.delay_s, f.duplicate_delay_s);
  }
  return f;
}

bool LinkModel::lost_by_range(Stream s, guidance::AgentId from, guidance::AgentId to,
                              std::uint64_t tick, double distance_m) const {
  const Link& l = c_.link(s, from, to);
  if (!l.range_loss() || !std::isfinite(distance_m)) {
    return false;
  }
  const double p = smoothstep((distance_m - l.range_d0_m) / (l.range_dmax_m - l.range_d0_m));
  return p >= 1.0 || (p > 0.0 && draw(s, from, to, tick, kRangeDraw) < p);
}

Fate LinkModel::fate(Stream s, guidance::AgentId from, guidance::AgentId to, std::uint64_t tick,
                     double distance_m) {
  Fate f = fate_before_content(s, from, to, tick);
  if (!f.lost && lost_by_range(s, from, to, tick, distance_m)) {
    f.lost = true;
  }
  return f;
}

std::uint64_t LinkModel::delay_ticks(double delay_s, double dt) {
  if (!(delay_s > 0.0)) {
    return 0;
  }
  // 0.05 s / 0.01 s is 5.000000000000001 in doubles: 5 ticks, not 6.
  return static_cast<std::uint64_t>(std::ceil(delay_s / dt - 1e-9));
}

std::vector<std::string> link_overrides(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const std::size_t eq = item.find('=');
    if (eq == 0 || eq == std::string::npos || eq + 1 == item.size()) {
      throw std::invalid_argument("--link item '" + item +
                                  "' is not KEY=VALUE (e.g. --link delay_s=0.05,loss=0.1)");
    }
    out.push_back("network." + item);
    start = comma + 1;
  }
  return out;
}

}  // namespace skein::scenario
