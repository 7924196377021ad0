// Exit codes of the built merge-studio binary.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

namespace {
const std::string kBin = std::string(MERGE_BINARY_DIR) + "/merge-studio";
const std::string kScn = std::string(MERGE_SOURCE_DIR) + "/scenarios/";
const std::string kCoarse = " --set planner.lattice.dj_mps3=1";

int run(const std::string& args, const std::string& out = "/dev/null",
        const std::string& err = "/dev/null") {
  const int r = std::system((kBin + " " + args + " >" + out + " 2>" + err).c_str());
  return WIFEXITED(r) ? WEXITSTATUS(r) : -1;
}
std::string slurp(const std::string& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}
}  // namespace

TEST(Cli, HelpAndUnknown) {
  if (!std::filesystem::exists(kBin)) GTEST_SKIP() << "merge-studio not built";
  EXPECT_EQ(run("--help"), 0);
  for (const char* c : {"plan", "simulate", "compare", "batch"}) EXPECT_EQ(run(std::string(c) + " --help"), 0);
  EXPECT_EQ(run("frobnicate"), 2);
  EXPECT_EQ(run("simulate"), 2);
  EXPECT_EQ(run("simulate " + kScn + "empty_road.json --planner foo"), 2);
  EXPECT_EQ(run("simulate " + kScn + "empty_road.json --bogus 1"), 2);
}

TEST(Cli, PlanPrintsJson) {
  if (!std::filesystem::exists(kBin)) GTEST_SKIP();
  const std::string out = std::filesystem::temp_directory_path() / "merge_cli_plan.json";
  EXPECT_EQ(run("plan " + kScn + "paper_scenario1.json" + kCoarse, out), 0);
  const std::string t = slurp(out);
  for (const char* k : {"\"feasible\": true", "\"value\"", "\"jerk\"", "\"trajectory\"", "\"stats\"",
                        "\"states\"", "\"state_action_pairs\"", "\"time_ms\""})
    EXPECT_NE(t.find(k), std::string::npos) << k;
  std::filesystem::remove(out);
}

TEST(Cli, BadScenarioFileNamesFilePointerReason) {
  if (!std::filesystem::exists(kBin)) GTEST_SKIP();
  const auto dir = std::filesystem::temp_directory_path();
  const std::string bad = dir / "merge_cli_bad.json";
  std::string text = slurp(kScn + "paper_scenario1.json");
  text.replace(text.find("\"name\""), 6, "\"nmae\"");
  { std::ofstream(bad) << text; }
  const std::string err = dir / "merge_cli_err.txt";
  const std::string runfile = dir / "merge_cli_never.json";
  std::filesystem::remove(runfile);
  EXPECT_EQ(run("simulate " + bad + " --out " + runfile, "/dev/null", err), 2);
  EXPECT_NE(slurp(err).find(bad + ": /nmae: unknown field"), std::string::npos) << slurp(err);
  EXPECT_FALSE(std::filesystem::exists(runfile));
  EXPECT_EQ(run("simulate " + kScn + "paper_scenario1.json --set planner.lattice.gama=0.9", "/dev/null", err), 2);
  EXPECT_NE(slurp(err).find("/planner/lattice/gama: unknown field"), std::string::npos);
  std::filesystem::remove(bad);
  std::filesystem::remove(err);
}

// compare --planners runs each planner on each scenario; safety runs a small campaign and
// exits 0 only when the safe model had no unsafe run.
TEST(Cli, ComparePlannersAndASafetyCampaign) {
  if (!std::filesystem::exists(kBin)) GTEST_SKIP();
  const auto dir = std::filesystem::temp_directory_path();
  const std::string out = dir / "merge_cli_compare.md";
  EXPECT_EQ(run("compare " + kScn + "empty_road.json --planners safe,paper,idm" + kCoarse +
                " --out " + out),
            0);
  const std::string t = slurp(out);
  EXPECT_NE(t.find("| dmdp |"), std::string::npos);
  EXPECT_NE(t.find("| dmdp-paper |"), std::string::npos);
  EXPECT_NE(t.find("| idm |"), std::string::npos);
  EXPECT_EQ(run("compare " + kScn + "empty_road.json --planners safe,fast"), 2);
  const std::string md = dir / "merge_cli_safety.md";
  EXPECT_EQ(run("safety --grid coarse --runs 4 --planners safe,idm --out " + md), 0);
  const std::string s = slurp(md);
  EXPECT_NE(s.find("| dmdp | 4 | 0 |"), std::string::npos) << s;
  EXPECT_NE(s.find("| idm | 4 |"), std::string::npos);
  EXPECT_EQ(run("safety --grid R7"), 2);
  std::filesystem::remove(out);
  std::filesystem::remove(md);
}

