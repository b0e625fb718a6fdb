#include "skein/transport/writer_leases.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace skein::transport {

WriterLeases::WriterLeases(std::chrono::nanoseconds lease) : lease_(lease) {
  if (lease <= std::chrono::nanoseconds::zero()) {
    throw std::invalid_argument("a writer lease must be > 0, got " + std::to_string(lease.count()) +
                                " ns");
  }
}

bool WriterLeases::heard(const std::string& guid, Time when) {
  Writer& w = writers_[guid];
  w.last = std::max(w.last, when);  // two receive threads may deliver out of order
  if (w.alive) {
    return false;
  }
  w.alive = true;
  ++alive_;
  return true;
}

std::vector<std::string> WriterLeases::expire(Time now) {
  std::vector<std::pair<Time, const std::string*>> due;
  for (auto& [guid, w] : writers_) {
    if (w.alive && now - w.last >= lease_) {
      w.alive = false;
      --alive_;
      due.emplace_back(w.last, &guid);
    }
  }
  std::sort(due.begin(), due.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : *a.second < *b.second;
  });
  std::vector<std::string> out;
  out.reserve(due.size());
  for (const auto& d : due) {
    out.push_back(*d.second);
  }
  return out;
}

std::optional<WriterLeases::Time> WriterLeases::next_expiry() const {
  std::optional<Time> first;
  for (const auto& [guid, w] : writers_) {
    if (w.alive && (!first || w.last + lease_ < *first)) {
      first = w.last + lease_;
    }
  }
  return first;
}

}  // namespace skein::transport
