#include "skein/launcher/raw_bench.hpp"

#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

#include "scratch_dir.hpp"

#include "skein/app/exit_codes.hpp"
#include "skein/app/role.hpp"
#include "skein/launcher/processes.hpp"
#include "skein/sim/output_paths.hpp"
#include "skein/sim/summary.hpp"
#include "skein/transport/receive_gate.hpp"

namespace skein::launcher {
namespace {

using Clock = std::chrono::steady_clock;

double self_cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
}

app::CommonOptions raw_common(const RawPeerOptions& o) {
  app::CommonOptions c;
  c.domain_id = o.domain_id;
  c.loopback = true;
  c.mode = o.rate_hz > 0.0 ? app::TimeMode::kRealtime : app::TimeMode::kLockstep;
  return c;
}

// Waits until ready() or timeout_s; false on timeout.
template <class Ready>
bool wait_for(double timeout_s, Ready ready) {
  const Clock::time_point until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(timeout_s));
  while (!ready()) {
    if (Clock::now() > until) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// An agent's state as Skein's agents fill it: a state age per peer and a count per reject reason.
msg::AgentState raw_state(const RawPeerOptions& o) {
  msg::AgentState m;
  m.version(msg::AGENT_STATE_VERSION);
  m.agent_id(static_cast<std::uint32_t>(o.id));
  m.state_age_us(std::vector<std::uint32_t>(static_cast<std::size_t>(o.agents)));
  m.gate_rejects(std::vector<std::uint64_t>(transport::kRejectReasonCount));
  return m;
}

int raw_agent(const RawPeerOptions& o) {
  const auto n = static_cast<std::size_t>(o.agents);
  transport::Participant part =
      app::make_participant(raw_common(o), "agent", static_cast<std::uint32_t>(o.id));
  auto wake = std::make_shared<transport::WakeSignal>();
  auto w = part.make_writer<msg::AgentState>(
      {.max_instances = 1, .heartbeat_period_s = app::per_tick_heartbeat_s(raw_common(o), n)});
  auto states = part.make_reader<msg::AgentState>(
      {.max_instances = n + app::kUnknownInstanceHeadroom, .wake = wake});
  auto frames = part.make_reader<msg::RadarTrack>({.wake = wake});
  // Every agent's reader, the relay's and the sink's; every agent's writer; the relay's.
  if (!wait_for(o.timeout_s, [&] {
        return w.matched() >= o.agents + 2 && states.matched() >= o.agents && frames.matched() >= 1;
      })) {
    std::fprintf(stderr,
                 "raw agent %d: after %.0f s, %d of %d state readers, %d of %d state writers, %d "
                 "frame writers\n",
                 o.id, o.timeout_s, w.matched(), o.agents + 2, states.matched(), o.agents,
                 frames.matched());
    return app::kExitInternal;
  }
  msg::AgentState m = raw_state(o);
  std::vector<std::optional<std::uint64_t>> newest(n + 1);
  std::optional<std::uint64_t> my_frame;
  std::vector<transport::Sample<msg::AgentState>> got;
  std::vector<transport::Sample<msg::RadarTrack>> got_frames;
  std::vector<double> ages_ms;
  const auto drain = [&](bool ages) {
    got.clear();
    states.drain(got);
    const std::int64_t now = app::realtime_ns();
    for (const auto& s : got) {
      const std::uint32_t id = s.msg.agent_id();
      if (id >= 1 && id <= n) {
        newest[id] = std::max(newest[id].value_or(0), s.msg.tick());
        if (ages && static_cast<int>(id) != o.id) {
          ages_ms.push_back(static_cast<double>(now - s.msg.publish_time_ns()) / 1e6);
        }
      }
    }
    got_frames.clear();
    frames.drain(got_frames);
    for (const auto& f : got_frames) {
      for (const msg::AgentTracksMsg& a : f.msg.agents()) {
        if (static_cast<int>(a.agent_id()) == o.id) {
          my_frame = std::max(my_frame.value_or(0), f.msg.tick());
        }
      }
    }
  };
  double cpu0 = 0.0;
  Clock::time_point t0;
  const double period_s = o.rate_hz > 0.0 ? 1.0 / o.rate_hz : 0.0;
  for (int k = 0; k <= o.ticks; ++k) {
    const auto tick = static_cast<std::uint64_t>(k);
    if (k == 1) {  // after the tick-0 barrier: the steady state
      cpu0 = self_cpu_s();
      t0 = Clock::now();
    }
    if (period_s > 0.0 && k > 0) {
      std::this_thread::sleep_until(
          t0 + std::chrono::duration_cast<Clock::duration>(
                   std::chrono::duration<double>(period_s * static_cast<double>(k - 1))));
      drain(true);
    }
    m.tick(tick);
    m.publish_time_ns(app::realtime_ns());
    if (!app::write_reliably(w, m, o.timeout_s)) {
      return app::kExitInternal;
    }
    if (period_s > 0.0 && k > 0) {
      continue;  // real time: no waiting for anyone
    }
    const Clock::time_point waited = Clock::now();
    for (;;) {
      const std::uint64_t gen = wake->generation();
      drain(false);
      // As Skein's agents do: sleep until as many samples came as are missing.
      const auto missing = static_cast<std::uint64_t>(
          std::count_if(newest.begin() + 1, newest.end(),
                        [tick](const auto& t) { return !t || *t < tick; }) +
          (my_frame && *my_frame >= tick ? 0 : 1));
      if (missing == 0) {
        break;
      }
      if (std::chrono::duration<double>(Clock::now() - waited).count() > o.timeout_s) {
        std::fprintf(stderr, "raw agent %d: tick %d waited %.0f s\n", o.id, k, o.timeout_s);
        return app::kExitInternal;
      }
      wake->wait_for_change(gen, std::chrono::milliseconds(20), missing);
    }
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = self_cpu_s() - cpu0;
  std::sort(ages_ms.begin(), ages_ms.end());
  const double p99 =
      ages_ms.empty() ? -1.0 : ages_ms[std::min(ages_ms.size() - 1, ages_ms.size() * 99 / 100)];
  const nlohmann::json j = {{"ticks_per_s", wall > 0 ? o.ticks / wall : -1.0},
                            {"cpu_us_per_tick", 1e6 * cpu / o.ticks},
                            {"state_age_ms_p99", p99}};
  const std::filesystem::path file =
      std::filesystem::path(o.out_dir) / (std::to_string(o.id) + ".json");
  sim::write_file_atomically(file, j.dump() + "\n");
  // Linger until every reader has the last state.
  w.wait_for_acknowledgments(std::chrono::seconds(5));
  return app::kExitOk;
}

// The relay in the radar's place: a frame of tick k (one track per agent, in frames of at most
// RADAR_TRACK_MAX_AGENTS agents) once it has every agent's state of k.
int raw_radar(const RawPeerOptions& o) {
  const auto n = static_cast<std::size_t>(o.agents);
  transport::Participant part = app::make_participant(raw_common(o), "radar", 0);
  auto wake = std::make_shared<transport::WakeSignal>();
  auto w = part.make_writer<msg::RadarTrack>(
      {.heartbeat_period_s = app::per_tick_heartbeat_s(raw_common(o), n)});
  auto states = part.make_reader<msg::AgentState>(
      {.max_instances = n + app::kUnknownInstanceHeadroom, .wake = wake});
  std::map<std::uint64_t, std::size_t> count;  // per tick: agents heard
  std::vector<transport::Sample<msg::AgentState>> got;
  for (;;) {
    const std::uint64_t gen = wake->generation();
    got.clear();
    states.drain(got);
    for (const auto& s : got) {
      ++count[s.msg.tick()];
    }
    while (!count.empty() && count.begin()->second >= n) {
      const std::uint64_t tick = count.begin()->first;
      count.erase(count.begin());
      for (std::size_t first = 1; first <= n; first += msg::RADAR_TRACK_MAX_AGENTS) {
        msg::RadarTrack f;
        f.version(msg::RADAR_TRACK_VERSION);
        f.tick(tick);
        f.publish_time_ns(app::realtime_ns());
        f.gate_rejects(std::vector<std::uint64_t>(transport::kRejectReasonCount));
        for (std::size_t id = first; id <= n && id < first + msg::RADAR_TRACK_MAX_AGENTS; ++id) {
          msg::AgentTracksMsg a;
          a.agent_id(static_cast<std::uint32_t>(id));
          a.tracks().emplace_back();
          f.agents().push_back(a);
        }
        app::write_reliably(w, f, o.timeout_s);
      }
    }
    wake->wait_for_change(gen, std::chrono::milliseconds(50));
  }
}

// The sink in the supervisor's place: reads everything.
int raw_sink(const RawPeerOptions& o) {
  const auto n = static_cast<std::size_t>(o.agents);
  transport::Participant part = app::make_participant(raw_common(o), "supervisor", 0);
  auto wake = std::make_shared<transport::WakeSignal>();
  auto states = part.make_reader<msg::AgentState>(
      {.max_instances = n + app::kUnknownInstanceHeadroom, .wake = wake});
  auto frames = part.make_reader<msg::RadarTrack>({.wake = wake});
  std::vector<transport::Sample<msg::AgentState>> got;
  std::vector<transport::Sample<msg::RadarTrack>> got_frames;
  for (;;) {
    const std::uint64_t gen = wake->generation();
    got.clear();
    states.drain(got);
    got_frames.clear();
    frames.drain(got_frames);
    wake->wait_for_change(gen, std::chrono::milliseconds(50));
  }
}

}  // namespace

int run_raw_peer(const RawPeerOptions& o) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive the measuring side
  if (getppid() == 1) {
    return app::kExitInternal;
  }
  try {
    if (o.role == "agent") {
      return raw_agent(o);
    }
    if (o.role == "radar") {
      return raw_radar(o);
    }
    if (o.role == "supervisor") {
      return raw_sink(o);
    }
    std::fprintf(stderr, "raw-peer: --role %s: not agent, radar or supervisor\n", o.role.c_str());
    return app::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "raw %s %d: %s\n", o.role.c_str(), o.id, e.what());
    return app::kExitInternal;
  }
}

