// The shipped scenario files keep their scenario_hash: the canonical form of a file written
// before the formations: list existed is the one it had then (pinned from the build before it).
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sim_support.hpp"

namespace skein::sim::test {
namespace {

TEST(ShippedScenarios, KeepTheirHashes) {
  const std::vector<std::pair<std::string, std::string>> kPinned = {
      {"crossing_groups", "be936ff4c3f9ae77"},   {"moving_obstacle", "b821e1f754744816"},
      {"paper_preserved", "f4ffee36cff71b40"},   {"paper_split", "efdc3bb38ce1d503"},
      {"paper_split_lossy", "4626744bb850a871"}, {"paper_split_mirror", "35f44ebc39e70ef0"},
      {"sphere_3d", "ad808febce6ed76a"},         {"split_needed", "86680b4e6f5dbea1"},
      {"two_obstacles", "7f711a3422ee3934"},     {"v9", "3e81ea10fd942ca4"},
  };
  for (const auto& [name, hash] : kPinned) {
    EXPECT_EQ(scenario::scenario_hash(load(name)), hash) << name;
  }
}

}  // namespace
}  // namespace skein::sim::test
