// Scenario files: round trip, validation messages (file, JSON pointer, reason), unknown fields,
// and every shipped scenario loads.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "merge/scenario/scenario_io.hpp"

using namespace merge;
using nlohmann::json;

namespace {
const std::string kDir = std::string(MERGE_SOURCE_DIR) + "/scenarios/";

json base() {
  std::ifstream in(kDir + "paper_scenario2.json");
  return json::parse(in);
}

// Expects scenario_from_json to refuse j with exactly this pointer and a reason containing `why`.
void expect_error(const json& j, const std::string& pointer, const std::string& why) {
  try {
    scenario::scenario_from_json(j, "test.json");
    FAIL() << "accepted, expected an error at " << pointer;
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.file(), "test.json");
    EXPECT_EQ(e.pointer(), pointer) << e.what();
    EXPECT_NE(e.reason().find(why), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()), "test.json: " + pointer + ": " + e.reason());
  }
}
}  // namespace

TEST(ScenarioIo, EveryShippedScenarioLoadsAndHasADescription) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(kDir)) {
    if (e.path().extension() != ".json") continue;
    const auto s = scenario::load_scenario(e.path());
    EXPECT_FALSE(s.description.empty()) << e.path();
    EXPECT_EQ(s.name, e.path().stem().string());
    ++n;
  }
  EXPECT_GE(n, 7);
}

TEST(ScenarioIo, RoundTrip) {
  const auto s = scenario::scenario_from_json(base(), "a");
  const auto path = std::filesystem::temp_directory_path() / "merge_roundtrip_test.json";
  scenario::save_scenario(s, path);
  const auto t = scenario::load_scenario(path);
  EXPECT_TRUE(s == t);
  EXPECT_EQ(t.vehicles.size(), 3u);
  EXPECT_EQ(t.vehicles[1].behaviour.kind, scenario::BehaviourKind::kScripted);
  EXPECT_DOUBLE_EQ(t.vehicles[1].behaviour.changes[0].v_mps, 95.0 / 3.6);
  EXPECT_EQ(t.planner.lattice.horizon_steps, 20);
  EXPECT_DOUBLE_EQ(t.planner.lattice.thinning.cell_m, 0.5);
  // Headway zones and an exact lattice round-trip too.
  json j = base();
  j["vehicles"][0]["zones"] = {{"type", "headway"},
                               {"prohibited", {{"standstill_m", 3}, {"time_gap_s", 0.5}}},
                               {"caution", {{"standstill_m", 6}, {"time_gap_s", 1.2}}}};
  j["planner"]["lattice"]["thinning"] = "exact";
  const auto u = scenario::scenario_from_json(j, "b");
  EXPECT_EQ(u.planner.lattice.thinning.factor, 1);
  EXPECT_EQ(u.planner.lattice.thinning.cell_m, 0.0);
  EXPECT_EQ(u.vehicles[0].zones.kind, scenario::ZoneKind::kHeadway);
  scenario::save_scenario(u, path);
  EXPECT_TRUE(scenario::load_scenario(path) == u);
  std::filesystem::remove(path);
}

TEST(ScenarioIo, UnknownFieldsAreRefused) {
  json j = base();
  j["vehicels"] = json::array();
  expect_error(j, "/vehicels", "unknown field");
  j = base();
  j["planner"]["lattice"]["dj"] = 1;
  expect_error(j, "/planner/lattice/dj", "unknown field");
  j = base();
  j["vehicles"][1]["behaviour"]["changes"][0]["speed"] = 1;
  expect_error(j, "/vehicles/1/behaviour/changes/0/speed", "unknown field");
}

