// A swarm of AgentCores exchanging their samples in memory, each in its own order: the replicated
// design of the lockstep mode without DDS. Shared by the agent and supervisor tests.
#pragma once

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "skein/agent/agent_core.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein::agent {

inline scenario::Scenario load(const std::string& name, const std::vector<std::string>& sets = {}) {
  return scenario::load_scenario(std::string(SKEIN_SCENARIO_DIR) + "/" + name + ".yaml", sets);
}

// Flies the scenario with one AgentCore per agent and a radar computed from the published
// states; returns every agent's published samples, tick-major.
// With newest = true the cores take the real-time step (newest data, never blocking) on the
// same complete deliveries.
inline std::vector<PeerState> fly_replicated(
    const scenario::Scenario& s, std::uint64_t shuffle_seed,
    std::vector<std::vector<guidance::GuidanceEvent>>* events = nullptr, bool newest = false) {
  std::vector<AgentCore> cores;
  for (const guidance::AgentSpec& a : s.agents) {
    cores.emplace_back(s, a.id);
  }
  const guidance::RadarModel radar = scenario::radar_model(s);
  std::set<guidance::AgentId> live;
  for (const guidance::AgentSpec& a : s.agents) {
    live.insert(a.id);
  }
  std::vector<PeerState> current;
  for (const AgentCore& c : cores) {
    current.push_back(c.initial_state());
  }
  std::vector<PeerState> published = current;
  std::mt19937_64 rng(shuffle_seed);
  for (int guard = 0; guard < 100000; ++guard) {
    // Delivery in a different order to every core.
    for (AgentCore& c : cores) {
      std::vector<PeerState> order = current;
      std::shuffle(order.begin(), order.end(), rng);
      for (const PeerState& p : order) {
        c.offer_state(p);
      }
      for (const PeerState& p : order) {
        c.offer_tracks(p.tick,
                       guidance::radar_tracks(radar, p.id, p.state, s.obstacles, p.tick, p.t));
      }
    }
    std::vector<PeerState> next;
    bool finished = false;
    for (AgentCore& c : cores) {
      EXPECT_TRUE(c.ready(live, true));
      const StepResult r = newest ? c.step_newest(live) : c.step(live);
      next.push_back(r.next);
      finished = r.finished;
      if (events != nullptr && c.self() == cores.front().self()) {
        events->push_back(r.events);
      }
    }
    for (const PeerState& p : next) {
      published.push_back(p);
    }
    if (finished) {
      break;
    }
    current = next;
  }
  return published;
}

}  // namespace skein::agent
