// The "traffic" block: defaults, every field read, refusals naming file, pointer and reason.
#include <gtest/gtest.h>

#include "merge/scenario/traffic_io.hpp"

using namespace merge::scenario;
using nlohmann::json;

namespace {

void expect_error(const json& j, const std::string& pointer, const std::string& why) {
  try {
    traffic_from_json(j, "/traffic", "road.json");
    FAIL() << "accepted, expected an error at " << pointer;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "road.json");
    EXPECT_EQ(e.pointer(), pointer) << e.what();
    EXPECT_NE(e.reason().find(why), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(TrafficIo, AnEmptyBlockIsTheInternalEngineWithDefaults) {
  const TrafficSpec t = traffic_from_json(json::object(), "/traffic");
  EXPECT_EQ(t.engine, TrafficEngine::kInternal);
  EXPECT_EQ(t.main_lanes, 2);
  ASSERT_EQ(t.lane_flows_vph.size(), 2u);
  EXPECT_EQ(t.total_flow_vph(), 1200.0);
  EXPECT_EQ(t.car_following.model, CarFollowModel::kIdm);
  EXPECT_EQ(t.seed, 1);
}

TEST(TrafficIo, ReadsEveryField) {
  const json j = {{"engine", "sumo"},
                  {"main_lanes", 3},
                  {"flow_vph", 1500},
                  {"arrivals", "random"},
                  {"speed", {{"min_mps", 20}, {"max_mps", 30}}},
                  {"car_following", {{"model", "krauss"}, {"sigma", 0.2}, {"tau_s", 1.2}}},
                  {"cooperative", {{"enabled", true}, {"time_gap_s", 2.0}}},
                  {"seed", 42},
                  {"warmup_s", 30},
                  {"step_s", 0.05}};
  const TrafficSpec t = traffic_from_json(j, "/traffic");
  EXPECT_EQ(t.engine, TrafficEngine::kSumo);
  EXPECT_EQ(t.lane_flows_vph, (std::vector<double>{500, 500, 500}));
  EXPECT_EQ(t.arrivals, Arrivals::kRandom);
  // min/max only: centred between them, a quarter of the range as deviation.
  EXPECT_EQ(t.speed.mean_mps, 25.0);
  EXPECT_EQ(t.speed.dev_mps, 2.5);
  EXPECT_EQ(t.car_following.model, CarFollowModel::kKrauss);
  EXPECT_EQ(t.car_following.sigma, 0.2);
  EXPECT_EQ(t.car_following.tau_s, 1.2);
  EXPECT_TRUE(t.cooperation.enabled);
  EXPECT_EQ(t.cooperation.time_gap_s, 2.0);
  EXPECT_EQ(t.seed, 42);
  EXPECT_EQ(t.warmup_s, 30.0);
  EXPECT_EQ(t.step_s, 0.05);
}

TEST(TrafficIo, MeanAndDeviationGiveBoundsThreeDeviationsOut) {
  const TrafficSpec t = traffic_from_json({{"speed", {{"mean_mps", 20}, {"dev_mps", 4}}}}, "/traffic");
  EXPECT_EQ(t.speed.min_mps, 8.0);
  EXPECT_EQ(t.speed.max_mps, 32.0);
  const TrafficSpec u = traffic_from_json({{"speed", {{"mean_mps", 5}, {"dev_mps", 4}}}}, "/traffic");
  EXPECT_EQ(u.speed.min_mps, 0.0);  // never negative
}

TEST(TrafficIo, RoundTrip) {
  const json j = {{"engine", "sumo"}, {"lane_flows_vph", {800, 400}}, {"cooperative", true},
                  {"car_following", {{"model", "krauss"}}}};
  const TrafficSpec t = traffic_from_json(j, "/traffic");
  EXPECT_EQ(t.lane_flows_vph, (std::vector<double>{800, 400}));
  EXPECT_TRUE(t.cooperation.enabled);
  const TrafficSpec u = traffic_from_json(traffic_to_json(t), "/traffic");
  EXPECT_TRUE(t == u);
  EXPECT_EQ(traffic_to_json(u), traffic_to_json(t));
}

TEST(TrafficIo, Refusals) {
  expect_error({{"engine", "vissim"}}, "/traffic/engine", "\"internal\" or \"sumo\"");
  expect_error({{"flow", 1200}}, "/traffic/flow", "unknown field");
  expect_error({{"flow_vph", -1}}, "/traffic/flow_vph", ">= 0");
  expect_error({{"flow_vph", 1}, {"lane_flows_vph", {1, 1}}}, "/traffic/flow_vph", "not both");
  expect_error({{"lane_flows_vph", {1, 2, 3}}}, "/traffic/lane_flows_vph", "one flow a main lane");
  expect_error({{"lane_flows_vph", {1, "x"}}}, "/traffic/lane_flows_vph/1", "must be a number");
  expect_error({{"arrivals", "random"}, {"lane_flows_vph", {4000, 0}}}, "/traffic/lane_flows_vph/0", "3600");
  expect_error({{"main_lanes", 0}}, "/traffic/main_lanes", "[1, 8]");
  expect_error({{"main_lanes", 2.5}}, "/traffic/main_lanes", "integer");
  expect_error({{"speed", {{"dev_mps", 1}}}}, "/traffic/speed", "give mean_mps");
  expect_error({{"speed", {{"min_mps", 1}}}}, "/traffic/speed/max_mps", "go together");
  expect_error({{"speed", {{"mean_mps", 40}, {"min_mps", 10}, {"max_mps", 30}}}}, "/traffic/speed/mean_mps", "[min_mps, max_mps]");
  expect_error({{"speed", {{"mean_mps", 0}}}}, "/traffic/speed/mean_mps", "> 0");
  expect_error({{"car_following", {{"model", "idm"}, {"sigma", 0.5}}}}, "/traffic/car_following/sigma", "unknown field");
  expect_error({{"car_following", {{"model", "krauss"}, {"delta", 4}}}}, "/traffic/car_following/delta", "unknown field");
  expect_error({{"car_following", {{"decel_mps2", 5}, {"emergency_decel_mps2", 4}}}}, "/traffic/car_following/emergency_decel_mps2", ">= decel_mps2");
  expect_error({{"car_following", {{"model", "krauss"}, {"sigma", 1.5}}}}, "/traffic/car_following/sigma", "[0, 1]");
  expect_error({{"car_following", {{"tau_s", 0}}}}, "/traffic/car_following/tau_s", "> 0");
  expect_error({{"cooperative", {{"enabled", 1}}}}, "/traffic/cooperative/enabled", "true or false");
  expect_error({{"cooperative", {{"max_decel_mps2", 0}}}}, "/traffic/cooperative/max_decel_mps2", "> 0");
  expect_error({{"seed", -1}}, "/traffic/seed", "[0, 2147483647]");
  expect_error({{"seed", 1e30}}, "/traffic/seed", "integer");
  expect_error({{"seed", 18446744073709551615ULL}}, "/traffic/seed", "[0, 2147483647]");
  expect_error({{"warmup_s", -1}}, "/traffic/warmup_s", ">= 0");
  expect_error({{"step_s", 0}}, "/traffic/step_s", "(0, 1]");
  expect_error(json::array(), "/traffic", "must be an object");
  expect_error({{"speed", 3}}, "/traffic/speed", "must be an object");
}
