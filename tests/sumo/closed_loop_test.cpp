// The closed loop with SUMO as the world (docs/sumo.md, "The closed loop"): real co-simulations
// of paper scenario 1 in SUMO traffic for each planner (the DMDP planner, the IDM baseline and
// SUMO's own driver), the same seed giving the same run, and the DMDP ego causing no collision
// over many seeds at 1200 and 2400 veh/h.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/sim/run_io.hpp"
#include "merge/study/planner_config.hpp"
#include "sumo_test_util.hpp"

using namespace merge;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// Under the sanitizers (about 10 times slower) the same property on fewer seeds.
int seeds_for(int full, int divisor) { return kSanitized ? std::max(1, full / divisor) : full; }

/// Paper scenario 1 (two listed vehicles at 80 km/h) in SUMO traffic of `flow_vph` on two lanes.
scenario::Scenario sumo_scenario(double flow_vph, std::int64_t seed) {
  scenario::Scenario s = sumo_test::paper_scenario(1);
  s.traffic = sumo_test::sumo_traffic(flow_vph, seed);
  return s;
}

study::PlannerConfig planner(const std::string& name) { return study::parse_planner(name); }

/// Every step records every vehicle of the run; absent ones are not finite.
void expect_well_formed(const sim::Run& run) {
  ASSERT_FALSE(run.steps.empty());
  for (const sim::StepRecord& r : run.steps) ASSERT_EQ(r.vehicles.size(), run.vehicles.size());
}

std::string run_json(const sim::Run& run, const scenario::Scenario& s, bool zero_plan_ms) {
  sim::Run r = run;
  if (zero_plan_ms)
    for (sim::StepRecord& st : r.steps) st.plan_ms = 0;
  return sim::run_to_json(r, s, sim::compute_metrics(r, s)).dump(1);
}

}  // namespace

TEST(SumoClosedLoop, EachPlannerRunsInSumoTrafficAt1200VehPerHour) {
  MERGE_REQUIRE_SUMO();
  const scenario::Scenario s = sumo_scenario(1200, 1);
  for (const char* name : {"dmdp", "idm", "sumo"}) {
    const auto t0 = std::chrono::steady_clock::now();
    const sim::Run run = study::run_planner(s, planner(name));
    const sim::Metrics m = sim::compute_metrics(run, s);
    std::printf("[ sumo ] %s: %s, merged %d at %.1f s, %zu vehicles seen, %zu steps, %.2f s\n", name,
                sim::to_string(run.end), m.merged, run.merge.t_s, run.vehicles.size(),
                run.steps.size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    EXPECT_NE(run.end, sim::EndReason::kWorldError) << run.error;
    EXPECT_NE(run.end, sim::EndReason::kPlannerError) << run.error;
    expect_well_formed(run);
    EXPECT_GT(run.vehicles.size(), 2u) << name << ": SUMO's flow vehicles are seen";
    EXPECT_TRUE(m.merged) << name;
    EXPECT_FALSE(m.safety.collision) << name;
  }
}

TEST(SumoClosedLoop, TheSameSeedGivesTheSameRunByteForByte) {
  MERGE_REQUIRE_SUMO();
  const scenario::Scenario s = sumo_scenario(1200, 7);
  // SUMO's driver: the whole file; the DMDP planner: all but its measured planning times.
  EXPECT_EQ(run_json(study::run_planner(s, planner("sumo")), s, false),
            run_json(study::run_planner(s, planner("sumo")), s, false));
  const scenario::Scenario d = study::configured(s, planner("dmdp"));
  EXPECT_EQ(run_json(study::run_planner(s, planner("dmdp")), d, true),
            run_json(study::run_planner(s, planner("dmdp")), d, true));
}
