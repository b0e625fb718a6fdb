#include "skein/agent/agent_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "skein/membership/decision_check.hpp"

namespace skein::agent {

namespace {

// How many ticks back a usable sample can be: the longest delay of the link model, plus one.
std::uint64_t history_ticks(const scenario::Scenario& s, const scenario::NetworkConfig& n) {
  return scenario::LinkModel::delay_ticks(n.max_delay_s(), s.dt) + 1;
}

}  // namespace

AgentCore::AgentCore(const scenario::Scenario& s, guidance::AgentId self, Pace pace)
    : scenario_(s), pace_(pace), guidance_(scenario::to_swarm_spec(s)), self_(self) {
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
  newest_.assign(ids_.size(), Newest{});
  last_tick_of_.assign(ids_.size(), 0);
  last_command_of_.assign(ids_.size(), guidance::VehicleCommand{});
  last_tracks_.assign(ids_.size(), std::nullopt);
  last_tick_ = scenario::last_tick(s);
  decision_repeat_ticks_ =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(kDecisionRepeatS / s.dt)));
  own_half_ticks_ = static_cast<std::uint64_t>(std::llround(kOwnHalfGraceS / s.dt));
  if (s.network.enabled) {
    network_.emplace(s.network);
    note_own_position();
  }
  if (linked()) {
    state_ch_.assign(ids_.size(), Channel{});
    held_.assign(ids_.size(), {});
    final_tick_.assign(ids_.size(), UINT64_MAX);
    final_arrived_.assign(ids_.size(), false);
    draw_fates();
  }
}

void AgentCore::note_own_position() {
  own_p_[tick_] = own_.p_W;
  const std::uint64_t keep = history_ticks(scenario_, network_->config());
  own_p_.erase(own_p_.begin(), own_p_.lower_bound(tick_ - std::min(tick_, keep)));
}

void AgentCore::draw_fates() {
  for (; drawn_ <= tick_; ++drawn_) {
    const std::uint64_t m = drawn_;
    auto draw = [&](scenario::Stream st, guidance::AgentId from, Channel& c) {
      const scenario::Fate f = network_->fate_before_content(st, from, self_, m);
      if (st == scenario::Stream::kAgentState &&
          final_tick_[static_cast<std::size_t>(guidance_.index_of(from))] > m) {
        ++link_sent_;
        link_lost_ += f.lost ? 1U : 0U;
      }
      if (!f.lost) {
        c.in_flight[m] = m + scenario::LinkModel::delay_ticks(f.delay_s, scenario_.dt);
      }
    };
    for (std::size_t i = 0; i < ids_.size(); ++i) {
      if (i != self_index_) {
        draw(scenario::Stream::kAgentState, ids_[i], state_ch_[i]);
      }
    }
    draw(scenario::Stream::kRadarTrack, scenario::kRadarSender, radar_ch_);
  }
}

guidance::VehicleState AgentCore::predicted(const PeerState& p, std::uint64_t k) const {
  // Dead reckoning: a late state is carried to tick k along its velocity (an arrived vehicle
  // stays where it is). Without it a follower keeps its slot on where its leader was, and a
  // 2 s old leader state put members inside R_p (docs/network.md).
  guidance::VehicleState x = p.state;
  if (k > p.tick && !p.arrived) {
    x.p_W += static_cast<double>(k - p.tick) * scenario_.dt * guidance::velocity_W(x);
  }
  return x;
}

guidance::TrackSet AgentCore::carried(const TimedTracks& t) const {
  // A late frame's obstacles are carried to tick_ along their velocity, as peer states are: the
  // DG loop steers this agent's exact state against where the obstacle is now, not where it
  // was (a static obstacle's track is unchanged). Range and ζ stay the radar's.
  guidance::TrackSet out = t.tracks;
  if (tick_ > t.tick) {
    const double age = static_cast<double>(tick_ - t.tick) * scenario_.dt;
    for (guidance::ObstacleTrack& o : out.tracks) {
      o.p_W += age * o.v_W;
    }
  }
  return out;
}

std::optional<std::uint64_t> AgentCore::newest_due(const Channel& c) const {
  // in_flight is ordered by sample tick: the newest usable one is the last with due <= tick_.
  for (auto it = c.in_flight.rbegin(); it != c.in_flight.rend(); ++it) {
    if (c.used && it->first <= *c.used) {
      break;
    }
    if (it->second <= tick_) {
      return it->first;
    }
  }
  return std::nullopt;
}

