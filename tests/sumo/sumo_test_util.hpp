#pragma once
// Shared by the SUMO tests: the skip when built without SUMO, a private cache folder, scenarios.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "merge/scenario/scenario_io.hpp"
#include "merge/scenario/traffic.hpp"
#include "merge/sumo/episode.hpp"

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

inline sumo::EpisodeFiles files() {
  sumo::EpisodeFiles f;
  f.cache_dir = cache_dir();
  return f;
}

}  // namespace merge::sumo_test
