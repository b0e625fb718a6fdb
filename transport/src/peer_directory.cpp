#include "skein/transport/peer_directory.hpp"

#include <algorithm>
#include <vector>

namespace skein::transport {

PeerDirectory::Observer PeerDirectory::join() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return next_++;
}

void PeerDirectory::discovered(Observer o, const std::string& name, const std::string& guid) {
  const std::lock_guard<std::mutex> lock(mutex_);
  present_[{o, guid}] = name;
  gone_since_.erase(name);
}

void PeerDirectory::removed(Observer o, const std::string& guid, Clock::time_point now) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = present_.find({o, guid});
  if (it == present_.end()) {
    return;
  }
  const std::string name = it->second;
  present_.erase(it);
  went_nts(name, now);
}

void PeerDirectory::closed(Observer o, Clock::time_point now) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> names;
  for (auto it = present_.begin(); it != present_.end();) {
    if (it->first.first == o) {
      names.push_back(it->second);
      it = present_.erase(it);
    } else {
      ++it;
    }
  }
  for (const std::string& name : names) {
    went_nts(name, now);
  }
}

std::optional<double> PeerDirectory::gone_s(const std::string& name, Clock::time_point now) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = gone_since_.find(name);
  if (it == gone_since_.end()) {
    return std::nullopt;
  }
  return std::chrono::duration<double>(now - it->second).count();
}

bool PeerDirectory::present(const std::string& name) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return present_nts(name);
}

bool PeerDirectory::present_nts(const std::string& name) const {
  return std::any_of(present_.begin(), present_.end(),
                     [&](const auto& e) { return e.second == name; });
}

void PeerDirectory::went_nts(const std::string& name, Clock::time_point now) {
  if (!present_nts(name)) {
    gone_since_.emplace(name, now);  // keeps an earlier time
  }
}

}  // namespace skein::transport