AgentCore::Pick AgentCore::pick_state(std::size_t i) const {
  if (i == self_index_) {
    return {tick_, held_[i].count(tick_) == 0};
  }
  const Channel& c = state_ch_[i];
  for (auto it = c.in_flight.rbegin(); it != c.in_flight.rend(); ++it) {
    if (c.used && it->first <= *c.used) {
      break;
    }
    if (it->second > tick_ || it->first >= final_tick_[i]) {
      continue;
    }
    const auto h = held_[i].find(it->first);
    if (h == held_[i].end()) {
      return {it->first, true};  // delivered by now: the barrier waits for it
    }
    const auto own = own_p_.find(it->first);
    const double d =
        own != own_p_.end() ? (h->second.state.p_W - own->second).norm() : std::nan("");
    if (!network_->lost_by_range(scenario::Stream::kAgentState, ids_[i], self_, it->first, d)) {
      return {it->first, false};
    }
  }
  return {};
}

std::pair<bool, bool> AgentCore::linked_inputs(std::size_t i, bool radar_live) const {
  // Besides what the model delivers by now, the barrier waits for the transport's samples of
  // this tick, as without a link model: they always come (the model's losses are emulated), the
  // swarm stays within a tick and at the pace the supervisor follows (docs/network.md).
  const bool state =
      !pick_state(i).waiting && (held_[i].count(tick_) > 0 || final_tick_[i] <= tick_);
  // A frame comes whole (one sample per tick): it has arrived when any of its track sets has.
  const std::optional<std::uint64_t> m = radar_live ? newest_due(radar_ch_) : std::nullopt;
  const bool tracks =
      !radar_live || ((!m || held_frames_.count(*m) > 0) && held_frames_.count(tick_) > 0);
  return {state, tracks};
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
  if (network_ && !linked() && s.id != self_ && s.tick > 0 && !s.final) {
    // Real time: the gate applied the delay and the loss; the range-dependent loss is drawn here.
    if (network_->lost_by_range(scenario::Stream::kAgentState, s.id, self_, s.tick,
                                distance_near(s.state.p_W, s.tick))) {
      return;
    }
  }
  if (linked()) {
    const int idx = guidance_.index_of(s.id);
    if (idx >= 0 && s.id != self_ && !s.decisions.empty() && s.tick > 0) {
      note_decisions(s);
    }
    if (idx >= 0 && s.final) {
      final_tick_[static_cast<std::size_t>(idx)] = s.tick;  // no sample from there on
      final_arrived_[static_cast<std::size_t>(idx)] = s.arrived;
      return;
    }
    const Channel* c = idx >= 0 ? &state_ch_[static_cast<std::size_t>(idx)] : nullptr;
    if (c != nullptr &&
        (static_cast<std::size_t>(idx) == self_index_ || !c->used || s.tick > *c->used)) {
      held_[static_cast<std::size_t>(idx)][s.tick] = s;
    }
    return;
  }
  if (s.tick < tick_) {
    take_late_announcement(s);
    // Too late for lockstep, but in real time still the newest news of that agent.
    const int idx = guidance_.index_of(s.id);
    if (idx >= 0) {
      std::optional<PeerState>& nw = newest_[static_cast<std::size_t>(idx)].state;
      if (!nw || nw->tick < s.tick) {
        nw = s;
      }
    }
    return;
  }
  inbox_[s.tick].states[s.id] = s;
}

void AgentCore::note_decisions(const PeerState& s) {
  const std::uint64_t k = s.tick - 1;  // the tick the sender decided at
  const scenario::Fate f =
      network_->fate_before_content(scenario::Stream::kGroupDecision, s.id, self_, k);
  if (f.lost) {
    return;
  }
  // Sent with the state of tick k + 1: usable from that tick on, plus the link's delay. A
  // sample that comes again (a duplicate) finds its decisions noted already.
  const std::uint64_t due = s.tick + scenario::LinkModel::delay_ticks(f.delay_s, scenario_.dt);
  for (const guidance::Group& g : s.decisions) {
    decisions_in_flight_.try_emplace({due, k, s.id, g.id},
                                     DecisionInFlight{g, s.tick, s.state.p_W});
  }
}

void AgentCore::take_due_decisions(const std::set<guidance::AgentId>& live) {
  auto it = decisions_in_flight_.begin();
  for (; it != decisions_in_flight_.end() && std::get<0>(it->first) <= tick_; ++it) {
    const auto& [due, k, from, group] = it->first;
    (void)due;
    (void)group;
    if (live.count(from) == 0) {
      continue;  // a lost sender's samples may not have come to every agent alike
    }
    const auto own = own_p_.find(it->second.sample_tick);
    const double d =
        own != own_p_.end() ? (it->second.sender_p - own->second).norm() : std::nan("");
    if (!network_->lost_by_range(scenario::Stream::kGroupDecision, from, self_, k, d)) {
      decisions_.push_back(Offered{k, from, it->second.group});
    }
  }
  decisions_in_flight_.erase(decisions_in_flight_.begin(), it);
}

