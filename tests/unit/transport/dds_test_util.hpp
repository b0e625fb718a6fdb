// Helpers of the in-process DDS tests: a domain id and topic suffix per test process, and a
// check that a test leaves none of its own shared-memory files in /dev/shm.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "skein/transport/participant.hpp"

namespace skein::transport::test {

// Fast DDS blackbox style: a domain per test process, starting from the PID (0..101, DESIGN.md
// §5), and topics suffixed with the PID and the test's own tag. Two test processes of a parallel
// ctest run would share a domain whenever their PIDs agree modulo 102 (often, with -j): each
// process therefore holds an exclusive flock on /tmp/skein-dds-test-domains/<domain> for its
// lifetime and takes the next free domain. The kernel drops the lock when the process dies,
// however it dies. Domains matter for /dev/shm: Fast DDS's port segments are per domain and
// shared by every process on it.
inline int test_domain() {
  static const int domain = [] {
    const std::string dir = "/tmp/skein-dds-test-domains";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const int first = static_cast<int>(::getpid() % (kMaxDomainId + 1));
    for (int i = 0; i <= kMaxDomainId; ++i) {
      const int d = (first + i) % (kMaxDomainId + 1);
      const std::string path = dir + "/" + std::to_string(d);
      const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
      if (fd < 0) {
        continue;
      }
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
        return d;  // fd stays open (and locked) until the process exits
      }
      ::close(fd);
    }
    return first;  // every domain busy: share one (topics are still per process)
  }();
  return domain;
}

inline ParticipantOptions loopback(const std::string& role, std::uint32_t id,
                                   const std::string& tag) {
  ParticipantOptions o;
  o.domain_id = test_domain();
  o.profile = std::string(kLoopbackShmProfile);  // the in-process tests also check SHM cleanup
  o.role = role;
  o.id = id;
  o.topic_suffix = "_" + std::to_string(::getpid()) + "_" + tag;
  return o;
}

// The /dev/shm files of this process: Fast DDS maps its segments (fastrtps_<id>,
// fastrtps_port<N>) and holds their lock files (..._el) open; each also has a semaphore
// sem.<name>_mutex. Other processes' files are never looked at, let alone removed.
class ShmFiles {
 public:
  // Remembers every /dev/shm/fastrtps_* file this process maps or holds open right now.
  void record_own() { record("self"); }

  // The same for another process of ours (a child about to be killed), by its pid.
  void record(const std::string& pid) {
    const std::string proc = "/proc/" + pid;
    std::ifstream maps(proc + "/maps");
    std::string line;
    while (std::getline(maps, line)) {
      const std::size_t at = line.find("/dev/shm/");
      if (at != std::string::npos) {
        add_family(line.substr(at + 9));
      }
    }
    std::error_code ec;
    for (const auto& fd : std::filesystem::directory_iterator(proc + "/fd", ec)) {
      std::error_code ec2;
      const std::filesystem::path target = std::filesystem::read_symlink(fd.path(), ec2);
      if (!ec2 && target.parent_path() == "/dev/shm") {
        add_family(target.filename().string());
      }
    }
  }

  // Own files still in /dev/shm and used by no other process (a file of a shared port segment
  // that another process on the same domain still maps is that process's, too).
  std::set<std::string> leftovers() const {
    std::set<std::string> left;
    for (const std::string& base : own_) {
      for (const std::string& name : family(base)) {
        std::error_code ec;
        if (std::filesystem::exists("/dev/shm/" + name, ec) && !used_by_other_process(base)) {
          left.insert(name);
        }
      }
    }
    return left;
  }

  // Removes the given own leftovers (only names recorded by record_own()).
  void remove(const std::set<std::string>& names) const {
    std::set<std::string> own_names;
    for (const std::string& base : own_) {
      for (const std::string& name : family(base)) {
        own_names.insert(name);
      }
    }
    for (const std::string& name : names) {
      if (own_names.count(name) != 0) {
        std::error_code ec;
        std::filesystem::remove("/dev/shm/" + name, ec);
      }
    }
  }

  bool empty() const { return own_.empty(); }

 private:
  void add_family(std::string name) {
    if (name.rfind("sem.", 0) == 0) {
      name = name.substr(4);
    }
    if (name.rfind("fastrtps_", 0) != 0) {
      return;
    }
    for (const char* suffix : {"_el", "_mutex"}) {
      const std::string s(suffix);
      if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) {
        name.resize(name.size() - s.size());
      }
    }
    own_.insert(name);
  }

  static std::set<std::string> family(const std::string& base) {
    return {base, base + "_el", "sem." + base + "_mutex"};
  }

  static bool used_by_other_process(const std::string& name) {
    const std::string self = std::to_string(::getpid());
    std::error_code ec;
    for (const auto& proc : std::filesystem::directory_iterator("/proc", ec)) {
      const std::string pid = proc.path().filename().string();
      if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos || pid == self) {
        continue;
      }
      std::ifstream maps(proc.path() / "maps");
      std::string line;
      while (std::getline(maps, line)) {
        if (line.find("/dev/shm/" + name) != std::string::npos) {
          return true;
        }
      }
    }
    return false;
  }

  std::set<std::string> own_;  // segment base names, e.g. fastrtps_port7413
};

// A child process of the test, started by posix_spawn with this process's environment and `env`
// ("NAME=value") added, SIGKILLed and reaped when the handle goes (whatever failed before).
// self_test(FILTER) is the argument list that runs only the (disabled) test FILTER of this same
// binary: a peer process on the test's domain.
class ChildProcess {
 public:
  ChildProcess(std::vector<std::string> argv, const std::vector<std::string>& env) {
    std::vector<std::string> env_strings;
    for (char** e = environ; *e != nullptr; ++e) {
      env_strings.emplace_back(*e);
    }
    env_strings.insert(env_strings.end(), env.begin(), env.end());
    std::vector<char*> envp;
    for (std::string& e : env_strings) {
      envp.push_back(e.data());
    }
    envp.push_back(nullptr);
    std::vector<char*> args;
    for (std::string& a : argv) {
      args.push_back(a.data());
    }
    args.push_back(nullptr);
    if (::posix_spawn(&pid_, args.front(), nullptr, nullptr, args.data(), envp.data()) != 0) {
      pid_ = 0;
    }
  }
  static std::vector<std::string> self_test(const std::string& filter) {
    return {"/proc/self/exe", "--gtest_filter=" + filter, "--gtest_also_run_disabled_tests"};
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ChildProcess(ChildProcess&&) = delete;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ~ChildProcess() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  // Waits for it to end by itself; its wait status (-1 if it was never started).
  int wait() {
    int status = -1;
    if (pid_ > 0 && !reaped_ && ::waitpid(pid_, &status, 0) == pid_) {
      reaped_ = true;
    }
    return status;
  }

 private:
  pid_t pid_ = 0;
  bool reaped_ = false;
};

}  // namespace skein::transport::test
