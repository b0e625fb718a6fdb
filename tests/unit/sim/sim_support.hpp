// Helpers for the closed-loop tests: fly a scenario file and read off what GUIDANCE.md §12.2
// asks about.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "skein/scenario/scenario.hpp"
#include "skein/sim/simulator.hpp"
#include "skein/sim/summary.hpp"

namespace skein::sim::test {

inline scenario::Scenario load(const std::string& name, const std::vector<std::string>& sets = {}) {
  return scenario::load_scenario(std::string(SKEIN_SCENARIO_DIR) + "/" + name + ".yaml", sets);
}

struct Flight {
  RunRecord record;
  nlohmann::json summary;
};

inline Flight fly(const scenario::Scenario& s) {
  Flight f;
  f.record = Simulator(s).run();
  f.summary = summarize(f.record);
  return f;
}

inline std::vector<const EventRecord*> events_of(const RunRecord& r, const std::string& type) {
  std::vector<const EventRecord*> out;
  for (const EventRecord& e : r.events) {
    if (e.type == type) {
      out.push_back(&e);
    }
  }
  return out;
}

inline double min_distance(const nlohmann::json& summary, guidance::AgentId id) {
  for (const nlohmann::json& a : summary.at("agents")) {
    if (a.at("id").get<guidance::AgentId>() == id) {
      return a.at("min_obstacle_distance_m").get<double>();
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace skein::sim::test
