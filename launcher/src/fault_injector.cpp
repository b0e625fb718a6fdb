#include "skein/launcher/fault_injector.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace skein::launcher {
namespace {

std::string process_of(const scenario::Fault& f) {
  return f.agent != 0 ? "agent " + std::to_string(f.agent) : f.target;
}

}  // namespace

FaultInjector::Watcher::Watcher(const app::CommonOptions& common, const app::LoadedScenario& ls)
    : part(app::make_participant(common, ls, "launcher", 0)),
      states_r(part.make_reader<msg::AgentState>(
          {.max_instances = ls.s.agents.size() + app::kUnknownInstanceHeadroom})),
      events_r(part.make_reader<msg::Event>({})) {}

FaultInjector::FaultInjector(const app::CommonOptions& common, const app::LoadedScenario& ls)
    : ls_(ls),
      common_(common),
      watcher_(std::in_place, common, ls),
      stuck_setup_(app::StuckDiscovery::setup_of(common, ls.s, watcher_->part.secure())),
      stuck_(stuck_setup_, "watcher", 0) {
  for (const scenario::Fault& f : ls.s.faults.plan) {
    if (f.action == scenario::FaultAction::kRestart && f.target == "radar") {
      throw std::invalid_argument("fault " + f.text +
                                  ": restarting the radar is not implemented yet (killing it is)");
    }
    if (f.action == scenario::FaultAction::kRestart && f.agent != 0 &&
        common.mode != app::TimeMode::kLockstep) {
      throw std::invalid_argument("fault " + f.text +
                                  ": a restarted agent rejoins in lockstep only (--mode lockstep)");
    }
    faults_.push_back(Planned{.fault = f, .process = process_of(f)});
  }
}

void FaultInjector::restartable(const std::string& process, std::vector<std::string> argv) {
  restart_argv_[process] = std::move(argv);
}

void FaultInjector::rebuild_if_stuck() {
  const int n = static_cast<int>(ls_.s.agents.size());
  if (tick_ > 0 || !app::StuckDiscovery::may_rebuild(stuck_setup_)) {
    return;
  }
  const std::string progress =
      std::to_string(watcher_->states_r.matched()) + " of " + std::to_string(n) + " agents";
  if (!stuck_.stuck(progress, watcher_->states_r.matched() >= n)) {
    return;
  }
  std::fprintf(stderr, "skein run: the watcher: %s\n", stuck_.why().c_str());
  watcher_.reset();
  watcher_.emplace(common_, ls_);
  ++rebuilds_;
  stuck_ = app::StuckDiscovery(stuck_setup_, "watcher", rebuilds_);
}

void FaultInjector::pump() {
  rebuild_if_stuck();
  states_.clear();
  watcher_->states_r.drain(states_);
  for (const auto& s : states_) {
    if (s.msg.scenario_hash() == ls_.hash && !s.msg.last_sample()) {
      tick_ = std::max<std::uint64_t>(tick_, s.msg.tick());
      written_.insert(s.msg.agent_id());
      if (s.msg.tick() >= 1) {
        flown_.insert(s.msg.agent_id());
      }
      // A restarted agent is back once it writes a state that is no rejoin request, of a tick
      // after its restart (its predecessor died before): the rejoin tick. Its agent_rejoined
      // event is no sign: it is written once, at once, and this reader may not have matched
      // the new process's event writer yet.
      for (Planned& p : faults_) {
        if (p.fired && p.fault.action == scenario::FaultAction::kRestart && p.fault.agent != 0 &&
            p.fault.agent == s.msg.agent_id() && !s.msg.rejoin_request() &&
            s.msg.tick() > p.fired_tick && !p.rejoined_tick) {
          p.rejoined_tick = s.msg.tick();
        }
      }
    }
  }
  events_.clear();
  watcher_->events_r.drain(events_);
  const std::int64_t now = app::realtime_ns();
  for (const auto& e : events_) {
    const std::optional<membership::FaultEvent> type =
        membership::parse_fault_event(e.msg.type().to_string());
    if (!type) {
      continue;
    }
    const std::string by = e.msg.source().to_string();
    for (Planned& p : faults_) {
      const bool about_it = *type == membership::FaultEvent::kAgentLost
                                ? p.fault.agent != 0 && e.msg.agent_id() == p.fault.agent
                                : p.fault.target == "radar";
      const bool again = std::any_of(p.detections.begin(), p.detections.end(),
                                     [&](const Detection& x) { return x.by == by; });
      if (p.fired && about_it && !again) {
        p.detections.push_back(
            Detection{by, e.msg.tick(), static_cast<double>(now - p.fired_ns) / 1e6});
      }
    }
  }
}

