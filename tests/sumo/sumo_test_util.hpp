#pragma once
// Shared by the SUMO tests: the skip when built without SUMO, a private cache folder, scenarios.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "merge/scenario/scenario_io.hpp"
#include "merge/scenario/traffic.hpp"
#include "merge/sumo/episode.hpp"
#include "merge/sumo/road_network.hpp"

#ifdef MERGE_TEST_WITH_SUMO
#define MERGE_REQUIRE_SUMO() (void)0
#else
#define MERGE_REQUIRE_SUMO() \
  GTEST_SKIP() << "built without SUMO (install sumo and sumo-tools, then configure again)"
#endif

namespace merge::sumo_test {

/// One cache folder for the whole test program (networks are reused between tests, as in use).
inline std::filesystem::path cache_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::path(MERGE_BINARY_DIR) / "tests" / "sumo-cache";
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline scenario::Scenario paper_scenario(int n) {
  return scenario::load_scenario(std::string(MERGE_SOURCE_DIR) + "/scenarios/paper_scenario" +
                                 std::to_string(n) + ".json");
}

/// SUMO traffic at `flow_vph` on two lanes, no randomness in the drivers beyond the seed.
inline scenario::TrafficSpec sumo_traffic(double flow_vph, std::int64_t seed) {
  scenario::TrafficSpec t;
  t.engine = scenario::TrafficEngine::kSumo;
  t.lane_flows_vph = {flow_vph / 2, flow_vph / 2};
  t.seed = seed;
  t.warmup_s = 60;
  return t;
}

/// The road of the generation tests: merge section 200..550 m, two main lanes, ramp from -50 m.
inline sumo::RoadGeometry test_road(dmdp::SpeedLimit ramp_limit, double main_start_m,
                                    double main_end_m) {
  sumo::RoadGeometry g;
  g.merge_start_m = 200;
  g.lane_end_m = 550;
  g.target_speed_mps = 27.78;
  g.ramp_limit = std::move(ramp_limit);
  g.main_lanes = 2;
  g.ramp_start_m = -50;
  g.main_start_m = main_start_m;
  g.main_end_m = main_end_m;
  return g;
}

/// Paper scenario 1 with one target-lane vehicle (v1) and the ego both at 20 m/s.
inline scenario::Scenario ego_and_one_vehicle(double ego_l_m, double vehicle_l_m) {
  scenario::Scenario s = paper_scenario(1);
  s.vehicles.resize(1);
  s.vehicles[0].l_m = vehicle_l_m;
  s.vehicles[0].v_mps = 20.0;
  s.ego.l_m = ego_l_m;
  s.ego.v_mps = 20.0;
  return s;
}

inline sumo::EpisodeFiles files() {
  sumo::EpisodeFiles f;
  f.cache_dir = cache_dir();
  return f;
}

}  // namespace merge::sumo_test
