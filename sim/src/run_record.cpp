#include "skein/sim/run_record.hpp"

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

}  // namespace skein::sim
