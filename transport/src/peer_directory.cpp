#include "skein/transport/peer_directory.hpp"

#include <algorithm>
#include <set>

namespace skein::transport {

PeerDirectory::Observer PeerDirectory::join() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return next_++;
}

void PeerDirectory::discovered(Observer o, const std::string& guid) {
  const std::lock_guard<std::mutex> lock(mutex_);
  present_.emplace(o, guid);
  gone_since_.erase(guid);
}

void PeerDirectory::removed(Observer o, const std::string& guid, Clock::time_point now) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (present_.erase({o, guid}) > 0 && !present_nts(guid)) {
    gone_since_.emplace(guid, now);  // keeps an earlier time
  }
}

void PeerDirectory::closed(Observer o, Clock::time_point now) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> guids;
  for (auto it = present_.begin(); it != present_.end();) {
    if (it->first == o) {
      guids.push_back(it->second);
      it = present_.erase(it);
    } else {
      ++it;
    }
  }
  for (const std::string& guid : guids) {
    if (!present_nts(guid)) {
      gone_since_.emplace(guid, now);
    }
  }
}

std::vector<PeerDirectory::Entry> PeerDirectory::entries() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::set<std::string> there;
  for (const auto& [observer, guid] : present_) {
    there.insert(guid);
  }
  std::vector<Entry> out;
  for (const std::string& guid : there) {
    out.push_back({guid, std::nullopt});
  }
  for (const auto& [guid, since] : gone_since_) {
    out.push_back({guid, since});
  }
  return out;
}

bool PeerDirectory::present_nts(const std::string& guid) const {
  return std::any_of(present_.begin(), present_.end(),
                     [&](const auto& e) { return e.second == guid; });
}

}  // namespace skein::transport