void AgentCore::offer_tracks(std::uint64_t tick, const guidance::TrackSet& tracks,
                             std::int64_t publish_ns) {
  if (linked()) {
    if (!radar_ch_.used || tick > *radar_ch_.used) {
      held_frames_[tick][tracks.agent_id] = TimedTracks{tracks, publish_ns, tick};
    }
    return;
  }
  if (tick < tick_) {
    const int idx = guidance_.index_of(tracks.agent_id);
    if (idx >= 0) {
      std::optional<TimedTracks>& nw = newest_[static_cast<std::size_t>(idx)].tracks;
      if (!nw || nw->tick < tick) {
        nw = TimedTracks{tracks, publish_ns, tick};
      }
    }
    return;
  }
  inbox_[tick].tracks[tracks.agent_id] = TimedTracks{tracks, publish_ns, tick};
}

std::set<guidance::AgentId> AgentCore::effective(const std::set<guidance::AgentId>& live) const {
  std::set<guidance::AgentId> out = live;
  for (const auto& [id, rj] : rejoins_) {
    if (rj.tick == tick_) {
      out.insert(id);  // the app revives it in its PeerWatch after this step (take_rejoined)
    }
  }
  return out;
}

std::vector<guidance::AgentId> AgentCore::take_rejoined() {
  std::vector<guidance::AgentId> out;
  out.swap(rejoined_);
  return out;
}

void AgentCore::request_rejoin(guidance::AgentId id) {
  if (guidance_.index_of(id) >= 0 && id != self_ && rejoins_.count(id) == 0) {
    rejoin_requests_.insert(id);
  }
}

guidance::AgentId AgentCore::coordinator() const {
  for (guidance::AgentId id : live_at_step_) {
    if (partial_.count(id) == 0) {
      return id;
    }
  }
  return guidance::kNoAgent;
}

std::vector<std::pair<guidance::AgentId, guidance::AgentId>>
AgentCore::take_foreign_announcements() {
  std::vector<std::pair<guidance::AgentId, guidance::AgentId>> out;
  out.swap(foreign_announcements_);
  return out;
}

void AgentCore::read_announcements(const TickInbox& box) {
  // Called before this step's live set replaces the last one: the set the announcing step used.
  // An agent that rejoined (partial table) or never stepped cannot tell: it takes them all.
  const guidance::AgentId coord = partial_table_ ? guidance::kNoAgent : coordinator();
  for (const auto& [id, st] : box.states) {
    const guidance::AgentId who = st.rejoin_agent;
    if (who == guidance::kNoAgent || st.rejoin_tick <= tick_ || rejoins_.count(who) > 0) {
      continue;
    }
    if (coord != guidance::kNoAgent && id != coord) {  // only the coordinator lets one back
      foreign_announcements_.emplace_back(id, who);
      continue;
    }
    reserve_rejoin(who, st.rejoin_tick, st.rejoin_group);  // now, by all
    rejoin_requests_.erase(who);
  }
}

void AgentCore::take_late_announcement(const PeerState& s) {
  const guidance::AgentId who = s.rejoin_agent;
  if (!partial_table_ || who == guidance::kNoAgent || who == self_ || rejoins_.count(who) > 0 ||
      guidance_.index_of(who) < 0 || guidance::group_of(table_, who) != nullptr) {
    return;  // not one, or known already (a group of it: it rejoined here)
  }
  reserve_rejoin(who, std::max(s.rejoin_tick, tick_), s.rejoin_group);
}

void AgentCore::reserve_rejoin(guidance::AgentId who, std::uint64_t tick, guidance::GroupId group) {
  rejoins_[who] = Rejoin{tick, group};
  table_.next_id = std::max(table_.next_id, group + 1);
}

PeerState AgentCore::rejoin_self(const PeerState& answer) {
  const std::uint64_t tick = answer.rejoin_tick;
  own_ = answer.rejoin_state;
  own_arrived_ = answer.rejoin_arrived;
  table_ = guidance::GroupTable{};
  table_.next_id = answer.rejoin_group;
  partial_table_ = true;
  rejoin_requests_.clear();
  rejoins_.clear();
  rejoins_[self_] = Rejoin{tick, answer.rejoin_group};
  tick_ = tick;
  for (auto it = inbox_.begin(); it != inbox_.end() && it->first < tick; ++it) {
    for (const auto& [id, st] : it->second.states) {
      take_late_announcement(st);
    }
  }
  inbox_.erase(inbox_.begin(), inbox_.lower_bound(tick));
  PeerState p;
  p.id = self_;
  p.tick = tick;
  p.t = static_cast<double>(tick) * scenario_.dt;
  p.state = own_;
  p.arrived = own_arrived_;
  return p;
}