// simulate --replay: the run file of an internal run (whose vehicles never react to the ego)
// replayed with the same planner gives the same steps; a run file that does not fit the
// scenario is bad input naming the file and the reason, and nothing is written.
TEST(Cli, SimulateReplaysTheTrafficOfARunFile) {
  if (!std::filesystem::exists(kBin)) GTEST_SKIP();
  const auto dir = std::filesystem::temp_directory_path();
  const std::string recorded = dir / "merge_cli_recorded.json";
  const std::string replayed = dir / "merge_cli_replayed.json";
  const std::string scn2 = kScn + "paper_scenario2.json" + kCoarse;
  ASSERT_EQ(run("simulate " + scn2 + " --out " + recorded), 0);
  ASSERT_EQ(run("simulate " + scn2 + " --replay " + recorded + " --out " + replayed), 0);
  nlohmann::json a = nlohmann::json::parse(slurp(recorded));
  nlohmann::json b = nlohmann::json::parse(slurp(replayed));
  for (nlohmann::json* j : {&a, &b})
    for (nlohmann::json& step : (*j)["steps"]) step.erase("plan_ms");  // measured
  ASSERT_GT(a["steps"].size(), 100u);
  EXPECT_EQ(a["steps"], b["steps"]);
  EXPECT_EQ(a["vehicles"], b["vehicles"]);
  EXPECT_EQ(a["end_reason"], b["end_reason"]);

  const std::string err = dir / "merge_cli_replay_err.txt";
  std::filesystem::remove(replayed);
  EXPECT_EQ(run("simulate " + kScn + "paper_scenario1.json --replay " + recorded + " --out " +
                    replayed, "/dev/null", err), 2);
  EXPECT_NE(slurp(err).find(recorded + ": /: the recorded run is of scenario 'paper_scenario2', "
                            "not of 'paper_scenario1'"), std::string::npos) << slurp(err);
  EXPECT_EQ(run("simulate " + scn2 + " --set planner.control_period_s=0.2 --replay " + recorded,
                "/dev/null", err), 2);
  EXPECT_NE(slurp(err).find("planner.control_period_s = 0.2 s"), std::string::npos) << slurp(err);
  EXPECT_EQ(run("simulate " + scn2 + " --replay " + dir.string() + "/merge_cli_no_such_run.json",
                "/dev/null", err), 2);
  EXPECT_NE(slurp(err).find("merge_cli_no_such_run.json: /: cannot open"), std::string::npos)
      << slurp(err);
  EXPECT_FALSE(std::filesystem::exists(replayed));
  for (const std::string& f : {recorded, err}) std::filesystem::remove(f);
}

TEST(Cli, SimulateWritesRunAndBatchSweeps) {
  if (!std::filesystem::exists(kBin)) GTEST_SKIP();
  const auto dir = std::filesystem::temp_directory_path();
  const std::string csv = dir / "merge_cli_run.csv";
  EXPECT_EQ(run("simulate " + kScn + "paper_scenario1.json --planner idm --out " + csv), 0);
  EXPECT_EQ(slurp(csv).rfind("t_s,a_mps2,v_mps,l_m", 0), 0u);
  const std::string sum = dir / "merge_cli_sum.json";
  EXPECT_EQ(run("batch " + kScn + "empty_road.json --planner both --set sim.duration_s=3,4" + kCoarse +
                " --out " + sum),
            0);
  const std::string t = slurp(sum);
  EXPECT_NE(t.find("sim.duration_s=4"), std::string::npos);
  EXPECT_NE(t.find("\"idm\""), std::string::npos);
  std::filesystem::remove(csv);
  std::filesystem::remove(sum);
}
