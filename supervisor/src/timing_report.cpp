#include "skein/supervisor/timing_report.hpp"

#include <algorithm>
#include <cmath>

namespace skein::supervisor {

Percentiles percentiles(std::vector<double> values) {
  Percentiles p;
  p.count = values.size();
  if (values.empty()) {
    return p;
  }
  std::sort(values.begin(), values.end());
  auto rank = [&](double q) {
    const std::size_t i =
        static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size()))) - 1;
    return values[std::min(i, values.size() - 1)];
  };
  p.p50 = rank(0.50);
  p.p99 = rank(0.99);
  p.max = values.back();
  return p;
}

void MicrosCounts::add(std::int64_t us) {
  batch_.push_back(us);
  ++count_;
  if (batch_.size() >= std::max(kMinBatch, counts_.size())) {
    flush();
  }
}

void MicrosCounts::merge_into(Counts& into, const Counts& from) {
  Counts out;
  out.reserve(into.size() + from.size());
  auto a = into.begin();
  auto b = from.begin();
  while (a != into.end() || b != from.end()) {
    if (b == from.end() || (a != into.end() && a->first < b->first)) {
      out.push_back(*a++);
    } else if (a == into.end() || b->first < a->first) {
      out.push_back(*b++);
    } else {
      out.emplace_back(a->first, a->second + b->second);
      ++a;
      ++b;
    }
  }
  into.swap(out);
}

void MicrosCounts::flush() const {
  if (batch_.empty()) {
    return;
  }
  std::sort(batch_.begin(), batch_.end());
  Counts runs;
  for (const std::int64_t us : batch_) {
    if (!runs.empty() && runs.back().first == us) {
      ++runs.back().second;
    } else {
      runs.emplace_back(us, 1);
    }
  }
  batch_.clear();
  merge_into(counts_, runs);
}

void MicrosCounts::merge(const MicrosCounts& other) {
  other.flush();
  flush();
  merge_into(counts_, other.counts_);
  count_ += other.count_;
}

std::size_t MicrosCounts::distinct() const {
  flush();
  return counts_.size();
}

Percentiles MicrosCounts::percentiles() const {
  flush();
  Percentiles p;
  p.count = count_;
  if (count_ == 0) {
    return p;
  }
  // Nearest rank, as percentiles(): the value at sorted position ceil(q·n) − 1.
  const auto rank = [&](double q) {
    const std::size_t i = std::min(
        static_cast<std::size_t>(std::ceil(q * static_cast<double>(count_))) - 1, count_ - 1);
    std::size_t below = 0;
    for (const auto& [us, n] : counts_) {
      below += n;
      if (i < below) {
        return static_cast<double>(us) / 1e3;
      }
    }
    return static_cast<double>(counts_.rbegin()->first) / 1e3;
  };
  p.p50 = rank(0.50);
  p.p99 = rank(0.99);
  p.max = static_cast<double>(counts_.rbegin()->first) / 1e3;
  return p;
}

void TimingReport::add(const membership::PeerState& p) {
  const membership::TickTiming& s = p.timing;
  if (p.tick == 0) {
    return;  // the initial state: no step behind it
  }
  PerAgent& a = agents_[p.id];
  if (a.seen.size() <= p.tick) {
    a.seen.resize(p.tick + 1);
  }
  if (a.seen[p.tick]) {
    return;
  }
  a.seen[p.tick] = true;
  for (std::uint32_t us : s.state_age_us) {
    a.state_age.add(us);
  }
  if (s.track_age_us != membership::kNoAge) {
    a.track_age.add(s.track_age_us);
  }
  a.lateness.add(s.lateness_us);
  ++a.ticks;
  a.stale += s.stale_states;
  a.missed += s.deadline_missed ? 1 : 0;
  a.mismatches = std::max(a.mismatches, s.decision_mismatches);
  if (p.tick == 1) {
    first_step_ns_[p.id] = p.publish_ns;
  }
  last_publish_ns_ = std::max(last_publish_ns_, p.publish_ns);
  last_tick_ = std::max(last_tick_, p.tick);
}

namespace {

nlohmann::json to_json(const Percentiles& p) {
  return {{"p50", p.p50}, {"p99", p.p99}, {"max", p.max}, {"samples", p.count}};
}

}  // namespace

nlohmann::json TimingReport::report() const {
  using nlohmann::json;
  json out;
  out["mode"] = setup_.mode;
  out["rate_hz"] = 1.0 / setup_.dt_s;
  out["speedup"] = setup_.mode == "realtime" ? json(setup_.speedup) : json(nullptr);
  MicrosCounts all_state;
  MicrosCounts all_track;
  MicrosCounts all_late;
  std::size_t ticks = 0;
  std::size_t stale = 0;
  std::size_t missed = 0;
  std::size_t mismatches = 0;
  json per_agent = json::array();
  for (const auto& [id, a] : agents_) {
    all_state.merge(a.state_age);
    all_track.merge(a.track_age);
    all_late.merge(a.lateness);
    ticks += a.ticks;
    stale += a.stale;
    missed += a.missed;
    mismatches += a.mismatches;
    const Percentiles sa = a.state_age.percentiles();
    per_agent.push_back({{"id", id},
                         {"ticks", a.ticks},
                         {"state_age_ms_p50", sa.p50},
                         {"state_age_ms_p99", sa.p99},
                         {"stale_states", a.stale},
                         {"missed_deadlines", a.missed},
                         {"decision_mismatches", a.mismatches}});
  }
  out["state_age_ms"] = to_json(all_state.percentiles());
  out["track_age_ms"] = to_json(all_track.percentiles());
  out["tick_lateness_ms"] = to_json(all_late.percentiles());
  out["agent_ticks"] = ticks;
  out["stale_states"] = stale;
  out["missed_deadlines"] = missed;
  out["decision_mismatches"] = mismatches;
  out["group_decisions"] = group_decisions_;
  // The swarm's first tick is done when every agent has stepped tick 0.
  std::int64_t first_tick_ns = 0;
  for (const auto& id_ns : first_step_ns_) {
    first_tick_ns = std::max(first_tick_ns, id_ns.second);
  }
  const bool launched = first_tick_ns > 0 && setup_.launched_at_ns > 0;
  out["launch_to_first_tick_s"] =
      launched ? json(static_cast<double>(first_tick_ns - setup_.launched_at_ns) / 1e9) : json();
  const double wall = static_cast<double>(last_publish_ns_ - first_tick_ns) / 1e9;
  const bool paced = first_tick_ns > 0 && wall > 0.0 && last_tick_ > 1;
  out["wall_s"] = paced ? json(wall) : json();
  out["ticks_per_s"] = paced ? json(static_cast<double>(last_tick_ - 1) / wall) : json();
  out["agents"] = std::move(per_agent);
  return out;
}

}  // namespace skein::supervisor
