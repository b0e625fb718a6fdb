#include "skein/launcher/processes.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include "skein/app/exit_codes.hpp"

namespace skein::launcher {

ProcessGroup::ProcessGroup() {
  sigemptyset(&signals_);
  sigaddset(&signals_, SIGCHLD);
  sigaddset(&signals_, SIGINT);
  sigaddset(&signals_, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals_, &old_mask_);
}

ProcessGroup::~ProcessGroup() {
  stop_all(std::chrono::milliseconds(2000));
  pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
}

std::string self_exe_path() {
  std::string p = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string deleted = " (deleted)";
  if (p.size() > deleted.size() &&
      p.compare(p.size() - deleted.size(), deleted.size(), deleted) == 0) {
    p.resize(p.size() - deleted.size());
  }
  return p;
}

pid_t ProcessGroup::spawn(const std::string& name, const std::vector<std::string>& argv) {
  if (argv.empty()) {
    throw std::invalid_argument("cannot start " + name + ": no program given");
  }
  // The file at argv[0] may have been replaced since we started; our own image has not.
  const std::string path = argv[0] == self_exe_path() ? "/proc/self/exe" : argv[0];
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) {
    args.push_back(const_cast<char*>(a.c_str()));
  }
  args.push_back(nullptr);
  const std::string netns = netns_of_ ? netns_of_(name) : std::string();
  int pipefd[2];
  if (pipe2(pipefd, O_CLOEXEC) != 0) {
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  }
  if (pid == 0) {
    // Child: default signal mask, then exec. On failure, tell the parent through the pipe.
    pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
    close(pipefd[0]);
    // A launcher that dies (SIGKILL) takes its processes with it: SIGTERM, so that they end as
    // when it stops them (the supervisor writes the run folder with what it logged). A parent
    // gone already, before the prctl, would never send it.
    if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) {
      _exit(127);
    }
    // Nothing of the launcher's but stdio reaches the child: its watcher's or its Discovery
    // Server's sockets, inherited, would keep their ports held while the child runs. Every
    // descriptor from 3 up closes at exec (the pipe below does already).
    (void)close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);
    if (!netns.empty()) {
      const int fd = open(netns.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0 || setns(fd, CLONE_NEWNET) != 0) {
        const int err = errno;
        (void)!write(pipefd[1], &err, sizeof err);
        _exit(127);
      }
      close(fd);
    }
    execv(path.c_str(), args.data());
    const int err = errno;
    (void)!write(pipefd[1], &err, sizeof err);
    _exit(127);
  }
  close(pipefd[1]);
  int err = 0;
  const ssize_t n = read(pipefd[0], &err, sizeof err);
  close(pipefd[0]);
  if (n == static_cast<ssize_t>(sizeof err)) {
    waitpid(pid, nullptr, 0);
    throw std::runtime_error("cannot start " + name + " (" + argv[0] +
                             (netns.empty() ? "" : ", in " + netns) + "): " + std::strerror(err));
  }
  children_.push_back(Child{
      .name = name, .pid = pid, .running = true, .started = std::chrono::steady_clock::now()});
  return pid;
}

void ProcessGroup::sample_memory() {
  for (Child& c : children_) {
    if (!c.running) {
      continue;
    }
    std::FILE* f = std::fopen(("/proc/" + std::to_string(c.pid) + "/smaps_rollup").c_str(), "r");
    if (f == nullptr) {
      continue;
    }
    char line[256];
    while (std::fgets(line, sizeof line, f) != nullptr) {
      long kb = 0;
      if (std::sscanf(line, "Pss: %ld kB", &kb) == 1) {
        c.max_pss_kb = std::max(c.max_pss_kb, kb);
        break;
      }
    }
    std::fclose(f);
  }
}

bool ProcessGroup::reap_one(Child& c, bool block) {
  int status = 0;
  rusage ru{};
  if (!c.running || wait4(c.pid, &status, block ? 0 : WNOHANG, &ru) != c.pid) {
    return false;
  }
  c.running = false;
  c.status = status;
  c.ended = std::chrono::steady_clock::now();
  c.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
            static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
  c.max_rss_kb = ru.ru_maxrss;
  return true;
}

bool ProcessGroup::reap(bool block) {
  bool any = false;
  for (Child& c : children_) {
    any = reap_one(c, block) || any;
  }
  return any;
}

std::string ProcessGroup::wait_any(std::chrono::milliseconds timeout, bool* interrupted) {
  std::vector<bool> was;
  for (const Child& c : children_) {
    was.push_back(c.running);
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    reap(false);
    for (std::size_t i = 0; i < children_.size(); ++i) {
      if (was[i] && !children_[i].running) {
        return children_[i].name;
      }
    }
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds(0)) {
      return "";
    }
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
    timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
    const int sig = sigtimedwait(&signals_, nullptr, &ts);
    if (sig == SIGINT || sig == SIGTERM) {
      if (interrupted != nullptr) {
        *interrupted = true;
      }
      return "";
    }
  }
}