template <class F>
void AgentCore::for_each_live_input(const std::set<guidance::AgentId>& live_in, bool radar_live,
                                    F&& f) const {
  if (linked()) {
    for (guidance::AgentId id : effective(live_in)) {
      const auto [state, tracks] =
          linked_inputs(static_cast<std::size_t>(guidance_.index_of(id)), radar_live);
      f(id, state, tracks);
    }
    return;
  }
  const auto it = inbox_.find(tick_);
  for (guidance::AgentId id : effective(live_in)) {
    const bool have_state = it != inbox_.end() && it->second.states.count(id) > 0;
    const bool have_tracks = !radar_live || (it != inbox_.end() && it->second.tracks.count(id) > 0);
    f(id, have_state, have_tracks);
  }
}

std::vector<guidance::AgentId> AgentCore::missing(const std::set<guidance::AgentId>& live,
                                                  bool radar_live) const {
  std::vector<guidance::AgentId> out;
  for_each_live_input(live, radar_live, [&](guidance::AgentId id, bool state, bool tracks) {
    if (!state || !tracks) {
      out.push_back(id);
    }
  });
  return out;
}

AgentCore::MissingInputs AgentCore::missing_inputs(const std::set<guidance::AgentId>& live,
                                                   bool radar_live) const {
  MissingInputs m;
  for_each_live_input(live, radar_live, [&](guidance::AgentId /*id*/, bool state, bool tracks) {
    m.states += state ? 0U : 1U;
    m.tracks += tracks ? 0U : 1U;
  });
  return m;
}

bool AgentCore::track_held() const {
  // Every held track expires at the same tick, counted from the radar's loss, not from each
  // track's own tick: tracks of one tick and of the tick before would otherwise expire a tick
  // apart, and a group would for one tick see only the members whose ζ was 0 — and take that
  // for "ζ cleared" (seen in CI: {2,4} left its avoidance 2 s after the radar died).
  return radar_lost_tick_ &&
         static_cast<double>(tick_ - std::min(*radar_lost_tick_, tick_)) * scenario_.dt <=
             scenario_.faults.radar_hold_s + 1e-9;
}

void AgentCore::note_radar(bool radar_live) {
  if (radar_live) {
    radar_lost_tick_.reset();
  } else if (!radar_lost_tick_) {
    radar_lost_tick_ = tick_;
  }
}

bool AgentCore::ready(const std::set<guidance::AgentId>& live, bool radar_live) const {
  return missing(live, radar_live).empty();
}

StepResult AgentCore::step(const std::set<guidance::AgentId>& live_in, bool radar_live) {
  if (linked()) {
    return step_linked(live_in, radar_live);
  }
  const std::size_t n = ids_.size();
  TickInbox& box = inbox_[tick_];
  note_radar(radar_live);
  read_announcements(box);
  const std::set<guidance::AgentId> live = effective(live_in);
  live_at_step_ = live;
  std::vector<guidance::AgentSnapshot> agents(n);
  std::vector<guidance::TrackSet> tracks(n);
  std::vector<std::int64_t> state_ns(n, 0);
  std::vector<std::uint64_t> state_tick(n, tick_);
  std::int64_t track_ns = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const guidance::AgentId id = ids_[i];
    const auto st = box.states.find(id);
    if (live.count(id) > 0 && st != box.states.end()) {
      last_known_[i].state = st->second.state;
      last_tick_of_[i] = st->second.tick;
      last_command_of_[i] = st->second.command;
      last_known_[i].arrived = st->second.arrived;
      last_known_[i].alive = true;
      state_ns[i] = i == self_index_ ? 0 : st->second.publish_ns;
    } else {
      last_known_[i].alive = false;  // lost: guidance drops it from its group
    }
    agents[i] = last_known_[i];
    const auto tr = box.tracks.find(id);
    const TimedTracks* use = nullptr;
    if (tr != box.tracks.end()) {
      last_tracks_[i] = tr->second;
      use = &tr->second;
    } else if (!radar_live && last_tracks_[i] && track_held()) {
      use = &*last_tracks_[i];
    }
    if (agents[i].alive && use != nullptr) {
      tracks[i] = use->tracks;
      track_ns = i == self_index_ ? use->publish_ns : track_ns;
    } else {
      tracks[i] = guidance::TrackSet{id, {}};
    }
  }
  StepResult r = compute(agents, tracks);
  r.state_publish_ns = std::move(state_ns);
  r.state_tick = std::move(state_tick);
  r.track_publish_ns = track_ns;
  return r;
}

