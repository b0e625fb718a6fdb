// `skein inject --scenario FILE --domain D …`: a test publisher of bad AgentState samples (a NaN
// position, an unknown agent id, a tick going backwards, another scenario hash), made from a
// real agent's sample so that only the one defect differs. Every process's receive gate must
// reject and count them; the flight must not change.
#pragma once

#include "skein/app/role.hpp"

namespace skein::launcher {

struct InjectOptions {
  app::CommonOptions common;
  int repeat = 3;  // samples of each kind
};

int run_injector(const InjectOptions& o);

}  // namespace skein::launcher
