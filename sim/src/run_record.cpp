#include "skein/sim/run_record.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace skein::sim {

EventRecord to_record(const guidance::GuidanceEvent& e, std::uint64_t tick) {
  EventRecord r;
  r.t = e.t;
  r.tick = tick;
  r.type = guidance::to_string(e.type);
  r.group = e.group;
  r.leader = e.leader;
  r.members = e.members;
  r.side = e.side;
  if (e.type == guidance::EventType::kAvoidStart || e.type == guidance::EventType::kAvoidEnd ||
      e.type == guidance::EventType::kLimitClip) {
    r.plane = guidance::to_string(e.plane);
  }
  r.commanding = e.commanding;
  r.omega_c = e.omega_c;
  r.omega_lim = std::isfinite(e.omega_lim) ? e.omega_lim : std::nan("");  // none (vertical)
  r.parent = e.parent;
  r.detail = e.detail;
  if (e.obstacle != guidance::kNoObstacle) {
    if (!r.detail.empty()) {
      r.detail.push_back(' ');
    }
    r.detail.append("obstacle=").append(std::to_string(e.obstacle));
  }
  return r;
}

std::vector<guidance::AgentId> agent_ids(const RunRecord& rec) {
  std::vector<guidance::AgentId> ids;
  for (const guidance::AgentSpec& a : rec.scenario.agents) ids.push_back(a.id);
  if (ids.empty()) {
    for (const AgentTickRecord& r : rec.states) {
      if (std::find(ids.begin(), ids.end(), r.id) == ids.end()) ids.push_back(r.id);
    }
  }
  return ids;
}

}  // namespace skein::sim
