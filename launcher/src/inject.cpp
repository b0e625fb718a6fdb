#include "skein/launcher/inject.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "skein/app/exit_codes.hpp"

namespace skein::launcher {

int run_injector(const InjectOptions& o) {
  const app::LoadedScenario ls = app::load(o.common);
  const std::size_t n = ls.s.agents.size();
  transport::Participant part = app::make_participant(o.common, ls, "inject", 0);
  auto wake = std::make_shared<transport::WakeSignal>();
  transport::Writer<msg::AgentState> w =
      part.make_writer<msg::AgentState>({.max_instances = n + 8});
  transport::Reader<msg::AgentState> r =
      part.make_reader<msg::AgentState>({.max_instances = n, .wake = wake});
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
