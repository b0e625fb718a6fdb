// The link model: the network: section of a scenario file (docs/network.md).
//
// Per stream (agent_state, radar_track, group_decision, event) a link: a fixed delay plus
// jitter (uniform, or normal truncated at 0), Bernoulli loss, Gilbert–Elliott bursts (netem's
// gemodel p, r, 1−h, 1−k), loss from the sender–receiver distance, duplication and reordering;
// and per-pair (from → to) overrides. Every draw is a function of (seed, stream, sender,
// receiver, tick) alone, never of arrival order, so a run with a link model repeats exactly and
// every engine (skein sim, lockstep, real time) draws the same fates.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "skein/guidance/types.hpp"

namespace skein::scenario {

enum class Stream : std::uint8_t { kAgentState = 0, kRadarTrack, kGroupDecision, kEvent };
inline constexpr std::size_t kStreamCount = 4;
inline constexpr std::array<std::string_view, kStreamCount> kStreamNames{
    "agent_state", "radar_track", "group_decision", "event"};
constexpr std::string_view to_string(Stream s) { return kStreamNames[static_cast<std::size_t>(s)]; }

// The sender id of the radar on the radar_track stream (agents are 1..N).
inline constexpr guidance::AgentId kRadarSender = 0;

enum class JitterShape : std::uint8_t { kUniform, kNormal };

struct Link {
  double delay_s = 0.0;   // fixed one-way delay [s]
  double jitter_s = 0.0;  // uniform: extra delay in [0, jitter_s]; normal: its σ [s]
  JitterShape jitter_shape = JitterShape::kUniform;
  double loss = 0.0;  // Bernoulli loss probability of each sample [-]
  // Gilbert–Elliott bursts, netem's "gemodel p r 1-h 1-k": the chain moves good → bad with
  // probability ge_p and bad → good with ge_r, once per tick; a sample is lost with ge_loss_bad
  // (1 − h) in the bad state and ge_loss_good (1 − k) in the good one. Off while ge_p is 0.
  double ge_p = 0.0;
  double ge_r = 1.0;
  double ge_loss_bad = 1.0;
  double ge_loss_good = 0.0;
  // Range-dependent loss: none below range_d0_m, certain beyond range_dmax_m, the smoothstep
  // 3x² − 2x³ of x = (d − d0)/(dmax − d0) between (d: sender–receiver distance at the sample's
  // tick). Off while range_dmax_m is infinite (null in the file).
  double range_d0_m = 0.0;
  double range_dmax_m = std::numeric_limits<double>::infinity();
  double duplicate = 0.0;  // probability of a second copy, with its own jitter draw [-]
  double reorder = 0.0;    // probability that a sample skips the delay (netem's reorder) [-]

  bool range_loss() const { return range_dmax_m < std::numeric_limits<double>::infinity(); }
  bool impaired() const;
};

struct PairLink {
  guidance::AgentId from = 0;  // sender: an agent id, or kRadarSender
  guidance::AgentId to = 0;    // receiver: an agent id
  bool all_streams = true;     // else only `stream`
  Stream stream = Stream::kAgentState;
  Link link;
};

struct NetworkConfig {
  bool enabled = false;  // a network: section was given (even one without impairments)
  std::uint64_t seed = 1;
  Link defaults;  // the section's own keys: what the streams (and stream: all pairs) inherit
  std::array<Link, kStreamCount> streams{};
  std::vector<PairLink> pairs;  // later entries win

  const Link& link(Stream s, guidance::AgentId from, guidance::AgentId to) const;
  // The longest delay any link can add [s] (delay + jitter bound; normal jitter: 4σ).
  double max_delay_s() const;
};

// What happens to one sample on one link.
struct Fate {
  bool lost = false;
  double delay_s = 0.0;  // arrival = sending time + delay_s (the earlier copy if duplicated)
  double duplicate_delay_s = -1.0;  // a second copy's delay [s]; < 0: none (real time only)
};

// The draws of one configuration. Gilbert–Elliott chains are advanced from tick 0 and cached
// per link, so asking for increasing ticks costs O(1) each; an earlier tick is recomputed.
class LinkModel {
 public:
  explicit LinkModel(NetworkConfig c) : c_(std::move(c)) {}
  const NetworkConfig& config() const { return c_; }

  // The fate of the sample of `tick` from `from` to `to`. distance_m: sender–receiver distance
  // at that tick (used only by range-dependent loss; NaN: unknown, no range loss).
  Fate fate(Stream s, guidance::AgentId from, guidance::AgentId to, std::uint64_t tick,
            double distance_m = std::numeric_limits<double>::quiet_NaN());
  // The same without the range-dependent part (what is known before the sample's content).
  Fate fate_before_content(Stream s, guidance::AgentId from, guidance::AgentId to,
                           std::uint64_t tick);
  // Whether the range-dependent part drops a sample that fate_before_content() let through.
  bool lost_by_range(Stream s, guidance::AgentId from, guidance::AgentId to, std::uint64_t tick,
                     double distance_m) const;

  // A delay in whole ticks: a sample of tick m is usable from tick m + delay_ticks on.
  static std::uint64_t delay_ticks(double delay_s, double dt);

 private:
  bool ge_bad(Stream s, const Link& l, guidance::AgentId from, guidance::AgentId to,
              std::uint64_t tick);
  double draw(Stream s, guidance::AgentId from, guidance::AgentId to, std::uint64_t tick,
              std::uint32_t salt) const;

  struct Chain {
    std::uint64_t tick = 0;  // the state below is that of this tick
    bool bad = false;
    bool started = false;
  };
  NetworkConfig c_;
  std::map<std::tuple<std::uint8_t, guidance::AgentId, guidance::AgentId>, Chain> chains_;
};

// The --link option: "delay_s=0.05,loss=0.1,agent_state.jitter_s=0.02" as the overrides
// "network.delay_s=0.05", … (the loader then checks keys and values like any --set). Throws
// std::invalid_argument naming the item when one is not KEY=VALUE.
std::vector<std::string> link_overrides(const std::string& text);

}  // namespace skein::scenario
