// The sharding of a batch sweep (app/cli/batch_shards): slices, the sweep's identity, parts and
// their merge, against expectations worked out by hand.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "cli/batch_shards.hpp"
#include "cli/common.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/run_io.hpp"

namespace {
using merge::cli::BatchPart;
using merge::cli::NamedPart;
using merge::cli::ShardSpec;
using merge::cli::UsageError;
using merge::scenario::ScenarioError;

std::vector<std::size_t> runs_of(std::size_t runs, std::size_t k, std::size_t n) {
  return merge::cli::shard_runs(runs, ShardSpec{k, n});
}

TEST(BatchShards, TenRunsInFourShardsAreDealtInRotatingRounds) {
  // Round 0 (runs 0-3) starts at shard 1, round 1 (runs 4-7) at shard 2, round 2 (8-9) at 3.
  EXPECT_EQ(runs_of(10, 1, 4), (std::vector<std::size_t>{0, 7}));
  EXPECT_EQ(runs_of(10, 2, 4), (std::vector<std::size_t>{1, 4}));
  EXPECT_EQ(runs_of(10, 3, 4), (std::vector<std::size_t>{2, 5, 8}));
  EXPECT_EQ(runs_of(10, 4, 4), (std::vector<std::size_t>{3, 6, 9}));
  EXPECT_EQ(runs_of(3, 1, 1), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(runs_of(2, 3, 3), (std::vector<std::size_t>{}));  // more shards than runs
}

TEST(BatchShards, SlicesAreDisjointCoverEveryRunAreBalancedAndStable) {
  for (std::size_t runs : {0u, 1u, 7u, 40u, 101u})
    for (std::size_t n : {1u, 2u, 3u, 4u, 7u, 16u}) {
      std::multiset<std::size_t> seen;
      std::size_t smallest = runs, largest = 0;
      for (std::size_t k = 1; k <= n; ++k) {
        const auto slice = runs_of(runs, k, n);
        EXPECT_EQ(slice, runs_of(runs, k, n));
        EXPECT_TRUE(std::is_sorted(slice.begin(), slice.end()));
        seen.insert(slice.begin(), slice.end());
        smallest = std::min(smallest, slice.size());
        largest = std::max(largest, slice.size());
        for (const auto i : slice) EXPECT_EQ(merge::cli::shard_of(i, n), k);
      }
      ASSERT_EQ(seen.size(), runs) << runs << " runs, " << n << " shards";
      for (std::size_t i = 0; i < runs; ++i) EXPECT_EQ(seen.count(i), 1u) << i;
      EXPECT_LE(largest - std::min(smallest, largest), 1u) << runs << " runs, " << n << " shards";
    }
}

TEST(BatchShards, AlternatingPlannersReachEveryShard) {
  // dmdp, idm, dmdp, idm...: 40 runs in 4 shards give every shard 5 of each.
  for (std::size_t k = 1; k <= 4; ++k) {
    const auto slice = runs_of(40, k, 4);
    const auto even = std::count_if(slice.begin(), slice.end(), [](std::size_t i) { return i % 2 == 0; });
    EXPECT_EQ(even, 5) << "shard " << k;
    EXPECT_EQ(slice.size(), 10u);
  }
}

TEST(BatchShards, ShardSpecAndListsAreParsedOrRefused) {
  const ShardSpec s = merge::cli::parse_shard("2/4");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 4u);
  EXPECT_EQ(merge::cli::shard_text(s), "2/4");
  for (const char* bad : {"0/4", "5/4", "4", "1/0", "", "a/b", "-1/4", "1/4/2", "1 /4"})
    EXPECT_THROW(merge::cli::parse_shard(bad), UsageError) << bad;
  EXPECT_EQ(merge::cli::parse_shard_list("2,5-7", 8), (std::vector<std::size_t>{2, 5, 6, 7}));
  EXPECT_EQ(merge::cli::parse_shard_list("3,1,3", 3), (std::vector<std::size_t>{1, 3}));
  for (const char* bad : {"9", "", "0", "2-1", "1,,2", "x"})
    EXPECT_THROW(merge::cli::parse_shard_list(bad, 8), UsageError) << bad;
  EXPECT_EQ(merge::cli::parse_shard_count("12"), 12u);
  EXPECT_THROW(merge::cli::parse_shard_count("0"), UsageError);
}

TEST(BatchShards, Fnv1a128MatchesTheReferenceVectors) {
  EXPECT_EQ(merge::cli::fnv1a_128_hex(""), "6c62272e07bb014262b821756295c58d");
  EXPECT_EQ(merge::cli::fnv1a_128_hex("a"), "d228cb696f1a8caf78912b704e4a8964");
  EXPECT_EQ(merge::cli::fnv1a_128_hex("foobar"), "343e1662793c64bf6f0d3597ba446f18");
}

TEST(BatchShards, TheSweepHashChangesWithAnyRunKeyInputOrOrder) {
  using merge::cli::sweep_hash;
  const std::vector<merge::cli::RunIdentity> base = {{"a.json |  | dmdp", "{\"x\":1}"},
                                                     {"a.json |  | idm", "{\"x\":1}"}};
  const std::string h = sweep_hash(base);
  EXPECT_EQ(h.size(), 32u);
  EXPECT_EQ(h, sweep_hash(base));
  auto other_key = base, other_input = base, swapped = base, longer = base;
  other_key[1].key = "a.json |  | dmdp-paper";
  other_input[0].input = "{\"x\":2}";
  std::swap(swapped[0], swapped[1]);
  longer.push_back(base[0]);
  for (const auto& v : {other_key, other_input, swapped, longer}) EXPECT_NE(sweep_hash(v), h);
  // Fields are delimited by their lengths: moving a character between them changes the hash.
  EXPECT_NE(sweep_hash({{"ab", "c"}}), sweep_hash({{"a", "bc"}}));
}

// A part of a sweep of `runs` runs with hash `hash`: shard k of n, every run's metrics empty.
BatchPart make_part(std::size_t runs, std::size_t k, std::size_t n, const std::string& hash = "h1") {
  BatchPart p{hash, runs, {k, n}, {}};
  for (const auto i : runs_of(runs, k, n)) {
    merge::cli::PartRun r;
    r.index = i;
    std::string file = "s";
    file += std::to_string(i);
    r.row = {file + ".json", "s", i % 2 ? "idm" : "dmdp", "",
             merge::sim::metrics_to_json(merge::sim::Metrics{})};
    r.key = merge::cli::run_key(r.row.file, r.row.overrides, r.row.planner);
    r.failed = i == 3;
    p.runs.push_back(r);
  }
  return p;
}

TEST(BatchShards, PartsRoundTripAndMergeInSweepOrder) {
  const BatchPart a = make_part(6, 1, 2), b = make_part(6, 2, 2);
  const BatchPart back = merge::cli::part_from_json(merge::cli::part_to_json(b), "b.json");
  EXPECT_EQ(back.sweep_hash, "h1");
  EXPECT_EQ(back.sweep_runs, 6u);
  ASSERT_EQ(back.runs.size(), 3u);
  EXPECT_EQ(back.runs[1].key, b.runs[1].key);
  EXPECT_EQ(back.runs[1].row.metrics, b.runs[1].row.metrics);
  const auto merged = merge::cli::merge_parts({{"b.json", back}, {"a.json", a}});
  ASSERT_EQ(merged.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(merged[i].index, i);
  EXPECT_TRUE(merge::cli::any_failed(merged));
  EXPECT_EQ(merged[4].row.file, "s4.json");
}

// The refusal's file, JSON pointer and reason.
template <class F>
ScenarioError refusal(F f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "not refused";
  return ScenarioError("", "", "");
}

TEST(BatchShards, MergeRefusesAnotherSweepADuplicateAndMissingRuns) {
  const BatchPart a = make_part(6, 1, 2), b = make_part(6, 2, 2);
  ScenarioError e = refusal([&] {
    merge::cli::merge_parts({{"a.json", a}, {"b.json", make_part(6, 2, 2, "h2")}});
  });
  EXPECT_EQ(e.file(), "b.json");
  EXPECT_EQ(e.pointer(), "/sweep");
  EXPECT_NE(e.reason().find("another sweep"), std::string::npos) << e.reason();
  e = refusal([&] { merge::cli::merge_parts({{"a.json", a}, {"b.json", b}, {"c.json", b}}); });
  EXPECT_EQ(e.file(), "c.json");
  EXPECT_EQ(e.pointer(), "/runs/0/index");
  EXPECT_NE(e.reason().find("also in b.json"), std::string::npos) << e.reason();
  // Shards of two splits of one sweep overlap (run 0 is in shard 1/2 and in 1/3): a duplicate.
  e = refusal([&] {
    merge::cli::merge_parts({{"a.json", make_part(7, 1, 2)}, {"x.json", make_part(7, 1, 3)}});
  });
  EXPECT_EQ(e.file(), "x.json");
  try {
    merge::cli::merge_parts({{"a.json", a}});
    ADD_FAILURE() << "missing runs not refused";
  } catch (const UsageError& u) {
    EXPECT_NE(std::string(u.what()).find("miss 3 of the 6 runs (1, 2, 5)"), std::string::npos) << u.what();
    EXPECT_NE(std::string(u.what()).find("no part for shard 2/2"), std::string::npos) << u.what();
  }
}

TEST(BatchShards, ABadPartIsRefusedNamingTheField) {
  const nlohmann::json good = merge::cli::part_to_json(make_part(6, 2, 2));
  auto refused_at = [](nlohmann::json j) {
    return refusal([&] { merge::cli::part_from_json(j, "p.json"); }).pointer();
  };
  nlohmann::json j = good;
  j["format"] = "something";
  EXPECT_EQ(refused_at(j), "/format");
  j = good;
  j["runs"][0]["metrics"].erase("merged");
  EXPECT_EQ(refused_at(j), "/runs/0/metrics/merged");
  j = good;
  j["runs"][1]["metrics"]["safety"]["collision"] = "no";
  EXPECT_EQ(refused_at(j), "/runs/1/metrics/safety/collision");
  j = good;
  j["runs"][0]["index"] = 0;  // run 0 is shard 1's
  EXPECT_EQ(refused_at(j), "/runs/0/index");
  j = good;
  j["runs"][0]["key"] = "other";
  EXPECT_EQ(refused_at(j), "/runs/0/key");
  j = good;
  j["runs"].erase(2);
  EXPECT_EQ(refused_at(j), "/runs");
  j = good;
  j["shard"]["index"] = 3;
  EXPECT_EQ(refused_at(j), "/shard");
  j = good;
  j["sweep"].erase("hash");
  EXPECT_EQ(refused_at(j), "/sweep/hash");
}

}  // namespace

namespace {
// The program refuses bad shard options and bad parts with exit status 2, naming the file, the
// field and the reason, and writes nothing.
TEST(BatchShardsCli, BadOptionsAndPartsExitTwoAndWriteNothing) {
  const std::string bin = std::string(MERGE_BINARY_DIR) + "/merge-studio";
  if (!std::filesystem::exists(bin)) GTEST_SKIP() << "merge-studio not built";
  const auto dir = std::filesystem::temp_directory_path() / "merge_cli_shards";
  std::filesystem::create_directories(dir);
  const std::string err = (dir / "err.txt").string(), out = (dir / "summary.csv").string();
  auto status = [&](const std::string& args) {
    const int r = std::system((bin + " " + args + " >/dev/null 2>" + err).c_str());
    return WIFEXITED(r) ? WEXITSTATUS(r) : -1;
  };
  auto said = [&] {
    std::ifstream in(err);
    return std::string{std::istreambuf_iterator<char>(in), {}};
  };
  const std::string sweep = std::string(MERGE_SOURCE_DIR) + "/scenarios/empty_road.json " +
                            "--set planner.lattice.dj_mps3=1 --set sim.duration_s=3,4";
  EXPECT_EQ(status("batch " + sweep + " --shard 5/4"), 2);
  EXPECT_NE(said().find("--shard wants K/N"), std::string::npos) << said();
  EXPECT_EQ(status("batch " + sweep + " --shard 1/2 --out " + out), 2);
  EXPECT_EQ(status("batch " + sweep + " --wait"), 2);
  EXPECT_NE(said().find("--wait goes with --slurm"), std::string::npos) << said();
  EXPECT_EQ(status("batch " + sweep + " --slurm"), 2);
  EXPECT_NE(said().find("--slurm wants --dir"), std::string::npos) << said();
  EXPECT_EQ(status("batch " + sweep + " --slurm --dir " + dir.string() + " --tasks 3"), 2);
  EXPECT_NE(said().find("more than the sweep's 2 runs"), std::string::npos) << said();
  EXPECT_EQ(status("batch " + sweep + " --slurm --dir " + dir.string() + " --time-limit 1h"), 2);
  EXPECT_NE(said().find("--time-limit wants minutes"), std::string::npos) << said();
  EXPECT_FALSE(std::filesystem::exists(dir / "jobs"));
  const std::string part = (dir / "bad.json").string();
  { std::ofstream(part) << R"({"format": "merge-studio batch part", "version": 1, "sweep": {"runs": 2}})"; }
  EXPECT_EQ(status("batch-merge " + part + " --out " + out), 2);
  EXPECT_NE(said().find(part + ": /sweep/hash: missing"), std::string::npos) << said();
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(status("batch-status " + dir.string()), 2);
  EXPECT_NE(said().find("sweep.json: /: cannot open the file"), std::string::npos) << said();
  // A shard's part, merged alone, is refused as incomplete; with its sibling it gives a summary.
  const std::string p1 = (dir / "p1.json").string(), p2 = (dir / "p2.json").string();
  EXPECT_EQ(status("batch " + sweep + " --shard 1/2 --out " + p1), 0);
  EXPECT_EQ(status("batch-merge " + p1 + " --out " + out), 2);
  EXPECT_NE(said().find("miss 1 of the 2 runs (1): no part for shard 2/2"), std::string::npos) << said();
  EXPECT_EQ(status("batch " + sweep + " --shard 2/2 --out " + p2), 0);
  EXPECT_EQ(status("batch-merge " + p2 + " " + p1 + " --out " + out), 0) << said();
  EXPECT_TRUE(std::filesystem::exists(out));
  std::filesystem::remove_all(dir);
}
}  // namespace