StepResult AgentCore::step_linked(const std::set<guidance::AgentId>& live_in, bool radar_live) {
  const std::size_t n = ids_.size();
  note_radar(radar_live);
  const std::set<guidance::AgentId> live = effective(live_in);
  live_at_step_ = live;
  std::vector<guidance::AgentSnapshot> agents(n);
  std::vector<guidance::TrackSet> tracks(n);
  StepResult pre;
  pre.state_publish_ns.assign(n, 0);
  pre.state_tick.assign(n, tick_);
  // The radar frame: the newest one the model has delivered (or, with the radar lost, the last
  // one used while it is held).
  if (const std::optional<std::uint64_t> m = newest_due(radar_ch_); m && radar_live) {
    radar_ch_.used = *m;
    for (auto it = radar_ch_.in_flight.begin();
         it != radar_ch_.in_flight.end() && it->first <= *m;) {
      it = radar_ch_.in_flight.erase(it);
    }
    held_frames_.erase(held_frames_.begin(), held_frames_.find(*m));
  }
  const auto frame = radar_ch_.used ? held_frames_.find(*radar_ch_.used) : held_frames_.end();
  const bool frame_usable = frame != held_frames_.end() && (radar_live || track_held());
  for (std::size_t i = 0; i < n; ++i) {
    const guidance::AgentId id = ids_[i];
    Channel& c = state_ch_[i];
    const std::optional<std::uint64_t> m = pick_state(i).m;
    if (m && live.count(id) > 0) {
      const PeerState& st = held_[i].at(*m);
      last_known_[i].state = predicted(st, tick_);
      last_known_[i].arrived = st.arrived;
      last_tick_of_[i] = st.tick;
      last_command_of_[i] = st.command;
      pre.state_publish_ns[i] = i == self_index_ ? 0 : st.publish_ns;
      c.used = *m;
      c.in_flight.erase(c.in_flight.begin(), c.in_flight.upper_bound(*m));
      held_[i].erase(held_[i].begin(), held_[i].find(*m));
    }
    pre.state_tick[i] = c.used ? *c.used : 0;
    // A peer whose run ended says so reliably (the end of the run is not a sample the model
    // may lose): an agent that never heard of a peer's arrival would fly on to the last tick.
    if (final_tick_[i] <= tick_ && final_arrived_[i]) {
      last_known_[i].arrived = true;
    }
    last_known_[i].alive = live.count(id) > 0;
    agents[i] = last_known_[i];
    tracks[i] = guidance::TrackSet{id, {}};
    if (agents[i].alive && frame_usable) {
      if (const auto tr = frame->second.find(id); tr != frame->second.end()) {
        tracks[i] = carried(tr->second);
        pre.track_publish_ns = i == self_index_ ? tr->second.publish_ns : pre.track_publish_ns;
      }
    }
  }
  // Samples the model lost can never be used: only those still on their way are kept.
  for (std::size_t i = 0; i < n; ++i) {
    for (auto it = held_[i].begin(); it != held_[i].end() && it->first <= tick_;) {
      it = state_ch_[i].in_flight.count(it->first) > 0 ? std::next(it) : held_[i].erase(it);
    }
  }
  for (auto it = held_frames_.begin(); it != held_frames_.end() && it->first <= tick_;) {
    const bool keep = radar_ch_.in_flight.count(it->first) > 0 ||
                      (radar_ch_.used && it->first == *radar_ch_.used);
    it = keep ? std::next(it) : held_frames_.erase(it);
  }
  take_due_decisions(live);
  StepResult r = compute(agents, tracks);
  r.state_publish_ns = std::move(pre.state_publish_ns);
  r.state_tick = std::move(pre.state_tick);
  r.track_publish_ns = pre.track_publish_ns;
  return r;
}

