#include "fuzz_fail.hpp"

#include <cstdio>
#include <cstdlib>

namespace skein::fuzz::internal {

void fuzz_fail(const char* target, const std::string& message) {
  std::fprintf(stderr, "fuzz target %s: %s\n", target, message.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace skein::fuzz::internal
