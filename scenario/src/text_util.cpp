#include "text_util.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

namespace skein::scenario::internal {
namespace {

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

bool starts_with_ignoring_case(std::string_view s, std::string_view prefix) {
  if (prefix.size() > s.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (lower(s[i]) != lower(prefix[i])) return false;
  }
  return true;
}

}  // namespace

std::string join(const std::vector<std::string_view>& items, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

int edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  // d[i][j]: distance between the first i characters of a and the first j of b.
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1])) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::string nearest(std::string_view word, const std::vector<std::string_view>& candidates) {
  std::string best;
  int best_distance = std::numeric_limits<int>::max();
  for (const std::string_view c : candidates) {
    const int distance = edit_distance(word, c);
    const std::size_t shorter = std::min(word.size(), c.size());
    const std::size_t longer = std::max(word.size(), c.size());
    const bool close = (distance <= 2 && static_cast<std::size_t>(distance) < shorter) ||
                       static_cast<std::size_t>(distance) * 4 <= longer ||
                       (shorter >= 2 &&
                        (starts_with_ignoring_case(c, word) || starts_with_ignoring_case(word, c)));
    if (close && distance < best_distance) {
      best = std::string(c);
      best_distance = distance;
    }
  }
  return best;
}

}  // namespace skein::scenario::internal