StepResult AgentCore::step_newest(const std::set<guidance::AgentId>& live, bool radar_live) {
  const std::size_t n = ids_.size();
  note_radar(radar_live);
  // Fold every sample of this tick or earlier into the newest per agent, in tick order.
  for (auto it = inbox_.begin(); it != inbox_.end() && it->first <= tick_;) {
    for (auto& [id, st] : it->second.states) {
      const int idx = guidance_.index_of(id);
      std::optional<PeerState>* nw =
          idx >= 0 ? &newest_[static_cast<std::size_t>(idx)].state : nullptr;
      if (nw != nullptr && (!*nw || (*nw)->tick <= st.tick)) {
        *nw = st;
      }
    }
    for (auto& [id, tr] : it->second.tracks) {
      const int idx = guidance_.index_of(id);
      std::optional<TimedTracks>* nw =
          idx >= 0 ? &newest_[static_cast<std::size_t>(idx)].tracks : nullptr;
      if (nw != nullptr && (!*nw || (*nw)->tick <= tr.tick)) {
        *nw = tr;
      }
    }
    it = inbox_.erase(it);
  }
  std::vector<guidance::AgentSnapshot> agents(n);
  std::vector<guidance::TrackSet> tracks(n);
  StepResult pre;
  pre.state_publish_ns.assign(n, 0);
  pre.state_tick.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const guidance::AgentId id = ids_[i];
    const Newest& nw = newest_[i];
    if (i == self_index_) {
      last_known_[i].state = own_;
      last_known_[i].arrived = own_arrived_;
      last_known_[i].alive = true;
      pre.state_tick[i] = tick_;
    } else if (nw.state) {
      last_known_[i].state = network_ ? predicted(*nw.state, tick_) : nw.state->state;
      last_known_[i].arrived = nw.state->arrived;
      last_known_[i].alive = live.count(id) > 0;
      pre.state_publish_ns[i] = nw.state->publish_ns;
      pre.state_tick[i] = nw.state->tick;
    } else {
      last_known_[i].alive = live.count(id) > 0;  // never heard from: its initial state
    }
    agents[i] = last_known_[i];
    if (agents[i].alive && nw.tracks && (radar_live || track_held())) {
      tracks[i] = network_ ? carried(*nw.tracks) : nw.tracks->tracks;
      if (i == self_index_) {
        pre.track_publish_ns = nw.tracks->publish_ns;
      }
    } else {
      tracks[i] = guidance::TrackSet{id, {}};
    }
  }
  StepResult r = compute(agents, tracks);
  r.state_publish_ns = std::move(pre.state_publish_ns);
  r.state_tick = std::move(pre.state_tick);
  r.track_publish_ns = pre.track_publish_ns;
  return r;
}

double AgentCore::distance_near(const Eigen::Vector3d& p, std::uint64_t tick) const {
  auto own = own_p_.lower_bound(tick);
  if (own == own_p_.end() && !own_p_.empty()) {
    own = std::prev(own);
  }
  return own != own_p_.end() ? (p - own->second).norm() : std::nan("");
}

void AgentCore::offer_decision(std::uint64_t tick, guidance::AgentId publisher,
                               const guidance::Group& theirs) {
  const int idx = guidance_.index_of(publisher);
  if (network_ && idx >= 0) {
    // Real time: the gate applied the delay and the loss; the range-dependent loss needs the
    // publisher's position, from its newest state this agent used (carried to the decision's
    // tick; before any, its initial one), as lockstep takes it from the carrying state.
    const std::optional<PeerState>& nw = newest_[static_cast<std::size_t>(idx)].state;
    const Eigen::Vector3d p =
        nw ? predicted(*nw, tick).p_W : last_known_[static_cast<std::size_t>(idx)].state.p_W;
    if (network_->lost_by_range(scenario::Stream::kGroupDecision, publisher, self_, tick,
                                distance_near(p, tick))) {
      return;
    }
  }
  decisions_.push_back(Offered{tick, publisher, theirs});
}

void AgentCore::readmit(guidance::AgentId id) {
  if (guidance_.index_of(id) >= 0 && id != self_) {
    readmit_.push_back(id);
  }
}

