#include "skein/obstacle_sensor/frame_assembler.hpp"

#include <algorithm>
#include <iterator>
#include <utility>

namespace skein::obstacle_sensor {

std::vector<Frame> split_frame(Frame f, std::size_t max_agents) {
  const std::size_t per = std::max<std::size_t>(1, max_agents);
  if (f.agents.size() <= per) {
    return {std::move(f)};
  }
  std::vector<Frame> out;
  for (std::size_t from = 0; from < f.agents.size(); from += per) {
    const std::size_t to = std::min(f.agents.size(), from + per);
    Frame part{f.tick, f.t, {}};
    part.agents.assign(
        std::make_move_iterator(f.agents.begin() + static_cast<std::ptrdiff_t>(from)),
        std::make_move_iterator(f.agents.begin() + static_cast<std::ptrdiff_t>(to)));
    out.push_back(std::move(part));
  }
  return out;
}

FrameAssembler::FrameAssembler(std::vector<guidance::AgentId> ids, bool barrier)
    : ids_(std::move(ids)), barrier_(barrier) {}

void FrameAssembler::add(std::uint64_t tick, double t, guidance::TrackSet tracks) {
  const guidance::AgentId id = tracks.agent_id;
  auto [it, fresh] = newest_tick_.emplace(id, tick);
  if (!fresh) {
    it->second = std::max(it->second, tick);
  }
  if (sent_through_ && tick <= *sent_through_ && gathering_.count(tick) == 0) {
    stragglers_.push_back(Frame{tick, t, {}});
    stragglers_.back().agents.push_back(std::move(tracks));
    return;
  }
  Gathering& g = gathering_[tick];
  g.t = t;
  g.agents[id] = std::move(tracks);
}

void FrameAssembler::rejoins_at(guidance::AgentId id, std::uint64_t tick) { joins_at_[id] = tick; }

std::size_t FrameAssembler::missing(std::uint64_t tick, const Gathering& g,
                                    const WaitedFor& waited_for) const {
  std::size_t n = 0;
  for (guidance::AgentId id : ids_) {
    if (g.agents.count(id) > 0 || !waited_for(id)) {
      continue;
    }
    const auto j = joins_at_.find(id);
    if (j != joins_at_.end() && tick < j->second) {
      continue;  // rejoins later: it never computes this tick
    }
    const auto nt = newest_tick_.find(id);
    if (nt != newest_tick_.end() && nt->second > tick) {
      continue;  // already past this tick: its state of it will not come
    }
    ++n;
  }
  return n;
}

Frame FrameAssembler::to_frame(std::uint64_t tick, Gathering&& g) {
  Frame f{tick, g.t, {}};
  f.agents.reserve(g.agents.size());
  for (auto& [id, set] : g.agents) {
    f.agents.push_back(std::move(set));
  }
  return f;
}

std::vector<Frame> FrameAssembler::take(const WaitedFor* waited_for) {
  std::vector<Frame> out = std::move(stragglers_);
  stragglers_.clear();
  while (!gathering_.empty()) {
    auto it = gathering_.begin();
    if (barrier_ && waited_for != nullptr && missing(it->first, it->second, *waited_for) > 0) {
      break;  // in tick order: a later frame waits for the earlier one
    }
    sent_through_ = sent_through_ ? std::max(*sent_through_, it->first) : it->first;
    out.push_back(to_frame(it->first, std::move(it->second)));
    gathering_.erase(it);
  }
  return out;
}

std::vector<Frame> FrameAssembler::take_ready(const WaitedFor& waited_for) {
  return take(&waited_for);
}

std::vector<Frame> FrameAssembler::take_all() { return take(nullptr); }

std::size_t FrameAssembler::missing_in_oldest(const WaitedFor& waited_for) const {
  return gathering_.empty()
             ? 0
             : missing(gathering_.begin()->first, gathering_.begin()->second, waited_for);
}

}  // namespace skein::obstacle_sensor
