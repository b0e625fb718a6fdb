// Small angle and clamp helpers (GUIDANCE.md §1).
#pragma once

#include <algorithm>
#include <cmath>

#include "skein/guidance/params.hpp"

namespace skein::guidance {

// Maps an angle to (−π, π].
inline double wrap(double a) {
  if (a > -kPi && a <= kPi) {
    return a;
  }
  double w = std::remainder(a, 2.0 * kPi);  // in [−π, π]
  if (w <= -kPi) {
    w += 2.0 * kPi;
  }
  return w;
}

// clamp(x, −1, 1)
inline double sat(double x) { return std::clamp(x, -1.0, 1.0); }

inline double clamp_abs(double x, double limit) { return std::clamp(x, -limit, limit); }

}  // namespace skein::guidance
