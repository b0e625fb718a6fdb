// Separations of one tick (agent–obstacle and agent–agent distances) and the monitor that turns
// them into violation events.
#pragma once

#include <cstdint>
#include <vector>

#include "skein/guidance/types.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/sim/run_record.hpp"

namespace skein::sim {

// Distances at sim time t. agents are in scenario order; obstacles in scenario order, each at
// Obstacle::position_at(t). An agent that is not alive gets NaN obstacle distances and takes no
// part in the inter-agent minimum. With fewer than two live agents min_inter_agent is NaN and
// closest_a/closest_b are kNoAgent. All distances are 3D Euclidean [m].
SeparationRecord measure_separations(std::uint64_t tick, double t,
                                     const std::vector<guidance::AgentSnapshot>& agents,
                                     const std::vector<guidance::Obstacle>& obstacles);

// Watches the separations tick by tick and reports when a limit starts and stops being broken:
//   "violation" / "violation_end"                   agent inside / out of an obstacle's R_p
//   "separation_violation" / "separation_violation_end"  min inter-agent distance below /
//                                                   back above scenario.min_inter_agent
// One event per entry and one per exit; nothing while the state does not change. The event's
// agent is the one concerned (separation: closest_a, the detail names the other); an "_end"
// event's detail gives the smallest distance of the episode and its duration.
class ViolationMonitor {
 public:
  explicit ViolationMonitor(const scenario::Scenario& s);

  // Events caused by this tick (usually none). Records must come in tick order and carry
  // agents × obstacles distances in scenario order; throws std::invalid_argument otherwise.
  std::vector<EventRecord> update(const SeparationRecord& sep);

 private:
  struct Episode {
    bool inside = false;
    double start_t = 0.0;
    double min_distance = 0.0;
  };

  std::vector<guidance::AgentId> agent_ids_;
  std::vector<guidance::ObstacleId> obstacle_ids_;
  std::vector<double> safety_radii_;
  double min_inter_agent_;
  std::vector<Episode> obstacle_episodes_;  // [agent index * n_obstacles + obstacle index]
  Episode separation_episode_;
  guidance::AgentId separation_a_ = guidance::kNoAgent;  // closest pair at the episode's minimum
  guidance::AgentId separation_b_ = guidance::kNoAgent;
};

}  // namespace skein::sim
