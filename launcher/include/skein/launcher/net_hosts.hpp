// Hosts of their own for a run's processes (`skein run --hosts`, docs/network.md#hosts): one
// network namespace per host, each joined to one bridge by a veth pair, in the test subnet
// 10.77.0.0/16 (domain D: 10.77.2D.0/23). Nothing of it is reachable from the machine's own
// namespace: the bridge has no address. Needs root (CAP_NET_ADMIN) and iproute2's `ip`.
//
// Everything is named after the DDS domain, so that two runs on two domains never meet and
// `skein net clean` removes only what Skein made:
//   namespaces  skein-dD-HOST     (HOST: supervisor, radar, agent-3, agents, launcher)
//   bridge      skdDbr
//   veths       skdDhI            (I: the host's index; the namespace's end is eth0)
//   owner file  /run/skein/net-dD (the launcher's PID, while the run lives)
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "skein/scenario/network.hpp"

namespace skein::launcher {

// What a network command could not do, with the command and what it printed.
struct NetError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Where the processes of a run go: one host each, or one per role (the agents share one).
enum class HostLayout { kPerProcess, kPerRole };
std::optional<HostLayout> parse_host_layout(const std::string& text);

// The host of a process named as the launcher names them ("supervisor", "radar", "agent 3",
// "agent 3 (restarted)", "launcher").
std::string host_of(const std::string& process, HostLayout layout);

// Impairments below the application, on every host's eth0 (docs/network.md#three-layers):
// a token bucket (tc's tbf) on what it sends, and random loss of what it receives (iptables'
// statistic match; the kernel's draws, not seeded). Both live inside the namespace and go
// with it. 0: none.
struct KernelLink {
  double rate_kbit = 0.0;  // tbf rate per host [kbit/s]
  double burst_kb = 0.0;   // tbf bucket [KiB]; 0: 10 ms at the rate, at least 4 KiB
  double loss = 0.0;       // probability that a datagram a host receives is dropped, [0, 1)
  bool any() const { return rate_kbit > 0.0 || loss > 0.0; }
};

// What the kernel did on one impaired host, read from its counters before it is removed: the
// datagrams that reached its INPUT chain on eth0 and those --host-loss (or --link-layer kernel)
// dropped there; what its tbf sent and dropped. Zero where that impairment is off.
struct HostCounters {
  std::string host;
  std::uint64_t received = 0;
  std::uint64_t loss_dropped = 0;
  std::uint64_t tbf_sent = 0;
  std::uint64_t tbf_dropped = 0;
};

class NetHosts {
 public:
  // Creates the bridge and a namespace per host (in this order: hosts[i] is index i + 1, at
  // 10.77.2D.(i + 2)). Throws NetError (what is made so far is removed again) when not root,
  // when `ip` fails, or when domain D's network is there already (a live run, or one a killed
  // launcher left: `skein net clean`).
  // links[i] (when given) impairs host i; else every host has `link`.
  NetHosts(int domain, const std::vector<std::string>& hosts, const KernelLink& link = {},
           const std::vector<KernelLink>& links = {});
  ~NetHosts();  // leaves any namespace it entered, removes every namespace, veth and the bridge
  NetHosts(const NetHosts&) = delete;
  NetHosts& operator=(const NetHosts&) = delete;

  // /run/netns/skein-dD-HOST: where a process of that host is started (ProcessGroup::spawn).
  std::string netns_path(const std::string& host) const;
  // The calling thread joins that host's namespace (the launcher's own participant); the
  // destructor returns it to the namespace it came from.
  void enter(const std::string& host);
  // The address of a host (10.77.2D.(i + 2)).
  std::string address(const std::string& host) const;
  const std::vector<std::string>& hosts() const { return hosts_; }
  // The counters of every impaired host (iptables-save -c, tc -s), while the hosts live.
  // Throws NetError when a tool fails.
  std::vector<HostCounters> counters() const;

 private:
  void remove_all() noexcept;
  int domain_;
  std::vector<std::string> hosts_;
  std::vector<KernelLink> links_;  // the impairment of each host (hosts_[i]: links_[i])
  bool made_owner_ = false;        // the owner file is ours: so is every name of domain D
  int home_ns_fd_ = -1;            // the namespace enter() left
};

// --link-layer kernel: the scenario's link as a KernelLink, or an error naming what the kernel
// here cannot do (it has no netem: no delay, jitter, bursts, duplicates or reordering; no range
// or per-pair loss). Only loss, the same on every stream.
KernelLink kernel_link_of(const scenario::NetworkConfig& n);

// The namespace, bridge and veth names of domain D (above).
std::string netns_name(int domain, const std::string& host);
std::string bridge_name(int domain);

// `skein net clean [--domain D]`: removes the namespaces, bridges and veths Skein made whose run
// no longer lives (its owner file names no live process), for every domain or one. Prints what
// it removed; returns the number of things removed, or throws NetError.
int net_clean(std::optional<int> domain);

// What of Skein's network is there now, for domain D or any: namespaces and links by name
// (a test's check that nothing was left).
std::vector<std::string> net_leftovers(std::optional<int> domain);

}  // namespace skein::launcher
