// The scenario loader's targets: a whole file with overrides, and --set / fault-plan text.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "fuzz_fail.hpp"

#include "skein/fuzz/targets.hpp"
#include "skein/scenario/faults.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein::fuzz {
namespace {

using internal::fuzz_fail;

constexpr std::string_view kSetMarker = "#%set";

// A small valid scenario for the --set target (what the lines change).
constexpr const char* kBaseScenario = R"(schema_version: 1
name: fuzz_base
time:
  dt_s: 0.05
  duration_s: 20
formation:
  count: 3
goal:
  position_m: [400, 0, 0]
obstacles:
  - position_m: [200, 5, 0]
    safety_radius_m: 10
faults:
  plan: ["kill:2@5s"]
)";

std::vector<std::string> lines_of(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t nl = text.find('\n', start);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    out.emplace_back(text.substr(start, end - start));
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
  return out;
}

bool within(const Eigen::Vector3d& v, double bound) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= bound;
}

// What a loaded scenario promises: bounded ticks and coordinates, and the canonical form reads
// back as the same scenario.
void check_loaded(const char* target, const scenario::Scenario& s) {
  if (scenario::last_tick(s) > scenario::kMaxTicks) {
    fuzz_fail(target, "last_tick " + std::to_string(scenario::last_tick(s)) + " above kMaxTicks");
  }
  if (!(s.dt >= scenario::kMinDt)) fuzz_fail(target, "dt below kMinDt");
  for (const guidance::Obstacle& o : s.obstacles) {
    if (!within(o.p0_W, scenario::kMaxCoordinate)) fuzz_fail(target, "obstacle position unbounded");
    if (!within(o.v_W, scenario::kMaxSpeed)) fuzz_fail(target, "obstacle velocity unbounded");
  }
  for (const guidance::AgentSpec& a : s.agents) {
    if (!within(a.slot_B, scenario::kMaxCoordinate)) fuzz_fail(target, "slot unbounded");
    if (!(a.limits.v_max <= scenario::kMaxSpeed)) fuzz_fail(target, "v_max unbounded");
  }
  if (!within(s.goal_W, scenario::kMaxCoordinate)) fuzz_fail(target, "goal unbounded");
  const std::string canonical = scenario::to_yaml(s);
  std::string again_hash;
  try {
    again_hash = scenario::scenario_hash(scenario::load_scenario_text(canonical, "canonical.yaml"));
  } catch (const scenario::ScenarioError& e) {
    fuzz_fail(target,
              std::string("the canonical form does not load: ") + e.what() + "\n" + canonical);
  }
  if (again_hash != scenario::scenario_hash(s)) {
    fuzz_fail(target, "the canonical form loads as another scenario:\n" + canonical);
  }
}

void load_checked(const char* target, const std::string& text,
                  const std::vector<std::string>& overrides) {
  scenario::Scenario s;
  try {
    s = scenario::load_scenario_text(text, "fuzz.yaml", overrides);
  } catch (const scenario::ScenarioError& e) {
    const std::string what = e.what();
    if (what.rfind("fuzz.yaml", 0) != 0) fuzz_fail(target, "error without the file: " + what);
    return;  // refused, as documented
  } catch (const std::exception& e) {
    fuzz_fail(target, std::string("an exception other than ScenarioError: ") + e.what());
  }
  check_loaded(target, s);
}

}  // namespace

int scenario_loader_one(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t marker = input.find(kSetMarker);
  std::vector<std::string> overrides;
  if (marker != std::string_view::npos) {
    for (std::string& line : lines_of(input.substr(marker + kSetMarker.size()))) {
      if (!line.empty()) overrides.push_back(std::move(line));
    }
  }
  load_checked("scenario_loader", std::string(input.substr(0, marker)), overrides);
  return 0;
}

int set_and_faults_one(const std::uint8_t* data, std::size_t size) {
  constexpr const char* kTarget = "set_and_faults";
  constexpr int kAgents = 5;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  std::vector<scenario::Fault> plan;
  std::string plan_text;
  for (const std::string& line : lines_of(input)) {
    if (line.rfind("set ", 0) == 0) {
      sets.push_back(line.substr(4));
      continue;
    }
    if (line.rfind("fault ", 0) != 0) continue;
    const std::string item = line.substr(6);
    plan_text += plan_text.empty() ? item : ", " + item;
    try {
      const scenario::Fault f = scenario::parse_fault(item, kAgents);
      const std::string canonical = scenario::to_string(f);
      try {
        if (scenario::to_string(scenario::parse_fault(canonical, kAgents)) != canonical) {
          fuzz_fail(kTarget, "fault '" + item + "' reads back changed from '" + canonical + "'");
        }
      } catch (const std::invalid_argument& e) {
        fuzz_fail(kTarget, "the canonical text '" + canonical + "' of '" + item +
                               "' does not parse: " + e.what());
      }
      plan.push_back(f);
    } catch (const std::invalid_argument&) {
      // refused, as documented
    } catch (const std::exception& e) {
      fuzz_fail(kTarget,
                "parse_fault: an exception other than invalid_argument: " + std::string(e.what()));
    }
  }
  (void)scenario::check_fault_plan(plan);
  const std::vector<scenario::Fault> sorted = scenario::sorted_fault_plan(plan);
  if (sorted.size() != plan.size()) fuzz_fail(kTarget, "sorting changed the plan's size");
  try {
    (void)scenario::parse_fault_plan(plan_text, kAgents);
  } catch (const std::invalid_argument&) {
    // refused, as documented
  } catch (const std::exception& e) {
    fuzz_fail(kTarget, "parse_fault_plan: an exception other than invalid_argument: " +
                           std::string(e.what()));
  }
  if (!sets.empty()) load_checked(kTarget, kBaseScenario, sets);
  return 0;
}

}  // namespace skein::fuzz
