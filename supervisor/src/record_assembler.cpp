#include "skein/supervisor/record_assembler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace skein::supervisor {

RecordAssembler::RecordAssembler(const scenario::Scenario& s)
    : scenario_(s),
      monitor_(s),
      last_tick_(scenario::last_tick(s)),
      hole_after_ticks_(static_cast<std::uint64_t>(std::ceil(s.faults.lease_s / s.dt))) {
  for (const guidance::AgentSpec& a : s.agents) {
    ids_.push_back(a.id);
  }
  record_.scenario = s;
  record_.scenario_hash = scenario::scenario_hash(s);
  record_.producer = "supervisor";
}

void RecordAssembler::update_final_tick() {
  std::uint64_t end = UINT64_MAX;
  for (guidance::AgentId id : ids_) {
    const auto f = final_of_.find(id);
    if (f != final_of_.end()) {
      end = std::min(end, f->second);
    } else if (expected(id)) {
      final_tick_ = UINT64_MAX;  // an agent still flying has not ended its run
      return;
    }
  }
  final_tick_ = end;
}

void RecordAssembler::add_state(const membership::PeerState& p) {
  const auto f = final_of_.find(p.id);
  if (p.final) {
    if (f == final_of_.end() || p.tick < f->second) {
      final_of_[p.id] = p.tick;
      update_final_tick();
    }
  } else if (f != final_of_.end() && p.tick > f->second) {
    // A sample after a "final" one: that one did not end the agent's run.
    final_of_.erase(f);
    update_final_tick();
  }
  if (p.tick < next_tick_) {
    return;  // already logged (exactly once)
  }
  samples_[p.tick].emplace(p.id, p);
  const auto [it, added] = seen_of_.try_emplace(p.id, p.tick, p.tick);
  if (!added) {
    it->second.first = std::min(it->second.first, p.tick);
    it->second.second = std::max(it->second.second, p.tick);
  }
}

void RecordAssembler::add_event(std::uint64_t tick, std::uint32_t index, const sim::EventRecord& e,
                                bool keep_if_late) {
  if (tick < next_tick_) {
    // A restarted supervisor hears the transient-local events again: keep each once.
    if (keep_if_late && late_events_
                            .insert(std::to_string(tick) + ' ' + std::to_string(index) + ' ' +
                                    e.type + ' ' + e.detail)
                            .second) {
      record_.events.push_back(e);
    }
    return;
  }
  events_[tick].emplace(index, e);
}

void RecordAssembler::mark_lost(guidance::AgentId id, std::uint64_t tick) {
  auto& spans = absent_[id];
  if (!spans.empty() && (spans.back().second == UINT64_MAX || tick < spans.back().second)) {
    // Lost already, or a loss reported after the rejoin that ended it: the same absence.
    spans.back().first = std::min(spans.back().first, tick);
  } else {
    spans.emplace_back(tick, UINT64_MAX);
  }
  update_final_tick();
}

void RecordAssembler::rejoin(guidance::AgentId id, std::uint64_t tick) {
  auto& spans = absent_[id];
  if (!spans.empty() && spans.back().second == UINT64_MAX) {
    spans.back().second = std::max(tick, spans.back().first);
    update_final_tick();
    return;
  }
  if (!spans.empty() && spans.back().second >= tick) {
    return;  // heard already
  }
  // Its loss has not reached us (yet): it is absent from the first tick whose row lacks it.
  for (std::uint64_t k = next_tick_; k < tick; ++k) {
    const auto here = samples_.find(k);
    const auto after = samples_.find(k + 1);
    if (here == samples_.end() || here->second.count(id) == 0 || after == samples_.end() ||
        after->second.count(id) == 0) {
      spans.emplace_back(k, tick);
      return;
    }
  }
}

bool RecordAssembler::expected(guidance::AgentId id) const {
  const auto it = absent_.find(id);
  return it == absent_.end() || it->second.empty() || it->second.back().second != UINT64_MAX;
}

