// The participants a process has discovered, by GUID, over every participant it builds in turn
// (a rebuild at the start makes a new one): which are there now, and since when one that was
// there has been gone. A participant that left (deleted) or whose 4 s lease expired (SIGKILLed,
// frozen, cut off) is gone; so is one that only a participant of this process that has since
// been closed had discovered, and that no other has discovered since (a rebuild's new
// participant rediscovers every live one within about a second; a dead one never comes again).
// One never discovered is not in it: a process that has not started yet (a container started
// late) looks the same as one that died before anyone saw it, and only the first may still come.
// Which agent a participant speaks for is the caller's to say (its GUID prefix: the port plan's
// participant id, or the authenticated identity; app::all_gone), never the name it announces.
//
// No DDS here: each participant's listener (participant.cpp) reports what Fast DDS discovers,
// under a mutex, since it runs on Fast DDS's threads.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace skein::transport {

class PeerDirectory {
 public:
  using Clock = std::chrono::steady_clock;
  using Observer = int;  // one of this process's participants

  struct Entry {
    std::string guid;                       // the participant's GUID
    std::optional<Clock::time_point> gone;  // since when it is gone; nullopt: there now
  };

  // A participant of this process starts reporting: its token.
  Observer join();
  // Observer discovered the participant of this GUID (again).
  void discovered(Observer o, const std::string& guid);
  // The participant of this GUID left, or its lease expired, as observer sees it.
  void removed(Observer o, const std::string& guid, Clock::time_point now);
  // Observer was closed: what only it had discovered is gone from now on.
  void closed(Observer o, Clock::time_point now);
  // Every participant ever discovered, there or gone.
  std::vector<Entry> entries() const;

 private:
  bool present_nts(const std::string& guid) const;

  mutable std::mutex mutex_;
  Observer next_ = 0;
  std::set<std::pair<Observer, std::string>> present_;   // (observer, GUID)
  std::map<std::string, Clock::time_point> gone_since_;  // GUID -> when it went
};

}  // namespace skein::transport