nlohmann::json run_raw(const std::string& self_exe, int agents, int ticks, double rate_hz,
                       int domain_id, double timeout_s) {
  const ScratchDir scratch("skein-raw-bench");
  const std::filesystem::path& dir = scratch.path();
  ProcessGroup pg;
  const auto argv = [&](const std::string& role, int id) {
    return std::vector<std::string>{self_exe,    "raw-peer",
                                    "--role",    role,
                                    "--id",      std::to_string(id),
                                    "--agents",  std::to_string(agents),
                                    "--ticks",   std::to_string(ticks),
                                    "--rate",    std::to_string(rate_hz),
                                    "--domain",  std::to_string(domain_id),
                                    "--out-dir", dir.string(),
                                    "--timeout", std::to_string(timeout_s)};
  };
  pg.spawn("supervisor", argv("supervisor", 0));
  pg.spawn("radar", argv("radar", 0));
  for (int k = 1; k <= agents; ++k) {
    pg.spawn("agent " + std::to_string(k), argv("agent", k));
  }
  std::string failed;
  int done = 0;
  const Clock::time_point until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                         2.0 * timeout_s + (rate_hz > 0 ? ticks / rate_hz : 0.0)));
  while (done < agents && failed.empty() && Clock::now() < until) {
    bool interrupted = false;
    pg.wait_any(std::chrono::milliseconds(200), &interrupted);  // reaps every child that ended
    if (interrupted) {
      pg.stop_all(std::chrono::seconds(2));
      throw std::runtime_error("interrupted");
    }
    done = 0;
    for (const Child& c : pg.children()) {
      if (c.running) {
        continue;
      }
      const int rc = ProcessGroup::exit_code(c);
      if (rc != 0 || c.name.rfind("agent", 0) != 0) {
        failed = c.name + " exited " + std::to_string(rc);
      }
      ++done;
    }
  }
  pg.stop_all(std::chrono::seconds(2));
  if (failed.empty() && done < agents) {
    failed = "timed out";
  }
  double slowest = -1.0, cpu_sum = 0.0, age_p99 = -1.0, proc_cpu_s = 0.0, all_cpu_s = 0.0;
  nlohmann::json role_cpu_s = {{"supervisor", 0.0}, {"radar", 0.0}, {"agents", 0.0}};
  for (const Child& c : pg.children()) {
    all_cpu_s += c.cpu_s;
    const std::string role = c.name.rfind("agent", 0) == 0 ? "agents" : c.name;
    role_cpu_s[role] = role_cpu_s[role].get<double>() + c.cpu_s;
  }
  for (int k = 1; k <= agents && failed.empty(); ++k) {
    const nlohmann::json j = sim::read_json(dir / (std::to_string(k) + ".json"));
    const double tps = j.at("ticks_per_s").get<double>();
    slowest = slowest < 0 ? tps : std::min(slowest, tps);
    cpu_sum += j.at("cpu_us_per_tick").get<double>();
    age_p99 = std::max(age_p99, j.at("state_age_ms_p99").get<double>());
    proc_cpu_s += pg.find("agent " + std::to_string(k))->cpu_s;
  }
  return {{"agents", agents},
          {"mode", rate_hz > 0 ? "rate" : "barrier"},
          {"rate_hz", rate_hz},
          {"ticks", ticks},
          {"ticks_per_s", slowest},
          {"agent_cpu_us_per_tick", agents > 0 ? cpu_sum / agents : -1.0},
          // The whole process (start-up and discovery too), as swarm-bench counts Skein's.
          {"agent_process_cpu_us_per_tick",
           agents > 0 && ticks > 0 ? 1e6 * proc_cpu_s / (agents * ticks) : -1.0},
          {"state_age_ms_p99", age_p99},
          // Every process of the run (the relay and the sink too), start-up included.
          {"cpu_s_all", all_cpu_s},
          {"cpu_s", role_cpu_s},
          {"failed", failed}};
}

}  // namespace skein::launcher
