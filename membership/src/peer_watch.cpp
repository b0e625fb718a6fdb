#include "skein/membership/peer_watch.hpp"

namespace skein::membership {

PeerWatch::PeerWatch(const std::vector<guidance::AgentId>& ids) : live_(ids.begin(), ids.end()) {
  for (guidance::AgentId id : ids) {
    peers_[id] = Peer{};
  }
}

void PeerWatch::on_sample(guidance::AgentId id, const std::string& guid, std::uint64_t tick,
                          std::int64_t publish_ns, bool final) {
  const auto it = peers_.find(id);
  if (it == peers_.end() || lost_.count(id) > 0) {
    return;
  }
  Peer& p = it->second;
  p.guid = guid;
  if (tick >= p.last_tick) {
    p.last_tick = tick;
    p.last_publish_ns = publish_ns;
  }
  p.final = p.final || final;
}

void PeerWatch::revive(guidance::AgentId id) {
  if (lost_.erase(id) > 0) {
    live_.insert(id);
  }
}

std::optional<Loss> PeerWatch::on_writer_lost(std::optional<std::uint32_t> key,
                                              const std::string& guid, std::int64_t now_ns) {
  for (auto& [id, p] : peers_) {
    if (p.guid.empty() || p.guid != guid || (key && *key != id)) {
      continue;
    }
    if (p.final || lost_.count(id) > 0) {
      return std::nullopt;
    }
    lost_.insert(id);
    live_.erase(id);
    Loss l{id, p.last_tick, p.last_publish_ns, now_ns - p.last_publish_ns};
    losses_.push_back(l);
    return l;
  }
  return std::nullopt;  // a writer we never accepted a sample from, or a dead predecessor
}

}  // namespace skein::membership
