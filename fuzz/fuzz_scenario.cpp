// libFuzzer target over scenario loading and planning on small grids (docs/hardening.md).
// Build and run: scripts/fuzz.sh [SECONDS]   (clang, -fsanitize=fuzzer,address,undefined)
#include "fuzz_one.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  merge::fuzz::run_one(data, size);
  return 0;
}
