// No lost work: merge::scenario::write_file_atomically, killed (SIGKILL) at random moments by
// the test, leaves the target either the old or the new complete content; the only leftovers are
// the documented temporary files `.NAME.tmpNNN` (docs/hardening.md).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "hardening_util.hpp"
#include "merge/scenario/scenario_io.hpp"

namespace fs = std::filesystem;
using namespace hardening;

namespace {

/// A large text whose every line names its version, so a mix of two versions is detectable.
std::string version_text(int version, std::size_t bytes) {
  std::string line = "version " + std::to_string(version) + " ";
  line.resize(63, static_cast<char>('a' + version % 26));
  line += '\n';
  std::string out;
  out.reserve(bytes + 64);
  while (out.size() < bytes) out += line;
  return out;
}

}  // namespace

TEST(AtomicWrite, KilledWriterLeavesOldOrNewContent) {
  TempDir dir("atomic");
  const fs::path target = dir.path / "scenario.json";
  const std::size_t size = 4u << 20;  // 4 MiB: a save takes a few ms, so kills land inside it
  const int versions = 4;
  std::vector<std::string> texts;
  for (int v = 0; v < versions; ++v) texts.push_back(version_text(v, size));
  // Kills land at random moments over about three saves, whatever this machine's speed: the
  // time of one save is measured first (sanitizers and a loaded machine make it much longer).
  const auto t0 = std::chrono::steady_clock::now();
  merge::scenario::write_file_atomically(target, texts[0]);
  const auto save_us = std::chrono::duration_cast<std::chrono::microseconds>(
                           std::chrono::steady_clock::now() - t0).count();
  const int window_us = static_cast<int>(std::max<long long>(30000, 3 * save_us));

  std::mt19937 rng(20231);
  int kills = 0, leftovers = 0, changed = 0;
  std::string previous = texts[0];
  for (int round = 0; round < 40; ++round) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      // The child saves versions 1..3 in a loop until it is killed.
      for (int i = 1;; i = i % (versions - 1) + 1) {
        try {
          merge::scenario::write_file_atomically(target, texts[static_cast<std::size_t>(i)]);
        } catch (...) {
          _exit(3);
        }
      }
    }
    std::this_thread::sleep_for(
        std::chrono::microseconds(std::uniform_int_distribution<int>(0, window_us)(rng)));
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the writer failed by itself, status " << status;
    ++kills;

    const std::string now = slurp(target);
    bool whole = false;
    for (const auto& t : texts) whole = whole || now == t;
    ASSERT_TRUE(whole) << "round " << round << ": the target is neither an old nor a new version ("
                       << now.size() << " bytes)";
    if (now != previous) ++changed;
    previous = now;
    for (const auto& e : fs::directory_iterator(dir.path)) {
      const std::string name = e.path().filename().string();
      if (name == "scenario.json") continue;
      // The documented leftover of a killed save: .scenario.json.tmpNNN, at most one a kill.
      EXPECT_EQ(name.rfind(".scenario.json.tmp", 0), 0u) << "unexpected file " << name;
      ++leftovers;
      fs::remove(e.path());
    }
  }
  std::printf("[ atomic ] %d kills, %d changed the target, %d left a temporary file\n", kills,
              changed, leftovers);
  EXPECT_GT(changed, 0) << "the child never completed a save: the test proves nothing";
}

TEST(AtomicWrite, FailureLeavesNothing) {
  TempDir dir("atomic-fail");
  EXPECT_THROW(merge::scenario::write_file_atomically(dir.path / "no" / "such" / "x.json", "x"),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(dir.path / "no"));
  // The target is a folder: the rename fails, the temporary file is removed, the folder stays.
  fs::create_directories(dir.path / "folder" / "inside");
  EXPECT_THROW(merge::scenario::write_file_atomically(dir.path / "folder", "x"), std::runtime_error);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  EXPECT_TRUE(fs::is_directory(dir.path / "folder" / "inside"));
}

TEST(AtomicWrite, SaveThenLoadRoundTrips) {
  TempDir dir("atomic-rt");
  const auto s = coarse_scenario();
  merge::scenario::save_scenario(s, dir.path / "s.json");
  EXPECT_TRUE(merge::scenario::load_scenario(dir.path / "s.json") == s);
  EXPECT_EQ(fs::status(dir.path / "s.json").permissions() & fs::perms::owner_read,
            fs::perms::owner_read);
}
