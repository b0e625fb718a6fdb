// Per-endpoint settings that the XML profile cannot know: the swarm size and the run's timing.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "skein/transport/wake_signal.hpp"

namespace skein::transport {

// The largest max_instances accepted (a swarm far beyond what one host discovers).
inline constexpr std::size_t kMaxInstancesLimit = 4096;

struct WriterOptions {
  // Keyed topics (AgentState, GroupDecision): how many keys this writer may write — required
  // (> 0), or construction throws: Fast DDS keeps 10 instances by default and silently drops the
  // 11th. An agent writes 1 AgentState key; a leader at most N GroupDecision keys. Unkeyed topics
  // (RadarTrack frames, Event): ignored.
  std::size_t max_instances = 0;
  // Deadline period [s] (≤ 0: none); unset: the profile's.
  std::optional<double> deadline_s{};
  // Data writer profile; empty: writer_profile(topic).
  std::string profile{};
  // A reliable writer's heartbeat period [s] (> 0); unset: the profile's (100 ms).
  std::optional<double> heartbeat_period_s{};
};

struct ReaderOptions {
  // Keyed topics: how many keys the reader keeps — required (> 0): the number of agents for
  // AgentState, and of groups that can exist at once (≤ agents) for GroupDecision.
  // Unkeyed topics: ignored.
  std::size_t max_instances = 0;
  // Deadline period [s] requested (must be ≥ the writers'; ≤ 0: none); unset: the profile's.
  std::optional<double> deadline_s{};
  // Data reader profile; empty: reader_profile(topic).
  std::string profile{};
  // Most samples (and, separately, status events) the mailbox holds before it drops the oldest.
  std::size_t mailbox_capacity = 65536;
  // Notified on every new sample or event, e.g. one signal shared by all readers of a process.
  std::shared_ptr<WakeSignal> wake{};
};

}  // namespace skein::transport
