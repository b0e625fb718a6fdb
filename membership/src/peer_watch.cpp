#include "skein/membership/peer_watch.hpp"

#include <algorithm>

namespace skein::membership {

std::string describe_silence(const Loss& l) {
  if (l.asked_to_rejoin) {
    return "it asks to rejoin: it is out of the swarm";
  }
  if (!l.heard) {
    return "never heard: its state writer went away before any sample of it came";
  }
  return "silent for " + std::to_string(l.silence_ns / 1'000'000) +
         " ms since its sample of tick " + std::to_string(l.last_tick);
}

PeerWatch::PeerWatch(const std::vector<guidance::AgentId>& ids) : live_(ids.begin(), ids.end()) {
  for (guidance::AgentId id : ids) {
    peers_[id] = Peer{};
  }
}

void PeerWatch::on_sample(guidance::AgentId id, const std::string& guid, std::uint64_t tick,
                          std::int64_t publish_ns, bool final, bool late) {
  const auto it = peers_.find(id);
  if (it == peers_.end() || lost_.count(id) > 0) {
    return;
  }
  Peer& p = it->second;
  p.guid = guid;
  p.late = late;
  if (p.suspect_ns) {
    p.suspect_ns.reset();
    ++cleared_;
  }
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

Loss PeerWatch::declare(guidance::AgentId id, Peer& p, std::int64_t now_ns) {
  p.suspect_ns.reset();
  lost_.insert(id);
  live_.erase(id);
  const bool heard = !p.guid.empty();
  Loss l{id, p.last_tick, p.last_publish_ns, heard ? now_ns - p.last_publish_ns : 0, heard};
  losses_.push_back(l);
  return l;
}

bool PeerWatch::note_read(std::int64_t now_ns, std::int64_t lease_ns) {
  if (last_read_ns_ && now_ns - *last_read_ns_ >= lease_ns / 2) {
    starved_until_ns_ = now_ns + lease_ns;
    ++starved_;
  }
  last_read_ns_ = now_ns;
  return now_ns < starved_until_ns_;
}

std::vector<Loss> PeerWatch::expire_suspects(std::int64_t now_ns, std::int64_t grace_ns) {
  std::vector<Loss> out;
  for (auto& [id, p] : peers_) {
    if (p.suspect_ns && now_ns - *p.suspect_ns >= std::max(grace_ns, p.start_grace_ns)) {
      out.push_back(declare(id, p, now_ns));
    }
  }
  return out;
}

std::map<guidance::AgentId, PeerWatch::Peer>::iterator PeerWatch::current_writer(
    std::optional<std::uint32_t> key, const std::string& guid) {
  return std::find_if(peers_.begin(), peers_.end(), [&](const auto& e) {
    return !e.second.guid.empty() && e.second.guid == guid && (!key || *key == e.first);
  });
}

std::optional<Loss> PeerWatch::on_rejoin_request(guidance::AgentId id, const std::string& guid,
                                                 std::int64_t now_ns) {
  const auto it = peers_.find(id);
  if (it == peers_.end() || it->second.final || lost_.count(id) > 0 ||
      (!it->second.guid.empty() && it->second.guid != guid)) {
    return std::nullopt;
  }
  declare(id, it->second, now_ns);
  losses_.back().asked_to_rejoin = true;
  return losses_.back();
}

void PeerWatch::on_unheard_writer_lost(guidance::AgentId id, std::int64_t now_ns,
                                       std::int64_t start_grace_ns) {
  const auto it = peers_.find(id);
  if (it == peers_.end()) {
    return;
  }
  Peer& p = it->second;
  if (!p.guid.empty() || p.final || lost_.count(id) > 0 || p.suspect_ns) {
    return;
  }
  p.suspect_ns = now_ns;
  p.start_grace_ns = start_grace_ns;
  ++suspected_;
}

void PeerWatch::give_up(guidance::AgentId id, std::int64_t now_ns) {
  const auto it = peers_.find(id);
  if (it == peers_.end()) {
    return;
  }
  Peer& p = it->second;
  if (!p.guid.empty() || p.final || lost_.count(id) > 0) {
    return;
  }
  if (!p.suspect_ns) {
    ++suspected_;
  }
  p.suspect_ns = now_ns;
  p.start_grace_ns = 0;
}

void PeerWatch::on_unheard_writer_matched(guidance::AgentId id) {
  const auto it = peers_.find(id);
  if (it == peers_.end() || !it->second.guid.empty() || lost_.count(id) > 0 ||
      !it->second.suspect_ns) {
    return;
  }
  it->second.suspect_ns.reset();
  it->second.start_grace_ns = 0;
  ++cleared_;
}

std::optional<Loss> PeerWatch::on_writer_lost(std::optional<std::uint32_t> key,
                                              const std::string& guid, std::int64_t now_ns,
                                              bool self_late, std::int64_t lease_ns,
                                              std::int64_t start_grace_ns) {
  const auto it = current_writer(key, guid);
  if (it == peers_.end()) {
    return std::nullopt;  // a writer we never accepted a sample from, or a dead predecessor
  }
  auto& [id, p] = *it;
  if (p.final || lost_.count(id) > 0 || p.suspect_ns) {
    return std::nullopt;
  }
  const bool stale = lease_ns > 0 && now_ns - p.last_publish_ns < lease_ns;
  // p is live, so while its newest sample is of tick 0 the start is not over either.
  const bool at_start = start_grace_ns > 0 && !started();
  if (p.late || self_late || stale || at_start) {
    p.suspect_ns = now_ns;
    p.start_grace_ns = at_start ? start_grace_ns : 0;
    ++suspected_;
    return std::nullopt;
  }
  return declare(id, p, now_ns);
}

bool PeerWatch::started() {
  started_ = started_ || std::all_of(live_.begin(), live_.end(), [&](guidance::AgentId id) {
               return peers_.at(id).last_tick > 0;
             });
  return started_;
}

void PeerWatch::on_writer_alive(std::optional<std::uint32_t> key, const std::string& guid) {
  const auto it = current_writer(key, guid);
  if (it != peers_.end() && it->second.suspect_ns) {
    it->second.suspect_ns.reset();
    ++cleared_;
  }
}

void RadarWatch::on_lost(std::int64_t now_ns, bool self_late) {
  if (!live_ || suspect_ns_) {
    return;
  }
  if (self_late) {
    suspect_ns_ = now_ns;
    ++suspected_;
    return;
  }
  live_ = false;
}

void RadarWatch::on_alive() {
  if (suspect_ns_) {
    suspect_ns_.reset();
    ++cleared_;
  }
  live_ = true;
}

void RadarWatch::expire(std::int64_t now_ns, std::int64_t grace_ns) {
  if (suspect_ns_ && now_ns - *suspect_ns_ >= grace_ns) {
    suspect_ns_.reset();
    live_ = false;
  }
}

}  // namespace skein::membership
