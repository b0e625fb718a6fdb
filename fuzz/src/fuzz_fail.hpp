// Internal to skein_fuzz_targets: how a target reports a broken invariant.
#pragma once

#include <string>

namespace skein::fuzz::internal {

// Prints "fuzz target TARGET: MESSAGE" on stderr and aborts (libFuzzer records a crash).
[[noreturn]] void fuzz_fail(const char* target, const std::string& message);

}  // namespace skein::fuzz::internal
