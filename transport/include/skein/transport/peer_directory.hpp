// The participants a process has discovered, by name ("skein/<role>/<id>"), over every
// participant it builds in turn (a rebuild at the start makes a new one): which are there now,
// and since when a name that was there has been gone. A participant that left (deleted) or
// whose 4 s lease expired (SIGKILLed, frozen, cut off) is gone; so is one that only a
// participant of this process that has since been closed had discovered, and that no other
// has discovered since (a rebuild's new participant rediscovers every live one within about a
// second; a dead one never comes again). One never discovered is not "gone", only unknown: a
// process that has not started yet (a container started late) looks the same as one that died
// before anyone saw it, and only the first may still come.
//
// No DDS here: each participant's listener (participant.cpp) reports what Fast DDS discovers,
// under a mutex, since it runs on Fast DDS's threads.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

namespace skein::transport {

class PeerDirectory {
 public:
  using Clock = std::chrono::steady_clock;
  using Observer = int;  // one of this process's participants

  // A participant of this process starts reporting: its token.
  Observer join();
  // Observer discovered a participant of this name and GUID (again).
  void discovered(Observer o, const std::string& name, const std::string& guid);
  // The participant of this GUID left, or its lease expired, as observer sees it.
  void removed(Observer o, const std::string& guid, Clock::time_point now);
  // Observer was closed: what only it had discovered is gone from now on.
  void closed(Observer o, Clock::time_point now);
  // How long `name` has been gone: nullopt while some participant of this process has it
  // discovered, and for a name never discovered.
  std::optional<double> gone_s(const std::string& name, Clock::time_point now) const;
  // Some participant of this process has a participant of this name discovered now.
  bool present(const std::string& name) const;

 private:
  bool present_nts(const std::string& name) const;
  void went_nts(const std::string& name, Clock::time_point now);

  mutable std::mutex mutex_;
  Observer next_ = 0;
  std::map<std::pair<Observer, std::string>, std::string> present_;  // (observer, GUID) -> name
  std::map<std::string, Clock::time_point> gone_since_;              // name -> when it went
};

}  // namespace skein::transport
