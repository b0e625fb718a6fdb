// `skein agent --id N --scenario FILE …`: one UAV as its own process (lockstep mode).
#pragma once

#include "skein/app/app_common.hpp"

namespace skein::agent {

struct AgentOptions {
  app::CommonOptions common;
  guidance::AgentId id = guidance::kNoAgent;
  bool expect_supervisor = true;  // wait for the supervisor before tick 0, so it misses nothing
};

// Flies until the run ends. Returns the process exit code (0 ok, 2 bad input, 1 failure).
int run_agent(const AgentOptions& o);

}  // namespace skein::agent
