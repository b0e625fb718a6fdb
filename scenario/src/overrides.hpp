// Internal to skein_scenario: --set KEY=VALUE overrides applied to the YAML tree.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "yaml_io.hpp"

namespace skein::scenario::internal {

// Applies one override ("avoidance.recognition_range_m=150", "obstacles.0.position_m=[1, 2, 0]")
// to root, a map, and registers it with ctx so later problems under its key name it. Keys are
// dotted; a numeric component indexes a list (0-based), the index one past the end appends an
// element. Missing sections on the way are created. The value is parsed as YAML. Whether the key
// exists in the schema is checked when the tree is read.
void apply_override(Context& ctx, YAML::Node& root, const std::string& text);

}  // namespace skein::scenario::internal
