// The libFuzzer entry of one target (fuzz preset only): SKEIN_FUZZ_ONE names its body in
// skein_fuzz_targets, the function the regression test of the ordinary build calls too.
#include <cstddef>
#include <cstdint>

#include "skein/fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return SKEIN_FUZZ_ONE(data, size);
}