void FaultInjector::poll(ProcessGroup& pg) {
  pump();
  const double t = static_cast<double>(tick_) * ls_.s.dt;
  const std::int64_t now = app::realtime_ns();
  const bool started = past_start();
  for (Planned& p : faults_) {
    // Not before every agent has flown its first tick, and so is past its start: a fault at 0 s
    // fired before then struck a swarm still discovering itself (whose agents then waited for
    // the killed agent until their startup timeout), or agents still waiting for their tick 0
    // to be acknowledged, which a killed reader does not do before its participant's lease.
    // A kill at the start is the exception: once every agent's first state (of tick 0) is heard,
    // before anyone steps on. Not at the victim's own first write: an agent still discovering
    // its peers then waited for the dead one's writer until its startup timeout (2 of 6 runs of
    // kill:3@start so). An agent it killed never flies its first tick: the other faults do not
    // wait for it.
    const bool due = p.fault.at_start ? written_.size() >= ls_.s.agents.size()
                                      : started && t + 1e-9 >= p.fault.at_s;
    if (!p.fired && due) {
      const int sig = p.fault.action == scenario::FaultAction::kStop ? SIGSTOP : SIGKILL;
      p.pid = pg.signal(p.process, sig);
      p.fired = true;
      p.fired_tick = tick_;
      p.fired_ns = app::realtime_ns();
      const bool restart = p.fault.action == scenario::FaultAction::kRestart;
      std::printf("FAULT %s: %s (pid %d) at tick %llu (t=%.2f s)%s\n", p.fault.text.c_str(),
                  sig == SIGSTOP ? "SIGSTOP" : "SIGKILL", static_cast<int>(p.pid),
                  static_cast<unsigned long long>(tick_), t,
                  p.pid >= 0 ? ""
                  : restart  ? ": not running (already killed)"
                             : ": not running");
      std::fflush(stdout);
    }
    if (p.fired && !p.resumed && p.fault.action == scenario::FaultAction::kRestart) {
      const Child* old = pg.find(p.process);
      if (old == nullptr || !old->running) {  // reaped: its files are closed
        const auto argv = restart_argv_.find(p.process);
        if (argv == restart_argv_.end()) {
          throw std::logic_error("fault " + p.fault.text + ": no way to restart " + p.process);
        }
        p.new_pid = pg.spawn(restarted_name(p.process), argv->second);
        p.resumed = true;
        std::printf("FAULT %s: started again (pid %d), at tick %llu\n", p.fault.text.c_str(),
                    static_cast<int>(p.new_pid), static_cast<unsigned long long>(tick_));
        std::fflush(stdout);
      }
    }
    // The stop's length is wall-clock time: a lockstep swarm waiting for the stopped agent does
    // not advance simulated time until it declares the agent lost.
    if (p.fired && !p.resumed && p.fault.action == scenario::FaultAction::kStop &&
        now - p.fired_ns >= static_cast<std::int64_t>(p.fault.duration_s * 1e9)) {
      pg.signal(p.process, SIGCONT);
      p.resumed = true;
      std::printf("FAULT %s: SIGCONT (pid %d) after %.2f s, at tick %llu\n", p.fault.text.c_str(),
                  static_cast<int>(p.pid), static_cast<double>(now - p.fired_ns) / 1e9,
                  static_cast<unsigned long long>(tick_));
      std::fflush(stdout);
    }
  }
}