bool RecordAssembler::absent(guidance::AgentId id, std::uint64_t k) const {
  const auto it = absent_.find(id);
  if (it == absent_.end()) {
    return false;
  }
  return std::any_of(it->second.begin(), it->second.end(),
                     [k](const auto& span) { return k >= span.first && k < span.second; });
}

void RecordAssembler::note_missing(std::uint64_t last, const char* type, const std::string& why) {
  const sim::MissingTicks m{next_tick_, last, why};
  record_.missing.push_back(m);
  sim::EventRecord e;
  e.tick = next_tick_;
  e.t = static_cast<double>(next_tick_) * scenario_.dt;
  e.type = type;
  char text[160];
  std::snprintf(text, sizeof text, "ticks %llu..%llu (t %.2f-%.2f s) not in the record: ",
                static_cast<unsigned long long>(m.first_tick),
                static_cast<unsigned long long>(m.last_tick), e.t,
                static_cast<double>(m.last_tick) * scenario_.dt);
  e.detail = text + why;
  record_.events.push_back(e);
}

void RecordAssembler::skip_to(std::uint64_t tick, const std::string& why) {
  if (tick <= next_tick_ || finished_) {
    return;
  }
  note_missing(tick - 1, "supervisor_gap", why);
  samples_.erase(samples_.begin(), samples_.lower_bound(tick));
  events_.erase(events_.begin(), events_.lower_bound(tick));
  next_tick_ = tick;
  if (next_tick_ >= final_tick_) {
    finished_ = true;
  }
}

bool RecordAssembler::complete(std::uint64_t k) const {
  const auto here = samples_.find(k);
  const auto after = samples_.find(k + 1);
  bool anyone = false;
  for (guidance::AgentId id : ids_) {
    if (absent(id, k)) {
      continue;
    }
    anyone = true;
    if (here == samples_.end() || here->second.count(id) == 0 || after == samples_.end() ||
        after->second.count(id) == 0) {
      // Once that agent's samples are a lease's worth of ticks further, the missing one is
      // lost for good (a reader that fell behind a keep-last history, real time): the row is a
      // hole, not something to wait for. (A writer's samples arrive in order; the margin
      // covers any reordering on the way.)
      // Its final sample, later than k + 1, says the same. Only between samples: before the
      // first one this supervisor heard of that agent (a restarted supervisor hears only the
      // writers' recent histories) it waits, for the resume plan to skip what nobody logged.
      const auto seen = seen_of_.find(id);
      const auto fin = final_of_.find(id);
      const bool final_later = fin != final_of_.end() && fin->second > k + 1;
      if (!holes_allowed_ || seen == seen_of_.end() || seen->second.first >= k ||
          (!final_later && seen->second.second <= k + 1 + hole_after_ticks_)) {
        return false;
      }
      continue;
    }
    // The agent's group events of tick k travel on another topic: wait for all it announced.
    const std::uint32_t expected = after->second.at(id).event_count;
    if (expected > 0) {
      std::uint32_t have = 0;
      const auto ev = events_.find(k);
      if (ev != events_.end()) {
        for (const auto& index_event : ev->second) {
          have += index_event.second.leader == id ? 1U : 0U;
        }
      }
      if (have < expected) {
        return false;
      }
    }
  }
  // Nobody expected at k: a row of nobody is written only once a later tick has data (a lost
  // agent came back); without that, the loop appended empty ticks until memory ran out (seen:
  // 6–9 GB when every agent was declared lost at once).
  return anyone || samples_.upper_bound(k) != samples_.end();
}