pid_t ProcessGroup::signal(const std::string& name, int sig) {
  for (const Child& c : children_) {
    if (c.name == name && c.running) {
      return kill(c.pid, sig) == 0 ? c.pid : -1;
    }
  }
  return -1;
}

void ProcessGroup::stop_matching(const std::function<bool(const Child&)>& pick,
                                 std::chrono::milliseconds grace) {
  reap(false);
  auto left = [&]() {
    return std::any_of(children_.begin(), children_.end(),
                       [&](const Child& c) { return c.running && pick(c); });
  };
  if (!left()) {
    return;
  }
  for (const Child& c : children_) {
    if (c.running && pick(c)) {
      kill(c.pid, SIGTERM);
      kill(c.pid, SIGCONT);  // a stopped child (a stop: fault) must run to end
    }
  }
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (left() && std::chrono::steady_clock::now() < deadline) {
    bool ignored = false;
    wait_any(std::chrono::milliseconds(50), &ignored);
  }
  for (Child& c : children_) {
    if (c.running && pick(c)) {
      kill(c.pid, SIGKILL);
      reap_one(c, true);
    }
  }
}

void ProcessGroup::stop_all(std::chrono::milliseconds grace) {
  stop_matching([](const Child&) { return true; }, grace);
}

void ProcessGroup::stop_all(std::chrono::milliseconds grace, const std::string& last_prefix,
                            std::chrono::milliseconds last_grace) {
  auto is_last = [&](const Child& c) { return c.name.rfind(last_prefix, 0) == 0; };
  stop_matching([&](const Child& c) { return !is_last(c); }, grace);
  stop_matching(is_last, last_grace);
}

bool ProcessGroup::all_done() const {
  return std::none_of(children_.begin(), children_.end(), [](const Child& c) { return c.running; });
}

const Child* ProcessGroup::find(const std::string& name) const {
  const auto it = std::find_if(children_.begin(), children_.end(),
                               [&](const Child& c) { return c.name == name; });
  return it == children_.end() ? nullptr : &*it;
}

int ProcessGroup::exit_code(const Child& c) {
  if (WIFEXITED(c.status)) {
    return WEXITSTATUS(c.status);
  }
  if (WIFSIGNALED(c.status)) {
    return app::kExitSignalBase + WTERMSIG(c.status);
  }
  return app::kExitInternal;
}

CpuLoad::CpuLoad(int n) {
  for (int i = 0; i < n; ++i) {
    const pid_t pid = fork();
    if (pid < 0) {
      throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
    }
    if (pid == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      volatile unsigned long spin = 0;
      for (;;) {
        spin = spin + 1;
      }
    }
    pids_.push_back(pid);
  }
}

CpuLoad::~CpuLoad() {
  for (pid_t pid : pids_) {
    kill(pid, SIGKILL);
  }
  for (pid_t pid : pids_) {
    int status = 0;
    waitpid(pid, &status, 0);
  }
}

std::set<std::string> shm_files() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("fastrtps_", 0) == 0 || n.rfind("fastdds_", 0) == 0 ||
        n.rfind("sem.fastrtps_", 0) == 0) {
      out.insert(n);
    }
  }
  return out;
}

namespace {

// /dev/shm files some process still holds open (via /proc/*/fd and /proc/*/maps).
std::set<std::string> shm_in_use() {
  std::set<std::string> used;
  std::error_code ec;
  for (const auto& p : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string pid = p.path().filename().string();
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    std::error_code ec2;
    for (const auto& fd : std::filesystem::directory_iterator(p.path() / "fd", ec2)) {
      std::error_code ec3;
      const std::filesystem::path target = std::filesystem::read_symlink(fd.path(), ec3);
      if (!ec3 && target.parent_path() == "/dev/shm") {
        used.insert(target.filename().string());
      }
    }
    FILE* maps = std::fopen((p.path() / "maps").c_str(), "r");
    if (maps != nullptr) {
      char line[1024];
      while (std::fgets(line, sizeof line, maps) != nullptr) {
        const char* at = std::strstr(line, "/dev/shm/");
        if (at != nullptr) {
          std::string name(at + 9);
          while (!name.empty() && (name.back() == '\n' || name.back() == ' ')) {
            name.pop_back();
          }
          const std::size_t del = name.find(" (deleted)");
          used.insert(del == std::string::npos ? name : name.substr(0, del));
        }
      }
      std::fclose(maps);
    }
  }
  return used;
}

}  // namespace

int remove_stale_shm(const std::set<std::string>& before) {
  const std::set<std::string> now = shm_files();
  const std::set<std::string> used = shm_in_use();
  int removed = 0;
  for (const std::string& n : now) {
    if (before.count(n) > 0 || used.count(n) > 0) {
      continue;
    }
    std::error_code ec;
    if (std::filesystem::remove(std::filesystem::path("/dev/shm") / n, ec)) {
      ++removed;
    }
  }
  return removed;
}

}  // namespace skein::launcher
