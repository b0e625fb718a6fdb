#include "skein/launcher/linked_sim.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <vector>

#include "skein/agent/agent_core.hpp"
#include "skein/guidance/sensing.hpp"
#include "skein/membership/decision_check.hpp"
#include "skein/membership/peer_state.hpp"
#include "skein/supervisor/record_assembler.hpp"

namespace skein::launcher {

namespace {

// Whether some flying agent's group differs from its leader's copy of it.
bool tables_disagree(const std::vector<agent::AgentCore>& cores, const std::vector<bool>& flying) {
  for (std::size_t i = 0; i < cores.size(); ++i) {
    const guidance::Group* mine =
        flying[i] ? guidance::group_of(cores[i].groups(), cores[i].self()) : nullptr;
    if (mine == nullptr || mine->leader == cores[i].self()) {
      continue;
    }
    const int l = cores[i].guidance().index_of(mine->leader);
    if (l < 0 || !flying[static_cast<std::size_t>(l)]) {
      continue;
    }
    const guidance::Group* theirs =
        guidance::group_of(cores[static_cast<std::size_t>(l)].groups(), mine->leader);
    if (theirs == nullptr || membership::key_of(*mine) != membership::key_of(*theirs)) {
      return true;
    }
  }
  return false;
}

}  // namespace

double LinkedStats::age_quantile_s(double q, double dt) const {
  std::uint64_t total = 0;
  for (std::uint64_t c : age_ticks) total += c;
  if (total == 0) {
    return 0.0;
  }
  const double target = q * static_cast<double>(total);
  std::uint64_t seen = 0;
  for (std::size_t a = 0; a < age_ticks.size(); ++a) {
    seen += age_ticks[a];
    if (static_cast<double>(seen) >= target) {
      return static_cast<double>(a) * dt;
    }
  }
  return static_cast<double>(age_ticks.size() - 1) * dt;
}

sim::RunRecord fly_linked(const scenario::Scenario& s, LinkedStats* stats) {
  if (!s.network.enabled) {
    throw std::invalid_argument(s.source_path +
                                ": no network: section: fly it with sim::Simulator");
  }
  std::vector<agent::AgentCore> cores;
  cores.reserve(s.agents.size());
  std::set<guidance::AgentId> live;
  for (const guidance::AgentSpec& a : s.agents) {
    cores.emplace_back(s, a.id);
    live.insert(a.id);
  }
  const guidance::RadarModel radar = scenario::radar_model(s);
  supervisor::RecordAssembler record(s);
  std::vector<membership::PeerState> sent;  // the samples of the current tick
  for (const agent::AgentCore& c : cores) {
    sent.push_back(c.initial_state());
  }
  std::vector<bool> flying(cores.size(), true);
  std::vector<guidance::TrackSet> frame;
  std::uint64_t disagreeing = 0;  // the current run of ticks with disagreeing tables
  while (!sent.empty()) {
    // Every sample goes to every agent (each core's link model decides when it may use it);
    // the radar's frame of a tick is computed from that tick's true states.
    frame.clear();
    for (const membership::PeerState& p : sent) {
      record.add_state(p);
      if (!p.final) {
        frame.push_back(guidance::radar_tracks(radar, p.id, p.state, s.obstacles, p.tick, p.t));
      }
    }
    for (std::size_t i = 0; i < cores.size(); ++i) {
      if (!flying[i]) {
        continue;
      }
      for (const membership::PeerState& p : sent) {
        cores[i].offer_state(p);
      }
      for (std::size_t j = 0; j < frame.size(); ++j) {
        cores[i].offer_tracks(sent[j].tick, frame[j]);
      }
    }
    sent.clear();
    for (std::size_t i = 0; i < cores.size(); ++i) {
      agent::AgentCore& c = cores[i];
      if (!flying[i]) {
        continue;
      }
      if (!c.ready(live, true)) {
        throw std::logic_error("linked sim: agent " + std::to_string(c.self()) +
                               " misses an input it should have at tick " +
                               std::to_string(c.tick()));
      }
      const std::uint64_t k = c.tick();
      const agent::StepResult r = c.step(live, true);
      for (std::size_t e = 0; e < r.events.size(); ++e) {
        if (r.events[e].leader == c.self()) {
          record.add_event(k, membership::group_event_index(e, c.self(), c.partial_table()),
                           sim::to_record(r.events[e], k));
        }
      }
      sent.push_back(r.next);
      flying[i] = !r.finished;
      if (stats != nullptr) {
        for (std::size_t j = 0; j < r.state_tick.size(); ++j) {
          if (s.agents[j].id == c.self() || !flying[j] || r.state_tick[j] > k) {
            continue;
          }
          const std::uint64_t age = k - r.state_tick[j];
          if (stats->age_ticks.size() <= age) stats->age_ticks.resize(age + 1, 0);
          ++stats->age_ticks[age];
        }
      }
    }
    if (stats != nullptr) {
      if (tables_disagree(cores, flying)) {
        ++stats->mismatch_ticks;
        ++disagreeing;
        stats->longest_disagreement_s =
            std::max(stats->longest_disagreement_s, static_cast<double>(disagreeing) * s.dt);
      } else {
        disagreeing = 0;
      }
    }
    record.flush();
  }
  if (stats != nullptr) {
    for (const agent::AgentCore& c : cores) {
      stats->states_sent += c.link_counts().first;
      stats->states_lost += c.link_counts().second;
      stats->adopted += c.consistency().adopted;
      stats->left += c.consistency().left;
    }
  }
  sim::RunRecord rec = record.finish();
  rec.producer = "sim";
  return rec;
}

}  // namespace skein::launcher
