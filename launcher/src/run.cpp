#include "skein/launcher/run.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <thread>

#include "skein/launcher/processes.hpp"

namespace skein::launcher {
namespace {

struct Planned {
  std::string name;
  std::vector<std::string> argv;
};

}  // namespace

int run_swarm(const RunOptions& o) {
  const app::LoadedScenario ls = app::load(o.common);  // bad input: throws before anything starts
  if (!o.force && std::filesystem::exists(o.out) && !std::filesystem::is_empty(o.out)) {
    std::fprintf(stderr, "error: %s exists and is not empty (pass --force to replace it)\n",
                 o.out.c_str());
    return 2;
  }
  const std::string exe =
      o.self_exe.empty() ? std::filesystem::read_symlink("/proc/self/exe").string() : o.self_exe;
  std::vector<std::string> common{"--scenario", o.common.scenario_path, "--domain",
                                  std::to_string(o.common.domain_id)};
  if (o.common.loopback) {
    common.emplace_back("--loopback");
  }
  common.insert(common.end(), {"--startup-timeout", std::to_string(o.common.startup_timeout_s),
                               "--stall-timeout", std::to_string(o.common.stall_timeout_s)});
  for (const std::string& s : o.common.sets) {
    common.emplace_back("--set");
    common.push_back(s);
  }
  auto with = [&](std::vector<std::string> head) {
    head.insert(head.begin(), exe);
    head.insert(head.end(), common.begin(), common.end());
    return head;
  };
  Planned sup{"supervisor", with({"supervisor", "--out", o.out})};
  if (o.force) {
    sup.argv.emplace_back("--force");
  }
  if (!o.plots) {
    sup.argv.emplace_back("--no-plots");
  }
  std::vector<Planned> plan{sup, Planned{"radar", with({"radar"})}};
  for (const guidance::AgentSpec& a : ls.s.agents) {
    plan.push_back(
        Planned{"agent " + std::to_string(a.id), with({"agent", "--id", std::to_string(a.id)})});
  }
  if (o.start_order == "agents-first") {
    std::rotate(plan.begin(), plan.begin() + 2, plan.end());
  } else if (o.start_order == "reverse") {
    std::reverse(plan.begin(), plan.end());
  } else if (o.start_order == "random") {
    std::mt19937 rng(std::random_device{}());
    std::shuffle(plan.begin(), plan.end(), rng);
  } else if (o.start_order != "default") {
    std::fprintf(stderr, "error: --start-order %s: one of default, agents-first, reverse, random\n",
                 o.start_order.c_str());
    return 2;
  }

  const std::set<std::string> shm_before = shm_files();
  int rc = 0;
  {
    ProcessGroup pg;
    std::printf("skein run: %s (hash %s), %zu agents, lockstep, domain %d\n", ls.s.name.c_str(),
                ls.hash_text.c_str(), ls.s.agents.size(), o.common.domain_id);
    std::fflush(stdout);
    for (const Planned& p : plan) {
      pg.spawn(p.name, p.argv);
      if (o.start_gap_ms > 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(o.start_gap_ms));
      }
    }
    bool interrupted = false;
    while (!pg.all_done()) {
      const std::string ended = pg.wait_any(std::chrono::seconds(1), &interrupted);
      if (interrupted) {
        std::fprintf(stderr, "skein run: interrupted: stopping every process\n");
        pg.stop_all(std::chrono::seconds(3));
        rc = 130;
        break;
      }
      if (ended.empty()) {
        continue;
      }
      const Child* c = pg.find(ended);
      const int code = ProcessGroup::exit_code(*c);
      if (ended == "supervisor") {
        rc = code;
        if (code != 0 && code != 3) {
          std::fprintf(stderr, "skein run: the supervisor failed (exit %d): stopping the swarm\n",
                       code);
          pg.stop_all(std::chrono::seconds(3));
        }
      } else if (code != 0) {
        std::fprintf(stderr, "skein run: %s failed (exit %d): stopping the swarm\n", ended.c_str(),
                     code);
        pg.stop_all(std::chrono::seconds(3));
        rc = 1;
      }
    }
  }
  const int removed = remove_stale_shm(shm_before);
  if (removed > 0) {
    std::printf("skein run: removed %d stale shared-memory files of this run's processes\n",
                removed);
  }
  return rc;
}

}  // namespace skein::launcher
