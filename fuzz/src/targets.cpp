#include "skein/fuzz/targets.hpp"

namespace skein::fuzz {

const std::vector<Target>& targets() {
  static const std::vector<Target> kTargets = {
      {"scenario_loader", &scenario_loader_one},
      {"set_and_faults", &set_and_faults_one},
      {"journal", &journal_one},
      {"wire_gate", &wire_gate_one},
  };
  return kTargets;
}

}  // namespace skein::fuzz
