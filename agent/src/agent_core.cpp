#include "skein/agent/agent_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skein::agent {

AgentCore::AgentCore(const scenario::Scenario& s, guidance::AgentId self)
    : scenario_(s), guidance_(scenario::to_swarm_spec(s)), self_(self) {
  const int idx = guidance_.index_of(self);
  if (idx < 0) {
    throw std::invalid_argument("agent id " + std::to_string(self) + " is not in scenario " +
                                s.source_path + " (ids 1.." + std::to_string(s.agents.size()) +
                                ")");
  }
  self_index_ = static_cast<std::size_t>(idx);
  for (const guidance::AgentSpec& a : guidance_.spec().agents) {
    ids_.push_back(a.id);
  }
  last_known_ = scenario::initial_snapshot(s);
  own_ = last_known_[self_index_].state;
  table_ = guidance_.initial_groups();
  last_tick_ = static_cast<std::uint64_t>(std::floor(s.duration / s.dt + 1e-9));
}

PeerState AgentCore::initial_state() const {
  PeerState p;
  p.id = self_;
  p.tick = 0;
  p.t = 0.0;
  p.state = own_;
  p.group = table_.groups.front().id;
  p.leader = table_.groups.front().leader;
  p.group_epoch = table_.groups.front().epoch;
  return p;
}

void AgentCore::offer_state(const PeerState& s) {
  if (s.tick < tick_ || s.final) {
    return;
  }
  inbox_[s.tick].states[s.id] = s;
}

void AgentCore::offer_tracks(std::uint64_t tick, const guidance::TrackSet& tracks) {
  if (tick < tick_) {
    return;
  }
  inbox_[tick].tracks[tracks.agent_id] = tracks;
}

std::vector<guidance::AgentId> AgentCore::missing(const std::set<guidance::AgentId>& live,
                                                  bool radar_live) const {
  std::vector<guidance::AgentId> out;
  const auto it = inbox_.find(tick_);
  for (guidance::AgentId id : live) {
    const bool have_state = it != inbox_.end() && it->second.states.count(id) > 0;
    const bool have_tracks = !radar_live || (it != inbox_.end() && it->second.tracks.count(id) > 0);
    if (!have_state || !have_tracks) {
      out.push_back(id);
    }
  }
  return out;
}

bool AgentCore::ready(const std::set<guidance::AgentId>& live, bool radar_live) const {
  return missing(live, radar_live).empty();
}

StepResult AgentCore::step(const std::set<guidance::AgentId>& live) {
  StepResult r;
  const std::uint64_t k = tick_;
  const double t = static_cast<double>(k) * scenario_.dt;
  TickInbox& box = inbox_[k];
  const std::size_t n = ids_.size();
  std::vector<guidance::AgentSnapshot> agents(n);
  std::vector<guidance::TrackSet> tracks(n);
  for (std::size_t i = 0; i < n; ++i) {
    const guidance::AgentId id = ids_[i];
    const auto st = box.states.find(id);
    if (live.count(id) > 0 && st != box.states.end()) {
      last_known_[i].state = st->second.state;
      last_known_[i].arrived = st->second.arrived;
      last_known_[i].alive = true;
    } else {
      last_known_[i].alive = false;  // lost: guidance drops it from its group
    }
    agents[i] = last_known_[i];
    const auto tr = box.tracks.find(id);
    if (agents[i].alive && tr != box.tracks.end()) {
      tracks[i] = tr->second;
    } else {
      tracks[i] = guidance::TrackSet{id, {}};
    }
  }
  const guidance::StepInput in{k, t, agents, tracks};
  table_ = guidance_.update_groups(table_, in, &r.events);
  const guidance::Group* mine = nullptr;
  for (const guidance::Group& g : table_.groups) {
    if (std::find(g.members.begin(), g.members.end(), self_) != g.members.end()) {
      mine = &g;
    }
  }
  if (mine != nullptr) {
    r.output = guidance_.agent_command(self_, *mine, guidance_.group_command(*mine, in), in);
  } else {
    r.output = guidance_.command(self_, table_, in);
  }
  const bool all_arrived =
      std::all_of(agents.begin(), agents.end(),
                  [](const guidance::AgentSnapshot& a) { return a.arrived || !a.alive; });
  r.finished = k >= last_tick_ || (scenario_.stop_when_arrived && all_arrived);

  PeerState& p = r.next;
  p.id = self_;
  p.command = r.output.command;
  p.omega_cmd = r.output.omega_cmd;
  p.mode = agents[self_index_].arrived ? guidance::GroupMode::kArrived : r.output.mode;
  p.group = r.output.group;
  p.leader = r.output.leader;
  p.group_epoch = mine != nullptr ? mine->epoch : 0;
  p.dg = guidance_.own_dg_commands(self_, table_, in);
  for (const guidance::GuidanceEvent& e : r.events) {
    p.event_count += e.leader == self_ ? 1U : 0U;
  }
  for (const guidance::ObstacleTrack& tr : tracks[self_index_].tracks) {
    p.zeta = p.zeta || tr.zeta;
  }
  if (r.finished) {
    p.tick = k + 1;
    p.t = static_cast<double>(k + 1) * scenario_.dt;
    p.state = own_;
    p.arrived = own_arrived_;
    p.final = true;
  } else {
    if (!own_arrived_) {
      own_ = guidance_.model(self_index_).step(own_, r.output.command);
      own_arrived_ = r.output.at_goal;
    }
    p.tick = k + 1;
    p.t = static_cast<double>(k + 1) * scenario_.dt;
    p.state = own_;
    p.arrived = own_arrived_;
  }
  inbox_.erase(inbox_.begin(), inbox_.upper_bound(k));
  tick_ = k + 1;
  return r;
}

}  // namespace skein::agent
