// Saving in the layout of the original file: unchanged files are rewritten byte for byte, one
// edited field changes one line, omitted fields stay omitted, horizon_s stays horizon_s, and the
// text always loads back to the edited scenario.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "merge/scenario/scenario_io.hpp"
#include "merge/scenario/scenario_layout.hpp"

using namespace merge::scenario;

namespace {

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Scenario parse(const std::string& text) { return scenario_from_json(nlohmann::json::parse(text)); }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

// The lines of b that differ from a, when both have the same number of lines; -1 otherwise.
int changed_lines(const std::string& a, const std::string& b) {
  const auto la = lines(a), lb = lines(b);
  if (la.size() != lb.size()) return -1;
  int n = 0;
  for (std::size_t i = 0; i < la.size(); ++i) n += la[i] != lb[i];
  return n;
}

// A small file that leaves most fields out and writes the horizon in seconds.
const char* kMinimal = R"({
  "version": 2,
  "name": "minimal",
  "description": "A file that leaves most fields out.",
  "road": {"merge_start_m": 200, "merge_by_m": 250, "lane_end_m": 550, "target_lane_speed_limit_mps": 27.78},
  "speed_limit": [{"l_m": 0, "v_mps": 27.78}],
  "ego": {"l_m": 0, "v_mps": 20},
  "vehicles": [{"id": "v1", "l_m": 50, "v_mps": 22}],
  "planner": {"lattice": {"dt_s": 0.5, "horizon_s": 10}}
})";

}  // namespace

TEST(ScenarioLayout, UnchangedShippedFilesAreRewrittenByteForByte) {
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(MERGE_SOURCE_DIR) + "/scenarios")) {
    if (e.path().extension() != ".json") continue;
    const std::string text = read_text(e.path());
    EXPECT_EQ(scenario_text_like(parse(text), text), text) << e.path();
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

TEST(ScenarioLayout, OneEditedFieldChangesOneLine) {
  const std::string text = read_text(std::string(MERGE_SOURCE_DIR) + "/scenarios/paper_scenario2.json");
  Scenario s = parse(text);
  s.vehicles[1].v_mps = 25.0;
  const std::string out = scenario_text_like(s, text);
  EXPECT_EQ(changed_lines(text, out), 1);
  EXPECT_NE(out.find("\"v_mps\": 25.0"), std::string::npos);
  EXPECT_TRUE(parse(out) == s);
}

TEST(ScenarioLayout, OmittedFieldsStayOmittedUntilTheyChange) {
  Scenario s = parse(kMinimal);
  s.ego.v_mps = 21;
  std::string out = scenario_text_like(s, kMinimal);
  nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_FALSE(j.contains("idm"));
  EXPECT_FALSE(j.contains("sim"));
  EXPECT_FALSE(j["ego"].contains("a_mps2"));
  EXPECT_EQ(j["ego"]["v_mps"], 21);
  EXPECT_TRUE(j["ego"]["l_m"].is_number_integer());  // written as the file wrote it
  EXPECT_TRUE(parse(out) == s);

  s.idm.time_gap_s = 2.5;  // a field the file left out, now changed: only it is added
  out = scenario_text_like(s, kMinimal);
  j = nlohmann::json::parse(out);
  ASSERT_TRUE(j.contains("idm"));
  EXPECT_EQ(j["idm"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["idm"]["time_gap_s"].get<double>(), 2.5);
  EXPECT_TRUE(parse(out) == s);
}

TEST(ScenarioLayout, HorizonInSecondsStaysInSeconds) {
  Scenario s = parse(kMinimal);
  ASSERT_EQ(s.planner.lattice.horizon_steps, 20);
  s.planner.lattice.dt_s = 0.25;
  s.planner.lattice.horizon_steps = 30;  // 7.5 s
  const std::string out = scenario_text_like(s, kMinimal);
  const nlohmann::json lat = nlohmann::json::parse(out)["planner"]["lattice"];
  EXPECT_FALSE(lat.contains("horizon_steps"));
  EXPECT_DOUBLE_EQ(lat["horizon_s"].get<double>(), 7.5);
  EXPECT_TRUE(parse(out) == s);
}

TEST(ScenarioLayout, KeyOrderOfTheFileIsKept) {
  const std::string text = read_text(std::string(MERGE_SOURCE_DIR) + "/scenarios/paper_scenario1.json");
  Scenario s = parse(text);
  s.road.lane_end_m = 600;
  const auto o = nlohmann::ordered_json::parse(scenario_text_like(s, text));
  const auto want = nlohmann::ordered_json::parse(text);
  std::vector<std::string> got_keys, want_keys;
  for (auto it = o.begin(); it != o.end(); ++it) got_keys.push_back(it.key());
  for (auto it = want.begin(); it != want.end(); ++it) want_keys.push_back(it.key());
  EXPECT_EQ(got_keys, want_keys);
}

TEST(ScenarioLayout, StructuralEditsAlwaysLoadBackToTheEditedScenario) {
  const std::string text = read_text(std::string(MERGE_SOURCE_DIR) + "/scenarios/paper_scenario2.json");
  const Scenario base = parse(text);
  std::vector<Scenario> edits(5, base);
  edits[0].vehicles.erase(edits[0].vehicles.begin());  // remove the first vehicle
  edits[1].vehicles.push_back(base.vehicles[0]);       // add one
  edits[1].vehicles.back().id = "v9";
  edits[1].vehicles.back().l_m = -300;
  edits[2].vehicles[0].zones.kind = ZoneKind::kHeadway;  // a different kind of zones
  edits[3].speed_limit.points.push_back({300, 16.0});
  edits[4].vehicles[1].behaviour = {};                    // scripted -> constant
  for (std::size_t i = 0; i < edits.size(); ++i) {
    const std::string out = scenario_text_like(edits[i], text);
    EXPECT_TRUE(parse(out) == edits[i]) << "edit " << i;
  }
  EXPECT_TRUE(parse(scenario_text_like(base, "not json")) == base);  // no layout: in full
}