void RecordAssembler::append(std::uint64_t k) {
  const std::size_t n = ids_.size();
  std::vector<guidance::AgentSnapshot> snap(n);
  const auto& here = samples_[k];
  const auto& after = samples_[k + 1];
  const double t = static_cast<double>(k) * scenario_.dt;
  for (const auto& index_event : events_[k]) {
    record_.events.push_back(index_event.second);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const guidance::AgentId id = ids_[i];
    snap[i].id = id;
    const auto h = here.find(id);
    const auto a = after.find(id);
    if (h == here.end() || a == after.end()) {
      snap[i].alive = false;
      snap[i].state.p_W = Eigen::Vector3d::Constant(std::nan(""));
      if (!absent(id, k)) {  // a lost sample: a hole in its rows
        const auto g = std::find_if(gaps_.rbegin(), gaps_.rend(),
                                    [id](const Gap& x) { return x.agent == id; });
        if (g != gaps_.rend() && g->to_tick + 1 == k) {
          g->to_tick = k;
        } else {
          gaps_.push_back(Gap{id, k, k});
        }
      }
      continue;
    }
    snap[i].state = h->second.state;
    snap[i].arrived = h->second.arrived;
    record_.states.push_back({.tick = k,
                              .t = t,
                              .id = id,
                              .state = h->second.state,
                              .command = a->second.command,
                              .mode = a->second.mode,
                              .group = a->second.group,
                              .leader = a->second.leader,
                              .omega_cmd = a->second.omega_cmd,
                              .alive = true,
                              .arrived = h->second.arrived});
  }
  record_.separations.push_back(sim::measure_separations(k, t, snap, scenario_.obstacles));
  const sim::SeparationRecord& sep = record_.separations.back();
  bool violating = false;
  for (std::size_t j = 0; j < sep.obstacle_distance.size(); ++j) {
    const double d = sep.obstacle_distance[j];
    if (std::isfinite(d)) {
      min_obstacle_ = std::min(min_obstacle_, d);
      violating =
          violating || d < scenario_.obstacles[j % scenario_.obstacles.size()].safety_radius;
    }
  }
  violation_ticks_ += violating ? 1 : 0;
  for (sim::EventRecord& e : monitor_.update(sep)) {
    record_.events.push_back(std::move(e));
  }
  samples_.erase(samples_.begin(), samples_.upper_bound(k));
  events_.erase(events_.begin(), events_.upper_bound(k));
  record_.ticks = k + 1;
  record_.end_time = t;
  next_tick_ = k + 1;
  if (k + 1 >= final_tick_) {
    finished_ = true;
  }
}

std::size_t RecordAssembler::flush() {
  std::size_t appended = 0;
  if (next_tick_ > 0 && next_tick_ >= final_tick_) {
    finished_ = true;  // the last agent's final sample came after its earlier ticks were logged
  }
  while (!finished_ && complete(next_tick_)) {
    append(next_tick_);
    ++appended;
  }
  return appended;
}

sim::RunRecord RecordAssembler::finish(const std::string& why_unfinished) {
  flush();
  // The groups at the end, from the rows of the last tick logged: an agent lost before it is in
  // no group (its last row named the group it had then).
  record_.final_groups.groups.clear();
  std::map<guidance::GroupId, guidance::Group> groups;
  for (auto r = record_.states.rbegin(); r != record_.states.rend() && r->tick + 1 == record_.ticks;
       ++r) {
    guidance::Group& g = groups[r->group];
    g.id = r->group;
    g.leader = r->leader;
    g.members.push_back(r->id);
    g.mode = r->mode;
  }
  for (auto& id_group : groups) {
    guidance::Group& g = id_group.second;
    std::sort(g.members.begin(), g.members.end());
    record_.final_groups.groups.push_back(g);
  }
  // Whatever is left is a hole in the record: say which agents and ticks.
  if (!finished_) {
    for (guidance::AgentId id : ids_) {
      std::uint64_t first = UINT64_MAX;
      std::uint64_t last = 0;
      for (const auto& [k, m] : samples_) {
        if (k >= next_tick_ && m.count(id) == 0) {
          first = std::min(first, k);
          last = std::max(last, k);
        }
      }
      if (first != UINT64_MAX) {
        gaps_.push_back(Gap{id, first, last});
      }
    }
    // The record stops short of the run's end: the rest is missing, and the record says so.
    note_missing(std::max(next_tick_, last_tick_), "record_incomplete", why_unfinished);
    finished_ = true;
  }
  return record_;
}

}  // namespace skein::supervisor