void AgentCore::reconcile(std::vector<guidance::GuidanceEvent>& events) {
  if (decisions_.empty() && readmit_.empty() && in_grace_.empty()) {
    return;
  }
  const double t = static_cast<double>(tick_) * scenario_.dt;
  // The ids of readmitted groups are reserved: they do not move next_id, which numbers the
  // groups a split creates (an adopted split group does).
  guidance::GroupId next_id = table_.next_id;
  // Older than a decision already taken from the same publisher: dropped (before the passes,
  // so that the order within a batch does not matter).
  std::erase_if(decisions_, [this](const Offered& d) {
    const auto it = newest_decision_.find(d.publisher);
    return it != newest_decision_.end() && d.tick < it->second;
  });
  for (const Offered& d : decisions_) {
    std::uint64_t& newest = newest_decision_[d.publisher];
    newest = std::max(newest, d.tick);
  }
  // A decision that makes this agent the leader of a group another agent decided (the other
  // half of a split) waits kOwnHalfGraceS: the split is usually this agent's own computation a
  // few ticks later, which emits the group's events (split, avoidance) in full; the record
  // takes them from the group's leader. Its own change then makes the decision older (the
  // guard below); otherwise it is adopted when the grace is over, and adopt() emits the
  // half's split and avoidance start ("adopted", without ω_c) at the decision's time.
  const auto grace_over = [this](const Offered& d) { return tick_ >= d.tick + own_half_ticks_; };
  for (auto it = decisions_.begin(); it != decisions_.end();) {
    if (it->group.leader == self_ && it->publisher != self_ && !grace_over(*it)) {
      in_grace_.push_back(std::move(*it));
      it = decisions_.erase(it);
    } else {
      ++it;
    }
  }
  for (auto it = in_grace_.begin(); it != in_grace_.end();) {
    if (grace_over(*it)) {
      decisions_.push_back(std::move(*it));
      it = in_grace_.erase(it);
    } else {
      ++it;
    }
  }
  // The decisions that count this agent first, then those that do not: a leader's two halves
  // of a split arrive together, and the half without this agent must not make it leave the
  // group the other half puts it in.
  for (const bool members_pass : {true, false}) {
    for (const Offered& d : decisions_) {
      const guidance::Group& theirs = d.group;
      const guidance::Group* mine = guidance::group_of(table_, self_);
      const bool member =
          std::find(theirs.members.begin(), theirs.members.end(), self_) != theirs.members.end();
      // Older than this agent's own latest change of its group. (An agent is never offered its
      // own decisions; one naming it leader is the other half of a split, sent by the leader it
      // had.)
      if (member != members_pass || d.tick < own_changed_tick_) {
        continue;
      }
      if (member && (mine == nullptr || membership::key_of(*mine) != membership::key_of(theirs))) {
        table_ = guidance_.adopt(table_, theirs, self_, t,
                                 static_cast<double>(d.tick) * scenario_.dt, &events);
        ++consistency_.adopted;
      } else if (!member && mine != nullptr && mine->leader == theirs.leader &&
                 mine->leader != self_ && in_grace_.empty()) {  // a held decision counts it
        table_ = guidance_.rejoin(guidance_.leave(table_, self_), self_,
                                  kReadmittedGroupBase + self_, t, &events);
        ++consistency_.left;
      }
    }
  }
  decisions_.clear();
  for (guidance::AgentId id : readmit_) {
    if (guidance::group_of(table_, id) == nullptr) {
      table_ = guidance_.rejoin(table_, id, kReadmittedGroupBase + id, t, &events);
      ++consistency_.readmitted;
    }
  }
  readmit_.clear();
  for (const guidance::Group& g : table_.groups) {
    if (g.id < kReadmittedGroupBase) {
      next_id = std::max(next_id, g.id + 1);
    }
  }
  table_.next_id = next_id;
}

std::vector<guidance::Group> AgentCore::decisions_to_send(std::uint64_t k,
                                                          const guidance::GroupTable& before) {
  std::vector<guidance::Group> out;  // the other halves first, its own group last
  const guidance::Group* led = guidance::group_of(before, self_);
  if (led != nullptr && led->leader != self_) {
    led = nullptr;
  }
  const auto changed_now = [&before](const guidance::Group& g, const membership::DecisionKey& key) {
    const auto was = std::find_if(before.groups.begin(), before.groups.end(),
                                  [&g](const guidance::Group& b) { return b.id == g.id; });
    return was == before.groups.end() || membership::key_of(*was) != key;
  };
  bool leads = false;
  std::optional<guidance::Group> own;
  for (const guidance::Group& g : table_.groups) {
    const bool leader = g.leader == self_;
    const bool from_led =
        led != nullptr &&
        std::any_of(g.members.begin(), g.members.end(), [led](guidance::AgentId m) {
          return std::binary_search(led->members.begin(), led->members.end(), m);
        });
    if (!leader && !from_led) {
      continue;
    }
    membership::DecisionKey key = membership::key_of(g);
    if (leader) {
      // Its own group: when it changed, when this agent became its leader, and every second.
      leads = true;
      if (changed_now(g, key) || !sent_key_ || *sent_key_ != key || repeats_decision(k)) {
        own = membership::decision_fields(g);
        sent_key_ = std::move(key);
      }
    } else if (changed_now(g, key)) {
      // A group its members went to (the other half of a split): once. Its members that miss
      // it leave when the repetitions of this agent's own group no longer count them.
      out.push_back(membership::decision_fields(g));
    }
  }
  if (!leads) {
    sent_key_.reset();
  }
  if (own) {
    out.push_back(std::move(*own));
  }
  return out;
}

