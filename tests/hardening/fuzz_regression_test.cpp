// Every input the fuzzer found (tests/data/fuzz/, written by scripts/fuzz.sh) and every seed
// (scenarios/, tests/data/bad/) runs through the fuzz body without a crash or a sanitizer
// report (this suite also runs under ASan+UBSan in scripts/test.sh).
#include <gtest/gtest.h>

#include "../../fuzz/fuzz_one.hpp"
#include "hardening_util.hpp"

namespace fs = std::filesystem;
using namespace hardening;

namespace {
int run_folder(const fs::path& dir, int* valid) {
  int n = 0;
  if (!fs::is_directory(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename() == "README.md") continue;
    SCOPED_TRACE(e.path().string());
    const std::string bytes = slurp(e.path());
    *valid += merge::fuzz::run_one(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++n;
  }
  return n;
}
}  // namespace

TEST(FuzzRegression, FindingsAndSeedsRunClean) {
  int valid = 0;
  const int findings = run_folder(kSource + "/tests/data/fuzz", &valid);
  const int seeds = run_folder(kSource + "/scenarios", &valid);
  const int bad = run_folder(kSource + "/tests/data/bad", &valid);
  std::printf("[ fuzz ] %d findings, %d scenarios, %d bad files; %d valid\n", findings, seeds, bad,
              valid);
  EXPECT_GE(seeds, 1);
  EXPECT_GE(valid, seeds);  // every shipped scenario is valid
}
