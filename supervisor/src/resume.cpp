#include "skein/supervisor/resume.hpp"

#include <algorithm>

namespace skein::supervisor {

void ResumePlan::on_sample(guidance::AgentId id, std::uint64_t tick, double now_s) {
  if (!pending_) {
    return;
  }
  if (first_tick_.empty()) {
    first_heard_s_ = now_s;
  }
  first_tick_.try_emplace(id, tick);
}

std::optional<ResumePlan::Decision> ResumePlan::decide(const RecordAssembler& as,
                                                       const std::vector<guidance::AgentId>& agents,
                                                       double now_s) {
  if (!pending_ || first_tick_.empty()) {
    return std::nullopt;
  }
  Decision d;
  for (guidance::AgentId id : agents) {
    if (as.expected(id) && first_tick_.count(id) == 0) {
      d.unheard.push_back(id);
    }
  }
  if (!d.unheard.empty() && now_s - first_heard_s_ <= listen_s_) {
    return std::nullopt;
  }
  d.from = as.next_tick();
  for (const auto& [id, k] : first_tick_) {
    d.from = std::max(d.from, k);
  }
  pending_ = false;
  return d;
}

}  // namespace skein::supervisor