StepResult AgentCore::compute(const std::vector<guidance::AgentSnapshot>& agents,
                              const std::vector<guidance::TrackSet>& tracks) {
  StepResult r;
  const std::uint64_t k = tick_;
  const double t = static_cast<double>(k) * scenario_.dt;
  const guidance::StepInput in{k, t, agents, tracks};
  for (auto it = rejoins_.begin(); it != rejoins_.end();) {
    if (it->second.tick != k) {
      ++it;
      continue;
    }
    const int idx = guidance_.index_of(it->first);
    if (idx >= 0 && agents[static_cast<std::size_t>(idx)].alive) {  // not lost again meanwhile
      table_ = guidance_.rejoin(table_, it->first, it->second.group, t, &r.events);
      rejoined_.push_back(it->first);
      partial_.insert(it->first);
    }
    it = rejoins_.erase(it);
  }
  // Where leaders are authorities (real time, a link model; reconcile's guard): the tick at
  // which this agent's own group last changed in its own computation.
  const auto own_key =
      [this](const guidance::GroupTable& table) -> std::optional<membership::DecisionKey> {
    const guidance::Group* g = guidance::group_of(table, self_);
    return g != nullptr ? std::optional(membership::key_of(*g)) : std::nullopt;
  };
  const bool adopting = pace_ == Pace::kRealtime || linked();
  reconcile(r.events);
  // The table before this tick's update: what changed in it (own_changed_tick_, and the
  // decisions to send).
  const guidance::GroupTable before = adopting ? table_ : guidance::GroupTable{};
  table_ = guidance_.update_groups(table_, in, &r.events);
  if (adopting && own_key(table_) != own_key(before)) {
    own_changed_tick_ = k;
  }
  const guidance::Group* mine = guidance::group_of(table_, self_);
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
  if (adopting) {
    r.decisions = decisions_to_send(k, before);
    if (linked()) {
      p.decisions = r.decisions;
    }
  }
  // The coordinator answers one pending rejoin request per tick (lockstep: live_at_step_ is this
  // step's live set; empty in real time, where rejoining is not supported).
  // Agents that rejoined hold partial tables: they never coordinate (every core knows who they
  // are, since every core applied the same rejoins).
  if (coordinator() == self_) {
    for (guidance::AgentId who : rejoin_requests_) {
      if (live_at_step_.count(who) == 0 && rejoins_.count(who) == 0) {
        p.rejoin_agent = who;
        p.rejoin_tick = k + 1 + kRejoinLeadTicks;
        p.rejoin_group = table_.next_id;
        // Its last sample's state flown on blind with that sample's command to the rejoin tick.
        const auto idx = static_cast<std::size_t>(guidance_.index_of(who));
        guidance::VehicleState st = last_known_[idx].state;
        bool arrived = last_known_[idx].arrived;
        const guidance::VehicleCommand cmd = last_command_of_[idx];
        for (std::uint64_t j = last_tick_of_[idx]; j < p.rejoin_tick && !arrived; ++j) {
          st = guidance_.model(idx).step(st, cmd);
        }
        p.rejoin_state = st;
        p.rejoin_arrived = arrived;
        break;
      }
    }
    rejoin_requests_.erase(p.rejoin_agent);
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
  if (network_) {
    note_own_position();
  }
  if (linked()) {
    draw_fates();
  }
  return r;
}

membership::TickTiming timing_of(const StepResult& r, std::int64_t now_ns, std::uint64_t tick) {
  auto micros = [now_ns](std::int64_t published) {
    const double us = std::max(0.0, static_cast<double>(now_ns - published) / 1e3);
    return static_cast<std::uint32_t>(std::min(us, 4.0e9));
  };
  membership::TickTiming t;
  for (std::size_t i = 0; i < r.state_publish_ns.size(); ++i) {
    if (r.state_publish_ns[i] > 0) {
      t.state_age_us.push_back(micros(r.state_publish_ns[i]));
      t.stale_states += i < r.state_tick.size() && r.state_tick[i] < tick ? 1U : 0U;
    }
  }
  if (r.track_publish_ns > 0) {
    t.track_age_us = micros(r.track_publish_ns);
  }
  return t;
}

void RejoinTracker::on_sample(guidance::AgentId id, std::uint64_t tick, bool lost) {
  if (id == self_) {
    return;
  }
  if (lost) {
    newest_.erase(id);
    return;
  }
  std::uint64_t& t = newest_[id];
  t = std::max(t, tick);
  newest_peer_tick_ = std::max(newest_peer_tick_, tick);
}

bool RejoinTracker::left_behind(std::uint64_t own_tick) const {
  if (rejoining_ || newest_.empty()) {
    return false;
  }
  const auto ahead = static_cast<std::size_t>(
      std::count_if(newest_.begin(), newest_.end(),
                    [own_tick](const auto& e) { return e.second > own_tick + 1; }));
  return 2 * ahead >= newest_.size();
}

void RejoinTracker::on_released(const PeerState& p, std::uint64_t own_tick) {
  if (rejoining_ && p.rejoin_agent == self_ && p.rejoin_tick > own_tick) {
    answer_ = p;
  }
}

std::optional<PeerState> RejoinTracker::take_answer() {
  std::optional<PeerState> a;
  a.swap(answer_);
  if (a) {
    rejoining_ = false;
  }
  return a;
}

}  // namespace skein::agent
