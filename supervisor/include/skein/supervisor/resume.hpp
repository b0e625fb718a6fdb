// Where a resumed supervisor's record goes on (no DDS, no clocks: the caller passes now).
//
// A supervisor killed mid-run is started again with --resume: it replays its journal, then
// listens. The first sample heard from each agent (its writer's transient-local history comes
// first) bounds what can still be logged; the largest of them is the first tick every agent can
// still complete, and the ticks before it that the journal lacks were flown while no supervisor
// ran. An agent not heard within listen_s of the first sample died meanwhile.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "skein/supervisor/record_assembler.hpp"

namespace skein::supervisor {

class ResumePlan {
 public:
  explicit ResumePlan(bool resuming, double listen_s = 2.0)
      : pending_(resuming), listen_s_(listen_s) {}
  bool pending() const { return pending_; }
  // A released state sample, at now_s (any clock in seconds).
  void on_sample(guidance::AgentId id, std::uint64_t tick, double now_s);

  struct Decision {
    std::uint64_t from = 0;                  // the record goes on at this tick
    std::vector<guidance::AgentId> unheard;  // expected agents never heard: their rows end there
  };
  // Once every agent the record still expects was heard, or listen_s passed since the first
  // sample: where to go on (then pending() is false). nullopt while still listening.
  std::optional<Decision> decide(const RecordAssembler& as,
                                 const std::vector<guidance::AgentId>& agents, double now_s);

 private:
  bool pending_;
  double listen_s_;
  std::map<guidance::AgentId, std::uint64_t> first_tick_;
  double first_heard_s_ = 0.0;
};

}  // namespace skein::supervisor
