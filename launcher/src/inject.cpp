#include "skein/launcher/inject.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "skein/app/exit_codes.hpp"

namespace skein::launcher {

namespace {

// --forge: copies of agent o.forge's samples, published as they come until its last one (or
// 5 s without one). Its own reader also hears its own writer; those samples are skipped. Until
// 2026-12-24 they were not: each forgery was heard and forged again, one tick further on, as fast
// as the loop turned (683 forgeries while agent 3 flew 160 ticks), until the forger heard the last
// sample it had forged itself and stopped, long before the flight's end. A process that had not
// matched it by then heard no forgery at all (process.forged_states_secure failed so, under load).
int run_forger(const InjectOptions& o, double dt, transport::Writer<msg::AgentState>& w,
               transport::Reader<msg::AgentState>& r, transport::WakeSignal& wake) {
  std::vector<transport::Sample<msg::AgentState>> got;
  std::uint64_t shifted = 0, ahead = 0, last = 0, end_tick = 0;
  auto heard = std::chrono::steady_clock::now();
  bool seen = false;
  bool ended = false;
  for (;;) {
    const std::uint64_t gen = wake.generation();
    got.clear();
    r.drain(got);
    for (const auto& s : got) {
      if (s.msg.agent_id() != o.forge || s.msg.rejoin_request() || s.writer_guid == w.guid()) {
        continue;
      }
      seen = true;
      heard = std::chrono::steady_clock::now();
      if (s.msg.last_sample()) {
        ended = true;
        end_tick = s.msg.tick();
        break;
      }
      msg::AgentState m = s.msg;  // the next tick, 400 m off
      m.tick(s.msg.tick() + 1);
      m.t_s(static_cast<double>(m.tick()) * dt);
      m.x_m(s.msg.x_m() + 400.0);
      shifted += w.write(m) ? 1U : 0U;
      if (s.msg.tick() >= 100 && ahead == 0) {
        msg::AgentState f = m;  // two ticks ahead, three times
        f.tick(s.msg.tick() + 2);
        f.t_s(static_cast<double>(f.tick()) * dt);
        for (int i = 0; i < 3; ++i) {
          ahead += w.write(f) ? 1U : 0U;
        }
      }
      if (s.msg.tick() >= 150 && last == 0) {
        msg::AgentState l = s.msg;  // its last sample, long before the end
        l.last_sample(true);
        last += w.write(l) ? 1U : 0U;
      }
    }
    const double silent =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - heard).count();
    if (ended || silent > (seen ? 5.0 : o.common.startup_timeout_s)) {
      break;
    }
    wake.wait_for_change(gen, std::chrono::milliseconds(50));
  }
  w.wait_for_acknowledgments(std::chrono::seconds(5));
  std::printf(
      "inject: forged agent %u: %llu samples one tick on and 400 m off, %llu two ticks "
      "ahead, %llu last samples\n",
      o.forge, static_cast<unsigned long long>(shifted), static_cast<unsigned long long>(ahead),
      static_cast<unsigned long long>(last));
  if (ended) {
    std::printf("inject: stopped at agent %u's last sample, tick %llu\n", o.forge,
                static_cast<unsigned long long>(end_tick));
  } else if (seen) {
    std::printf("inject: stopped after 5 s without a sample of agent %u\n", o.forge);
  }
  if (!seen) {
    std::fprintf(stderr, "inject: no sample of agent %u seen on domain %d\n", o.forge,
                 o.common.domain_id);
    return app::kExitInternal;
  }
  return app::kExitOk;
}

}  // namespace

int run_injector(const InjectOptions& o) {
  const app::LoadedScenario ls = app::load(o.common);
  const std::size_t n = ls.s.agents.size();
  transport::Participant part = app::make_participant(o.common, ls, "inject", 0);
  auto wake = std::make_shared<transport::WakeSignal>();
  transport::Writer<msg::AgentState> w =
      part.make_writer<msg::AgentState>({.max_instances = n + 8});
  transport::Reader<msg::AgentState> r =
      part.make_reader<msg::AgentState>({.max_instances = n, .wake = wake});
  if (o.forge != 0) {
    if (std::none_of(ls.s.agents.begin(), ls.s.agents.end(),
                     [&o](const guidance::AgentSpec& a) { return a.id == o.forge; })) {
      std::fprintf(stderr, "inject: --forge %u: the scenario has no agent %u\n", o.forge, o.forge);
      return app::kExitBadInput;
    }
    return run_forger(o, ls.s.dt, w, r, *wake);
  }
  // A real sample of agent 1 from the middle of the flight, to copy.
  std::vector<transport::Sample<msg::AgentState>> got;
  std::optional<msg::AgentState> model;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(o.common.startup_timeout_s));
  while (!model) {
    const std::uint64_t gen = wake->generation();
    got.clear();
    r.drain(got);
    for (const auto& s : got) {
      if (s.msg.agent_id() == ls.s.agents.front().id && s.msg.tick() >= 50 &&
          !s.msg.last_sample()) {
        model = s.msg;
      }
    }
    if (std::chrono::steady_clock::now() > deadline) {
      std::fprintf(stderr, "inject: no agent sample seen on domain %d\n", o.common.domain_id);
      return app::kExitInternal;
    }
    wake->wait_for_change(gen, std::chrono::milliseconds(50));
  }
  const int readers = w.matched();
  int sent = 0;
  for (int i = 0; i < o.repeat; ++i) {
    msg::AgentState nan_pos = *model;  // a NaN position
    nan_pos.tick(model->tick() + 20 + static_cast<std::uint64_t>(i));
    nan_pos.x_m(std::nan(""));
    msg::AgentState unknown = *model;  // an agent id the scenario does not have
    unknown.agent_id(static_cast<std::uint32_t>(n + 50));
    msg::AgentState backwards = *model;  // the same writer incarnation, an earlier tick
    backwards.tick(model->tick() - 10 - static_cast<std::uint64_t>(i));
    msg::AgentState other_hash = *model;  // another scenario
    other_hash.scenario_hash(model->scenario_hash() ^ 0x5A5A5A5AULL);
    other_hash.tick(model->tick() + 40 + static_cast<std::uint64_t>(i));
    for (const msg::AgentState* m : {&nan_pos, &unknown, &backwards, &other_hash}) {
      sent += w.write(*m) ? 1 : 0;
    }
  }
  w.wait_for_acknowledgments(std::chrono::seconds(5));
  std::printf("inject: %d bad samples sent (copied from agent %u at tick %llu) to %d readers\n",
              sent, model->agent_id(), static_cast<unsigned long long>(model->tick()), readers);
  return app::kExitOk;
}

}  // namespace skein::launcher