TEST(ScenarioIo, ValidationErrorsNameFilePointerAndReason) {
  json j = base();
  j["vehicles"][1]["v_mps"] = -3;
  expect_error(j, "/vehicles/1/v_mps", ">= 0");
  j = base();
  j["vehicles"][0]["l_m"] = "far";
  expect_error(j, "/vehicles/0/l_m", "must be a number");
  j = base();
  j["road"].erase("lane_end_m");
  expect_error(j, "/road/lane_end_m", "missing");
  j = base();
  j["road"]["lane_end_m"] = 100;
  expect_error(j, "/road/lane_end_m", "merge_start_m");
  j = base();
  j["version"] = 7;
  expect_error(j, "/version", "unsupported");
  j = base();
  j["speed_limit"][0]["v_mps"] = -1;
  expect_error(j, "/speed_limit/0/v_mps", ">= 0");
  j = base();
  j["speed_limit"].push_back({{"l_m", -5}, {"v_mps", 10}});
  expect_error(j, "/speed_limit/1/l_m", "strictly increasing");
  j = base();
  j["vehicles"][2]["id"] = "v1";
  expect_error(j, "/vehicles/2/id", "duplicate");
  j = base();  // a start above the ramp's limit at the ego's position: a prohibited state
  j["speed_limit"][0]["v_mps"] = 19.9;  // the ego starts at 20 m/s
  expect_error(j, "/ego/v_mps", "speed limit at the ego's position");
  expect_error(j, "/ego/v_mps", "= 19.9 m/s (71.64 km/h), got 20 m/s (72 km/h;");  // both units
  j = base();
  j["vehicles"][0]["zones"]["pr_m"] = -50;
  expect_error(j, "/vehicles/0/zones/pr_m", "cr_m");
  j = base();
  j["vehicles"][0]["zones"]["type"] = "boxes";
  expect_error(j, "/vehicles/0/zones/type", "offsets");
  j = base();
  j["vehicles"][1]["behaviour"]["changes"][0]["a_mps2"] = 0;
  expect_error(j, "/vehicles/1/behaviour/changes/0/a_mps2", "> 0");
  j = base();
  j["planner"]["lattice"]["gamma"] = 1.5;
  expect_error(j, "/planner/lattice/gamma", "gamma");
  j = base();
  j["planner"]["lattice"]["horizon_s"] = 10.2;
  expect_error(j, "/planner/lattice/horizon_s", "whole number");
  j = base();
  j["planner"]["lattice"]["horizon_steps"] = 20;
  expect_error(j, "/planner/lattice/horizon_s", "not both");
  j = base();
  j["planner"]["lattice"]["thinning"] = {{"factor", 2}, {"cell_m", 0.5}};
  expect_error(j, "/planner/lattice/thinning", "exactly one");
  j = base();
  j["planner"]["lattice"]["threads"] = 1.5;
  expect_error(j, "/planner/lattice/threads", "integer");
  j = base();
  j["planner"]["control_period_s"] = 0;
  expect_error(j, "/planner/control_period_s", "> 0");
  j = base();
  j["idm"]["comfort_decel_mps2"] = -1;
  expect_error(j, "/idm/comfort_decel_mps2", "> 0");
  j = base();
  j["sim"]["duration_s"] = 0;
  expect_error(j, "/sim/duration_s", "> 0");
  j = base();
  j["ego"]["v_mps"] = 50;
  expect_error(j, "/ego/v_mps", "must be <= planner v_cap_mps = 35 m/s (126 km/h), got 50 m/s (180 km/h)");
  j = base();
  j["road"]["merge_by_m"] = 10000;
  expect_error(j, "/road/merge_by_m", "merge_start_m");
}

TEST(ScenarioIo, EgoAboveTheSpeedCapNamesTheCapAndBothSpeeds) {
  json j = base();
  j["ego"]["v_mps"] = 50;
  try {
    scenario::scenario_from_json(j, "test.json");
    FAIL() << "accepted an ego above the planner's speed cap";
  } catch (const scenario::ScenarioError& e) {
    ASSERT_TRUE(e.bound().has_value()) << e.what();
    EXPECT_EQ(e.bound()->pointer, "/planner/lattice/v_cap_mps");
    EXPECT_EQ(e.bound()->limit_mps, 35.0);
    EXPECT_EQ(e.bound()->got_mps, 50.0);
  }
  j = base();
  j["ego"]["length_m"] = 0;  // other refusals name no speed bound
  try {
    scenario::scenario_from_json(j, "test.json");
    FAIL() << "accepted a zero length";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_FALSE(e.bound().has_value()) << e.what();
  }
}

TEST(ScenarioIo, FileErrors) {
  try {
    scenario::load_scenario("/nonexistent/x.json");
    FAIL();
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/x.json");
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
  }
  const auto path = std::filesystem::temp_directory_path() / "merge_bad_json_test.json";
  { std::ofstream(path) << "{ \"version\": 1, "; }
  try {
    scenario::load_scenario(path);
    FAIL();
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_NE(e.reason().find("not valid JSON"), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(ScenarioIo, HeadwayZones) {
  scenario::ZoneSpec z;
  z.kind = scenario::ZoneKind::kHeadway;
  z.prohibited = {3.0, 0.5};
  z.caution = {6.0, 1.2};
  const auto o = scenario::zone_offsets(z, 10.0, 4.0, 5.0);
  EXPECT_DOUBLE_EQ(o.pr_m, -4.0 - 8.0);   // ego behind: gap (p - 4) - l >= 3 + 0.5*10
  EXPECT_DOUBLE_EQ(o.cr_m, -4.0 - 18.0);  // 6 + 1.2*10
  EXPECT_DOUBLE_EQ(o.pf_m, 5.0 + 8.0);    // ego ahead: gap (l - 5) - p >= 8
  EXPECT_DOUBLE_EQ(o.cf_m, 5.0 + 18.0);
}
