// Internal to skein_scenario: small text helpers for messages.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace skein::scenario::internal {

// "a, b, c" for separator ", ".
std::string join(const std::vector<std::string_view>& items, std::string_view separator);

// Edit distance (insertions, deletions, substitutions and adjacent transpositions), ignoring
// ASCII case.
int edit_distance(std::string_view a, std::string_view b);

// The candidate that word is most likely a typo of, or "" when none is close: within edit
// distance 2 (and less than the shorter length), within a quarter of the longer length, or one a
// prefix of the other ("dt" → "dt_s", a forgotten unit suffix).
std::string nearest(std::string_view word, const std::vector<std::string_view>& candidates);

}  // namespace skein::scenario::internal
