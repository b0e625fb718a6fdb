// A wake-up shared by several readers, so that an application loop can sleep until any of them
// has something new (a lockstep barrier waits on peer states, radar tracks and liveliness at
// once). Readers call notify() after every new sample or event; the loop remembers generation()
// before it looks at its readers and then waits for a change of it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace skein::transport {

class WakeSignal {
 public:
  void notify() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++generation_;
    }
    cv_.notify_all();
  }

  std::uint64_t generation() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return generation_;
  }

  // Waits until generation() differs from seen, or timeout. Returns the generation then.
  std::uint64_t wait_for_change(std::uint64_t seen, std::chrono::nanoseconds timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return generation_ != seen; });
    return generation_;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::uint64_t generation_ = 0;
};

}  // namespace skein::transport
