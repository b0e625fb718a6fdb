// `skein inject --scenario FILE --domain D …`: a test publisher of bad AgentState samples (a NaN
// position, an unknown agent id, a tick going backwards, another scenario hash), made from a
// real agent's sample so that only the one defect differs. Every process's receive gate must
// reject and count them; the flight must not change.
//
// `--forge AGENT`: the forgeries of a hostile participant instead (issue 15), from its own
// participant, copying that agent's samples as they come, its incarnation and scenario hash
// included: each as the next tick with x + 400 m, three as two ticks ahead, and one as its last
// sample. Every process must reject them (foreign_writer); the flight must not change.
#pragma once

#include "skein/app/role.hpp"

namespace skein::launcher {

struct InjectOptions {
  app::CommonOptions common;
  int repeat = 3;           // samples of each kind
  std::uint32_t forge = 0;  // the agent whose samples to forge (0: the bad samples instead)
};

int run_injector(const InjectOptions& o);

}  // namespace skein::launcher