bool FaultInjector::past_start() const {
  const auto killed = [&](guidance::AgentId id) {
    return std::any_of(faults_.begin(), faults_.end(), [&](const Planned& p) {
      return p.fired && p.fault.action == scenario::FaultAction::kKill && p.fault.agent == id;
    });
  };
  return std::all_of(ls_.s.agents.begin(), ls_.s.agents.end(), [&](const guidance::AgentSpec& a) {
    return flown_.count(a.id) > 0 || killed(a.id);
  });
}

bool FaultInjector::affected(const std::string& child) const {
  return std::any_of(faults_.begin(), faults_.end(),
                     [&](const Planned& p) { return p.fired && p.process == child; });
}

nlohmann::json FaultInjector::report() const {
  nlohmann::json out = nlohmann::json::array();
  for (const Planned& p : faults_) {
    nlohmann::json d = nlohmann::json::array();
    for (const Detection& x : p.detections) {
      d.push_back({{"by", x.by}, {"tick", x.tick}, {"latency_ms", x.latency_ms}});
    }
    nlohmann::json f = {{"fault", p.fault.text},
                        {"process", p.process},
                        {"fired", p.fired},
                        {"fired_tick", p.fired_tick},
                        {"fired_t_s", static_cast<double>(p.fired_tick) * ls_.s.dt},
                        {"pid", p.pid},
                        {"restarted_pid", p.new_pid},
                        {"lease_s", ls_.s.faults.lease_s},
                        {"detections", d}};
    if (p.fault.action == scenario::FaultAction::kRestart && p.fault.agent != 0) {
      f["rejoined_t_s"] = p.rejoined_tick
                              ? nlohmann::json(static_cast<double>(*p.rejoined_tick) * ls_.s.dt)
                              : nlohmann::json(nullptr);
    }
    out.push_back(std::move(f));
  }
  return out;
}

void FaultInjector::print_report() const {
  for (const Planned& p : faults_) {
    if (p.fault.action == scenario::FaultAction::kRestart) {
      char rejoined[96];
      if (p.rejoined_tick) {
        std::snprintf(rejoined, sizeof rejoined,
                      "started again with --rejoin; rejoined at t=%.2f s",
                      static_cast<double>(*p.rejoined_tick) * ls_.s.dt);
      } else {
        std::snprintf(rejoined, sizeof rejoined,
                      "started again with --rejoin, but it never rejoined");
      }
      std::printf("fault %-22s fired at t=%.2f s; %s\n", p.fault.text.c_str(),
                  static_cast<double>(p.fired_tick) * ls_.s.dt,
                  p.new_pid < 0        ? "not started again"
                  : p.fault.agent != 0 ? rejoined
                                       : "started again with --resume (see the run folder's "
                                         "missing ticks)");
      continue;
    }
    if (p.fault.agent == 0 && p.fault.target == "supervisor") {
      std::printf("fault %-22s fired at t=%.2f s (the agents do not watch the supervisor)\n",
                  p.fault.text.c_str(), static_cast<double>(p.fired_tick) * ls_.s.dt);
      continue;
    }
    double worst = 0.0;
    for (const Detection& x : p.detections) {
      worst = std::max(worst, x.latency_ms);
    }
    std::printf(
        "fault %-22s fired at t=%.2f s; reported lost by %zu processes, the last after "
        "%.0f ms (lease %.0f ms)\n",
        p.fault.text.c_str(), static_cast<double>(p.fired_tick) * ls_.s.dt, p.detections.size(),
        worst, ls_.s.faults.lease_s * 1e3);
  }
}

}  // namespace skein::launcher
