#include "skein/launcher/net_hosts.hpp"

#include <fcntl.h>
#include <sched.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace skein::launcher {
namespace {

namespace fs = std::filesystem;

constexpr const char* kNetnsDir = "/run/netns";
constexpr const char* kOwnerDir = "/run/skein";
constexpr int kMaxDomain = 127;  // 10.77.2D.0/23 stays inside 10.77.0.0/16
constexpr std::size_t kMaxHosts = 509;

const std::regex& netns_re() {
  static const std::regex re("^skein-d([0-9]+)-[a-z0-9-]+$");
  return re;
}
const std::regex& link_re() {
  static const std::regex re("^skd([0-9]+)(br|h[0-9]+)$");
  return re;
}

std::string owner_file(int domain) {
  return std::string(kOwnerDir) + "/net-d" + std::to_string(domain);
}

// Runs ARGV (argv[0] looked up in PATH), its standard input the given text. Throws NetError with
// the command and what it printed when it fails.
std::string run_tool(const std::vector<std::string>& args, const std::string& input = "") {
  std::vector<std::string> argv = args;
  std::vector<char*> cargv;
  for (std::string& a : argv) {
    cargv.push_back(a.data());
  }
  cargv.push_back(nullptr);
  int in[2];
  int out[2];
  if (pipe2(in, O_CLOEXEC) != 0 || pipe2(out, O_CLOEXEC) != 0) {
    throw NetError(std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, out[1], STDERR_FILENO);
  // The launcher blocks SIGCHLD, SIGINT and SIGTERM (ProcessGroup); ip gets the default mask.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = -1;
  const int err = posix_spawnp(&pid, argv[0].c_str(), &fa, &attr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  close(in[0]);
  close(out[1]);
  std::string command;
  for (const std::string& a : args) {
    command += (command.empty() ? "" : " ") + a;
  }
  if (err != 0) {
    close(in[1]);
    close(out[0]);
    throw NetError(
        "cannot run `" + command + "`: " + std::strerror(err) + " (" + args[0] +
        " comes from a Debian package: " + (args[0] == "iptables" ? "iptables" : "iproute2") + ")");
  }
  std::size_t done = 0;
  while (done < input.size()) {
    const ssize_t n = write(in[1], input.data() + done, input.size() - done);
    if (n <= 0) {
      break;  // ip ended early: its exit status and output say why
    }
    done += static_cast<std::size_t>(n);
  }
  close(in[1]);
  std::string printed;
  char buf[512];
  ssize_t n = 0;
  while ((n = read(out[0], buf, sizeof buf)) > 0) {
    printed.append(buf, static_cast<std::size_t>(n));
  }
  close(out[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    while (!printed.empty() && printed.back() == '\n') {
      printed.pop_back();
    }
    throw NetError("`" + command + "` failed" + (printed.empty() ? "" : ": " + printed) +
                   (input.empty() ? "" : " (commands: " + input.substr(0, 300) + ")"));
  }
  return printed;
}

// `ip ARGS...` (batch mode when the input holds commands, one per line).
void run_ip(const std::vector<std::string>& args, const std::string& input = "") {
  std::vector<std::string> argv{"ip"};
  argv.insert(argv.end(), args.begin(), args.end());
  run_tool(argv, input);
}

// Domain D of a name of ours, or -1.
int domain_of(const std::string& name, const std::regex& re) {
  std::smatch m;
  if (!std::regex_match(name, m, re)) {
    return -1;
  }
  try {
    return std::stoi(m[1].str());
  } catch (const std::exception&) {
    return -1;
  }
}

std::vector<std::string> names_in(const char* dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The PID in domain D's owner file when that process lives and is a skein; else 0.
pid_t live_owner(int domain) {
  std::ifstream f(owner_file(domain));
  long pid = 0;
  if (!(f >> pid) || pid <= 0) {
    return 0;
  }
  std::ifstream comm("/proc/" + std::to_string(pid) + "/comm");
  std::string name;
  return comm >> name && name == "skein" ? static_cast<pid_t>(pid) : 0;
}

// Removes domain D's namespaces and links (all of them named as ours), and its owner file.
// Returns what it removed; the first failure is rethrown after trying the rest.
std::vector<std::string> remove_domain(int domain) {
  std::vector<std::string> removed;
  std::string first_error;
  // The links first: deleting a veth's end here takes its peer at once, while a deleted
  // namespace's interfaces go later, in the kernel's own time.
  for (const std::string& link : names_in("/sys/class/net")) {
    if (domain_of(link, link_re()) == domain) {
      try {
        run_ip({"link", "del", link});
        removed.push_back("link " + link);
      } catch (const NetError& e) {
        std::error_code gone;
        if (fs::exists("/sys/class/net/" + link, gone)) {  // else: it went with its namespace
          first_error = first_error.empty() ? e.what() : first_error;
        }
      }
    }
  }
  for (const std::string& ns : names_in(kNetnsDir)) {
    if (domain_of(ns, netns_re()) == domain) {
      try {
        run_ip({"netns", "del", ns});  // its qdiscs and iptables rules go with it
        removed.push_back("namespace " + ns);
      } catch (const NetError& e) {
        first_error = first_error.empty() ? e.what() : first_error;
      }
    }
  }
  std::error_code ec;
  fs::remove(owner_file(domain), ec);
  if (!first_error.empty()) {
    throw NetError(first_error);
  }
  return removed;
}

std::string slug(std::string s) {
  for (char& c : s) {
    c = c == ' ' ? '-' : c;
  }
  return s;
}

}  // namespace

std::optional<HostLayout> parse_host_layout(const std::string& text) {
  if (text == "per-process") {
    return HostLayout::kPerProcess;
  }
  if (text == "per-role") {
    return HostLayout::kPerRole;
  }
  return std::nullopt;
}

std::string host_of(const std::string& process, HostLayout layout) {
  std::string base = process;
  const std::string restarted = " (restarted)";
  if (base.size() > restarted.size() &&
      base.compare(base.size() - restarted.size(), restarted.size(), restarted) == 0) {
    base.resize(base.size() - restarted.size());
  }
  if (layout == HostLayout::kPerRole && base.rfind("agent ", 0) == 0) {
    return "agents";
  }
  return slug(base);
}

std::string netns_name(int domain, const std::string& host) {
  return "skein-d" + std::to_string(domain) + "-" + host;
}

std::string bridge_name(int domain) { return "skd" + std::to_string(domain) + "br"; }

NetHosts::NetHosts(int domain, const std::vector<std::string>& hosts, const KernelLink& every,
                   const std::vector<KernelLink>& links)
    : domain_(domain),
      hosts_(hosts),
      links_(links.empty() ? std::vector<KernelLink>(hosts.size(), every) : links) {
  if (!links.empty() && links.size() != hosts.size()) {
    throw NetError("NetHosts: " + std::to_string(links.size()) + " links for " +
                   std::to_string(hosts.size()) + " hosts");
  }
  for (const KernelLink& link : links_) {
    if (!(link.rate_kbit >= 0.0) || !(link.burst_kb >= 0.0) || !(link.loss >= 0.0) ||
        !(link.loss < 1.0)) {
      throw NetError("--host-rate-kbit, --host-burst-kb must be >= 0 and --host-loss in [0, 1)");
    }
  }
  if (geteuid() != 0) {
    throw NetError(
        "--hosts needs root: it creates network namespaces, veths and a bridge (run as root, or "
        "leave out --hosts)");
  }
  if (domain < 0 || domain > kMaxDomain) {
    throw NetError("--hosts: domain " + std::to_string(domain) + " is outside 0.." +
                   std::to_string(kMaxDomain) + " (domain D uses the subnet 10.77.2D.0/23)");
  }
  if (hosts.empty() || hosts.size() > kMaxHosts) {
    throw NetError("--hosts: " + std::to_string(hosts.size()) + " hosts (1.." +
                   std::to_string(kMaxHosts) + " fit one /23)");
  }
  // The owner file, made exclusively, is the domain's lock: a second launcher on the same
  // domain stops here and never touches the first one's network.
  fs::create_directories(kOwnerDir);
  const int fd = open(owner_file(domain).c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    const pid_t owner = live_owner(domain);
    throw NetError("--hosts: domain " + std::to_string(domain) + "'s network is taken (" +
                   owner_file(domain) + ": " +
                   (err != EEXIST ? std::string(std::strerror(err)) + ")"
                    : owner > 0
                        ? "the run of skein PID " + std::to_string(owner) +
                              " uses it); choose another --domain"
                        : "left by a launcher that was killed); `skein net clean --domain " +
                              std::to_string(domain) + "` removes it"));
  }
  const std::string pid = std::to_string(getpid()) + "\n";
  const bool written = write(fd, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size());
  close(fd);
  made_owner_ = true;
  const std::vector<std::string> there = net_leftovers(domain);
  if (!written || !there.empty()) {
    std::error_code ec;
    fs::remove(owner_file(domain), ec);
    made_owner_ = false;
    throw NetError(!written ? "cannot write " + owner_file(domain)
                            : "--hosts: domain " + std::to_string(domain) +
                                  "'s network exists already (" + there.front() +
                                  (there.size() > 1 ? ", ..." : "") +
                                  "): left by a launcher that was killed; `skein net clean "
                                  "--domain " +
                                  std::to_string(domain) + "` removes it");
  }
  try {
    const std::string br = bridge_name(domain);
    // One ip for the machine's side: the namespaces, the bridge (no address: nothing of the
    // machine's own namespace reaches the test subnet; no multicast snooping, so that DDS's
    // discovery multicast reaches every host without an IGMP querier), the veths.
    std::string root = "link add " + br + " type bridge mcast_snooping 0\nlink set " + br + " up\n";
    for (std::size_t i = 0; i < hosts.size(); ++i) {
      const std::string ns = netns_name(domain, hosts[i]);
      const std::string veth = "skd" + std::to_string(domain) + "h" + std::to_string(i + 1);
      root += "netns add " + ns + "\n";
      root += "link add " + veth + " type veth peer name eth0 netns " + ns + "\n";
      root += "link set " + veth + " master " + br + " up\n";
    }
    run_ip({"-batch", "-"}, root);
    for (std::size_t i = 0; i < hosts.size(); ++i) {
      const std::string& h = hosts[i];
      const KernelLink& link = links_[i];
      run_ip({"-n", netns_name(domain, h), "-batch", "-"},
             "addr add " + address(h) + "/23 dev eth0\nlink set eth0 up\nlink set lo up\n" +
                 "route add default dev eth0\n");
      if (link.rate_kbit > 0.0) {
        const double burst_kb =
            link.burst_kb > 0.0 ? link.burst_kb : std::max(4.0, link.rate_kbit / 8.0 * 0.01);
        char rate[32];
        char burst[32];
        std::snprintf(rate, sizeof rate, "%.0fbit", link.rate_kbit * 1000.0);
        std::snprintf(burst, sizeof burst, "%.0f", burst_kb * 1024.0);
        // latency: how long a datagram may wait for tokens before tbf drops it.
        run_tool({"tc", "-n", netns_name(domain, h), "qdisc", "add", "dev", "eth0", "root", "tbf",
                  "rate", rate, "burst", burst, "latency", "100ms"});
      }
      if (link.loss > 0.0) {
        char p[32];
        std::snprintf(p, sizeof p, "%.6f", link.loss);
        // A rule that only counts what arrives, then the one that drops: their counters give
        // the delivery ratio (counters()).
        run_tool({"ip", "netns", "exec", netns_name(domain, h), "iptables", "-w", "-A", "INPUT",
                  "-i", "eth0"});
        run_tool({"ip", "netns", "exec", netns_name(domain, h), "iptables", "-w", "-A", "INPUT",
                  "-i", "eth0", "-m", "statistic", "--mode", "random", "--probability", p, "-j",
                  "DROP"});
      }
    }
  } catch (...) {
    remove_all();
    throw;
  }
}

NetHosts::~NetHosts() { remove_all(); }

void NetHosts::remove_all() noexcept {
  if (home_ns_fd_ >= 0) {
    (void)setns(home_ns_fd_, CLONE_NEWNET);
    close(home_ns_fd_);
    home_ns_fd_ = -1;
  }
  if (!made_owner_) {
    return;
  }
  try {
    (void)remove_domain(domain_);  // everything of domain D is ours: there was none before
  } catch (const std::exception& e) {
    std::fprintf(stderr,
                 "skein run: removing the hosts of domain %d: %s (`skein net clean` "
                 "removes what is left)\n",
                 domain_, e.what());
  }
  made_owner_ = false;
}

std::vector<HostCounters> NetHosts::counters() const {
  std::vector<HostCounters> out;
  for (std::size_t i = 0; i < hosts_.size(); ++i) {
    const KernelLink& link = links_[i];
    if (!link.any()) {
      continue;
    }
    HostCounters c;
    c.host = hosts_[i];
    const std::string ns = netns_name(domain_, hosts_[i]);
    if (link.loss > 0.0) {
      // iptables-save -c: "[packets:bytes] -A INPUT -i eth0" (the counting rule), then the
      // same with "-m statistic ... -j DROP".
      const std::string saved =
          run_tool({"ip", "netns", "exec", ns, "iptables-save", "-c", "-t", "filter"});
      static const std::regex rule(R"(^\[(\d+):\d+\] -A INPUT -i eth0( .*)?$)");
      std::istringstream lines(saved);
      for (std::string line; std::getline(lines, line);) {
        std::smatch m;
        if (!std::regex_match(line, m, rule)) {
          continue;
        }
        const std::uint64_t n = std::stoull(m[1].str());
        if (m[2].str().find("statistic") != std::string::npos) {
          c.loss_dropped = n;
        } else if (m[2].str().empty()) {
          c.received = n;
        }
      }
    }
    if (link.rate_kbit > 0.0) {
      // tc -s: " Sent B bytes P pkt (dropped D, overlimits ...".
      const std::string shown = run_tool({"tc", "-s", "-n", ns, "qdisc", "show", "dev", "eth0"});
      static const std::regex sent(R"(Sent \d+ bytes (\d+) pkt \(dropped (\d+))");
      std::smatch m;
      if (std::regex_search(shown, m, sent)) {
        c.tbf_sent = std::stoull(m[1].str());
        c.tbf_dropped = std::stoull(m[2].str());
      }
    }
    out.push_back(c);
  }
  return out;
}

std::string NetHosts::netns_path(const std::string& host) const {
  return std::string(kNetnsDir) + "/" + netns_name(domain_, host);
}

std::string NetHosts::address(const std::string& host) const {
  const auto it = std::find(hosts_.begin(), hosts_.end(), host);
  if (it == hosts_.end()) {
    throw NetError("no host named " + host);
  }
  const std::size_t n = static_cast<std::size_t>(it - hosts_.begin()) + 2;  // .1 is unused
  return "10.77." + std::to_string(2 * domain_ + static_cast<int>(n / 256)) + "." +
         std::to_string(n % 256);
}

void NetHosts::enter(const std::string& host) {
  const int fd = open(netns_path(host).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw NetError("cannot open " + netns_path(host) + ": " + std::strerror(errno));
  }
  if (home_ns_fd_ < 0) {
    home_ns_fd_ = open("/proc/thread-self/ns/net", O_RDONLY | O_CLOEXEC);
  }
  const int rc = setns(fd, CLONE_NEWNET);
  const int err = errno;
  close(fd);
  if (rc != 0) {
    throw NetError("cannot enter " + netns_path(host) + ": " + std::strerror(err));
  }
}

KernelLink kernel_link_of(const scenario::NetworkConfig& n) {
  if (!n.enabled) {
    throw NetError("--link-layer kernel: the scenario has no link model (network: or --link)");
  }
  const scenario::Link& d = n.defaults;
  std::vector<std::string> cannot;
  const auto check = [&cannot](bool bad, const char* what) {
    if (bad) {
      cannot.emplace_back(what);
    }
  };
  for (const scenario::Link& l : n.streams) {
    check(l.delay_s > 0.0 || l.jitter_s > 0.0, "delay_s/jitter_s (the kernel has no netem)");
    check(l.ge_p > 0.0, "ge_* bursts");
    check(l.duplicate > 0.0 || l.reorder > 0.0, "duplicate/reorder");
    check(l.range_loss(), "range_* loss (the kernel does not know where the agents are)");
    check(l.loss != d.loss, "a stream's own loss (the kernel does not know the streams)");
  }
  check(!n.pairs.empty(), "pairs (per-pair links)");
  if (!cannot.empty()) {
    std::sort(cannot.begin(), cannot.end());
    cannot.erase(std::unique(cannot.begin(), cannot.end()), cannot.end());
    std::string what;
    for (const std::string& c : cannot) {
      what += (what.empty() ? "" : ", ") + c;
    }
    throw NetError(
        "--link-layer kernel drops datagrams at random (iptables' statistic match) and "
        "can do nothing else; this link also has: " +
        what);
  }
  KernelLink k;
  k.loss = d.loss;
  return k;
}

std::vector<std::string> net_leftovers(std::optional<int> domain) {
  std::vector<std::string> out;
  for (const std::string& ns : names_in(kNetnsDir)) {
    const int d = domain_of(ns, netns_re());
    if (d >= 0 && (!domain || d == *domain)) {
      out.push_back("namespace " + ns);
    }
  }
  for (const std::string& link : names_in("/sys/class/net")) {
    const int d = domain_of(link, link_re());
    if (d >= 0 && (!domain || d == *domain)) {
      out.push_back("link " + link);
    }
  }
  return out;
}

int net_clean(std::optional<int> domain) {
  if (geteuid() != 0) {
    throw NetError("skein net clean needs root (it removes network namespaces and links)");
  }
  std::set<int> domains;
  for (const std::string& ns : names_in(kNetnsDir)) {
    domains.insert(domain_of(ns, netns_re()));
  }
  for (const std::string& link : names_in("/sys/class/net")) {
    domains.insert(domain_of(link, link_re()));
  }
  for (const std::string& f : names_in(kOwnerDir)) {
    if (f.rfind("net-d", 0) == 0) {
      try {
        domains.insert(std::stoi(f.substr(5)));
      } catch (const std::exception&) {
      }
    }
  }
  domains.erase(-1);
  int removed = 0;
  for (int d : domains) {
    if (domain && d != *domain) {
      continue;
    }
    if (const pid_t owner = live_owner(d); owner > 0) {
      std::printf("domain %d: in use by the run of skein PID %d; left alone\n", d, owner);
      continue;
    }
    for (const std::string& what : remove_domain(d)) {
      std::printf("domain %d: removed %s\n", d, what.c_str());
      ++removed;
    }
  }
  if (removed == 0) {
    std::printf("nothing of Skein's network to remove\n");
  }
  return removed;
}

}  // namespace skein::launcher
