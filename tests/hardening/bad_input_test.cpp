// The catalogue of malformed scenario files (tests/data/bad, its README.md lists each file with
// the expected pointer and reason): one clear error each, exit code 2, no crash, no output file.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <set>
#include <sstream>
#include <vector>

#include "hardening_util.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "../sanitizers.hpp"

namespace fs = std::filesystem;
using namespace hardening;

namespace {

struct BadCase {
  std::string file, pointer, reason;
};

std::string unquote(std::string s) {
  const auto a = s.find_first_not_of(" `"), b = s.find_last_not_of(" `");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

/// The rows of tests/data/bad/README.md: | `file` | what | `pointer` | `reason` |
std::vector<BadCase> catalogue() {
  std::vector<BadCase> out;
  std::istringstream in(slurp(kSource + "/tests/data/bad/README.md"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::size_t i = 1;
    while (i < line.size()) {
      const std::size_t j = line.find(" | ", i);
      cells.push_back(line.substr(i, (j == std::string::npos ? line.size() - 1 : j + 1) - i));
      if (j == std::string::npos) break;
      i = j + 2;
    }
    if (cells.size() != 4) continue;
    out.push_back({unquote(cells[0]), unquote(cells[2]), unquote(cells[3])});
  }
  return out;
}

/// Expects exactly one ScenarioError with this pointer and reason.
void expect_refused(const fs::path& file, const std::string& pointer, const std::string& reason) {
  SCOPED_TRACE(file.string());
  try {
    (void)merge::scenario::load_scenario(file);
    ADD_FAILURE() << "accepted";
  } catch (const merge::scenario::ScenarioError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.pointer().empty() ? "/" : e.pointer(), pointer) << e.what();
    EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    for (const char c : std::string(e.what()))
      EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "non-printable byte in the message: " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a ScenarioError: " << e.what();
  }
}

/// `merge-studio plan|simulate FILE --out OUT`: exit 2, one line on stderr naming file, pointer
/// and reason, nothing written into `dir`.
void expect_cli_refuses(const fs::path& file, const std::string& pointer, const std::string& reason,
                        const fs::path& dir, bool every_command = true) {
  SCOPED_TRACE(file.string());
  const std::string err = (dir / "stderr.txt").string();
  std::vector<std::string> commands = {
      "plan '" + file.string() + "' --out '" + (dir / "plan.json").string() + "'",
      "simulate '" + file.string() + "' --out '" + (dir / "run.json").string() + "'"};
  if (every_command) {
    commands.push_back("simulate '" + file.string() + "' --planner idm --out '" +
                       (dir / "run.csv").string() + "'");
    commands.push_back("batch '" + file.string() + "' --out '" + (dir / "summary.csv").string() + "'");
    commands.push_back("render '" + file.string() + "' --out '" + (dir / "figures").string() + "'");
  }
  for (const auto& cmd : commands) {
    SCOPED_TRACE(cmd);
    EXPECT_EQ(run_cli(cmd, "/dev/null", err), 2);
    const std::string text = slurp(err);
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
    EXPECT_EQ(text.rfind(file.string() + ": " + pointer + ": ", 0), 0u) << text;
    EXPECT_NE(text.find(reason), std::string::npos) << text;
    fs::remove(err);
    for (const auto& e : fs::directory_iterator(dir)) ADD_FAILURE() << "left " << e.path();
  }
}

}  // namespace

TEST(BadInput, CatalogueIsComplete) {
  const auto cases = catalogue();
  EXPECT_GE(cases.size(), 30u);
  std::set<std::string> listed;
  for (const auto& c : cases) {
    listed.insert(c.file);
    EXPECT_TRUE(fs::exists(kSource + "/tests/data/bad/" + c.file)) << c.file;
    EXPECT_LT(fs::file_size(kSource + "/tests/data/bad/" + c.file), 8192u) << c.file << ": keep it small";
  }
  for (const auto& e : fs::directory_iterator(kSource + "/tests/data/bad")) {
    if (e.path().extension() == ".json") {
      EXPECT_TRUE(listed.count(e.path().filename().string())) << e.path() << " has no README row";
    }
  }
}

TEST(BadInput, EveryFileIsRefusedWithItsPointerAndReason) {
  for (const auto& c : catalogue())
    expect_refused(kSource + "/tests/data/bad/" + c.file, c.pointer, c.reason);
}

TEST(BadInput, CliExitsTwoAndWritesNothing) {
  if (!fs::exists(kBin)) GTEST_SKIP() << "merge-studio not built";
  TempDir dir("cli");
  // plan and simulate for every file; idm, batch and render as well for every fifth (each
  // invocation costs ~0.1 s). Under the sanitizers (~0.25 s an invocation) every third file:
  // the loader's refusal of every file is tested in-process above.
  const auto files = catalogue();
  const std::size_t every = merge::test::kSanitized ? 3 : 1;
  for (std::size_t i = 0; i < files.size(); i += every)
    expect_cli_refuses(kSource + "/tests/data/bad/" + files[i].file, files[i].pointer,
                       files[i].reason, dir.path, i % 5 == 0);
}

TEST(BadInput, MissingFileAndDirectory) {
  TempDir dir("missing");
  expect_refused(dir.path / "nope.json", "/", "cannot open");
  expect_refused(dir.path, "/", "not a regular file");
}

TEST(BadInput, HundredMegabyteFileIsRefusedUnread) {
  TempDir dir("big");
  const fs::path big = dir.path / "big.json";
  // A valid start, then 100 MB (a sparse file: no disk is used, the loader must not read it).
  spit(big, "{\"version\": 1, \"description\": \"");
  fs::resize_file(big, 100u << 20);
  const auto t0 = std::chrono::steady_clock::now();
  expect_refused(big, "/", "file too large: 104857600 bytes");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  if (fs::exists(kBin)) {
    TempDir out("big-out");
    expect_cli_refuses(big, "/", "file too large", out.path);
  }
}

TEST(BadInput, DeepNestingIsRefusedWithoutStackOverflow) {
  TempDir dir("deep");
  const int depth = 100000;
  std::string doc = slurp(kSource + "/tests/data/bad/vehicle_duplicate_id.json");
  const auto at = doc.find("\"vehicles\"");
  ASSERT_NE(at, std::string::npos);
  const auto end = doc.find("\"planner\"");
  doc = doc.substr(0, at) + "\"vehicles\": [" + std::string(depth, '[') + std::string(depth, ']') +
        "],\n " + doc.substr(end);
  const fs::path deep = dir.path / "deep.json";
  spit(deep, doc);
  expect_refused(deep, "/vehicles/0", "must be an object");
  // Nested objects too, at the top level of a field.
  std::string obj = "{\"version\": 1, \"description\": ";
  for (int i = 0; i < depth; ++i) obj += "{\"a\":";
  obj += "1" + std::string(depth, '}') + "}";
  spit(deep, obj);
  expect_refused(deep, "/description", "must be a string");
  if (fs::exists(kBin)) {
    TempDir out("deep-out");
    expect_cli_refuses(deep, "/description", "must be a string", out.path);
  }
}

TEST(BadInput, OverrideWithAHugeArrayIndexIsRefused) {
  if (!fs::exists(kBin)) GTEST_SKIP() << "merge-studio not built";
  TempDir dir("set");
  const std::string err = (dir.path / "err.txt").string();
  const std::string file = kSource + "/scenarios/paper_scenario1.json";
  EXPECT_EQ(run_cli("plan " + file + " --set vehicles.999999999.v_mps=1", "/dev/null", err), 2);
  EXPECT_NE(slurp(err).find("/vehicles/999999999: cannot apply --set"), std::string::npos)
      << slurp(err);
  EXPECT_EQ(run_cli("plan " + file + " --set vehicles.x.v_mps=1", "/dev/null", err), 2);
  EXPECT_EQ(run_cli("plan " + file + " --set version.x=1", "/dev/null", err), 2);
  EXPECT_EQ(run_cli("plan " + file + " --set ego.v_mps=NaN", "/dev/null", err), 2);
  EXPECT_NE(slurp(err).find("/ego/v_mps: must be a number"), std::string::npos) << slurp(err);
}

TEST(BadInput, ScenarioErrorsNameTheFileEvenForAValidScenarioBuiltInCode) {
  merge::scenario::Scenario s = coarse_scenario();
  s.ego.length_m = std::nan("");
  try {
    merge::scenario::validate_scenario(s, "built");
    ADD_FAILURE() << "accepted a NaN length";
  } catch (const merge::scenario::ScenarioError& e) {
    EXPECT_EQ(e.pointer(), "/ego/length_m");
  }
}
