// The closed loop with SUMO as the world (docs/sumo.md, "The closed loop"): real co-simulations
// of paper scenario 1 in SUMO traffic for each planner (the DMDP planner, the IDM baseline and
// SUMO's own driver), the same seed giving the same run, and the DMDP ego causing no collision
// over many seeds at 1200 and 2400 veh/h.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/sim/run_io.hpp"
#include "merge/study/planner_config.hpp"
#include "merge/study/scenario_generator.hpp"
#include "../sanitizers.hpp"
#include "sumo_test_util.hpp"

using namespace merge;

namespace {

// Under the sanitizers the same property on fewer seeds (tests/sanitizers.hpp).
int seeds_for(int full, int divisor) { return test::count_for(full, divisor); }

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

/// The DMDP ego on the coarse grid (docs/safety.md), so that many seeds fit the test's time.
scenario::Scenario coarse(scenario::Scenario s) {
  s.planner.lattice = study::reference_grid("coarse", s.planner.lattice.threads);
  return s;
}

/// `seeds` runs of the DMDP ego at `flow_vph`: none may end in a collision the ego caused, none
/// may fail to run.
void expect_no_collision_caused_by_the_ego(double flow_vph, int seeds) {
  const auto t0 = std::chrono::steady_clock::now();
  int merged = 0, collisions = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const scenario::Scenario s = coarse(sumo_scenario(flow_vph, seed));
    const sim::Run run = study::run_planner(s, planner("dmdp"));
    ASSERT_NE(run.end, sim::EndReason::kWorldError) << "seed " << seed << ": " << run.error;
    ASSERT_NE(run.end, sim::EndReason::kPlannerError) << "seed " << seed << ": " << run.error;
    const sim::Metrics m = sim::compute_metrics(run, s);
    EXPECT_FALSE(m.safety.collision && m.safety.ego_at_fault) << "seed " << seed;
    EXPECT_FALSE(m.lane_end_violation) << "seed " << seed;
    merged += m.merged;
    collisions += m.safety.collision;
  }
  std::printf("[ sumo ] DMDP (coarse grid) at %.0f veh/h: %d seeds, %d merged, %d collisions, %.1f s\n",
              flow_vph, seeds, merged, collisions,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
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
  // The DMDP ego on the shipped grid R1 (under the sanitizers on the coarse grid).
  const scenario::Scenario r1 = sumo_scenario(1200, 1);
  const scenario::Scenario s = test::kSanitized ? coarse(r1) : r1;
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
  const scenario::Scenario c = coarse(s);
  const scenario::Scenario d = study::configured(c, planner("dmdp"));
  EXPECT_EQ(run_json(study::run_planner(c, planner("dmdp")), d, true),
            run_json(study::run_planner(c, planner("dmdp")), d, true));
}

TEST(SumoClosedLoop, TheDmdpEgoCausesNoCollisionOver50SeedsAt1200VehPerHour) {
  MERGE_REQUIRE_SUMO();
  expect_no_collision_caused_by_the_ego(1200, seeds_for(50, 10));
}

TEST(SumoClosedLoop, TheDmdpEgoCausesNoCollisionOver50SeedsAt2400VehPerHour) {
  MERGE_REQUIRE_SUMO();
  expect_no_collision_caused_by_the_ego(2400, seeds_for(50, 10));
}

// A SUMO run's traffic replayed without SUMO (merge/sim/replay_world.hpp): the replayed run sees
// exactly the recorded samples at every step. The IDM ego holds its acceleration over a period,
// which SUMO's ballistic update executes exactly, so its replayed run is the SUMO run up to
// SUMO's rounding of positions; the DMDP ego's constant-jerk periods differ from SUMO's by the
// trapezoid rule (docs/sumo.md), so only its traffic is compared.
TEST(SumoClosedLoop, ASumoRunReplayedWithoutSumoSeesTheRecordedTraffic) {
  MERGE_REQUIRE_SUMO();
  scenario::Scenario s = coarse(sumo_scenario(1200, 3));
  s.sim.duration_s = 20;
  for (const char* name : {"idm", "dmdp"}) {
    SCOPED_TRACE(name);
    const sim::Run recorded = study::run_planner(s, planner(name));
    ASSERT_FALSE(recorded.failed()) << recorded.error;
    ASSERT_GT(recorded.vehicles.size(), 2u);
    const sim::Run replayed = study::run_replay(s, planner(name), recorded);
    ASSERT_FALSE(replayed.failed()) << replayed.error;
    ASSERT_EQ(replayed.vehicles.size(), recorded.vehicles.size());
    for (std::size_t i = 0; i < recorded.vehicles.size(); ++i)
      EXPECT_EQ(replayed.vehicles[i].id, recorded.vehicles[i].id);
    ASSERT_LE(replayed.steps.size(), recorded.steps.size());
    for (std::size_t k = 0; k < replayed.steps.size(); ++k)
      for (std::size_t i = 0; i < recorded.vehicles.size(); ++i) {
        const sim::VehicleSample& a = recorded.steps[k].vehicles[i];
        const sim::VehicleSample& b = replayed.steps[k].vehicles[i];
        ASSERT_EQ(sim::on_road(a), sim::on_road(b)) << "step " << k << ", vehicle " << i;
        if (!sim::on_road(a)) continue;
        ASSERT_EQ(a.l_m, b.l_m) << "step " << k << ", vehicle " << i;
        ASSERT_EQ(a.v_mps, b.v_mps) << "step " << k << ", vehicle " << i;
      }
    if (std::string(name) != "idm") continue;
    ASSERT_EQ(replayed.steps.size(), recorded.steps.size());
    EXPECT_EQ(replayed.merge.step, recorded.merge.step);
    for (std::size_t k = 0; k < recorded.steps.size(); ++k) {
      EXPECT_NEAR(replayed.steps[k].l_m, recorded.steps[k].l_m, 1e-4) << "step " << k;
      EXPECT_NEAR(replayed.steps[k].v_mps, recorded.steps[k].v_mps, 1e-4) << "step " << k;
    }
  }
  // The recording of another scenario is refused, naming both.
  scenario::Scenario other = s;
  other.name = "not the recorded one";
  const sim::Run recorded = study::run_planner(s, planner("idm"));
  EXPECT_THROW(study::run_replay(other, planner("idm"), recorded), std::invalid_argument);
}

// Every scenario kept in tests/data/sumo (failures found once, each on its own grid) runs with
// each planner: SUMO places its vehicles, no collision, no lane-end stop.
TEST(SumoClosedLoop, RegressionScenariosRun) {
  MERGE_REQUIRE_SUMO();
  const std::filesystem::path dir = std::string(MERGE_SOURCE_DIR) + "/tests/data/sumo";
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    ++files;
    const scenario::Scenario s = scenario::load_scenario(e.path());
    for (const char* name : {"dmdp", "idm", "sumo"}) {
      const sim::Run run = study::run_planner(s, planner(name));
      EXPECT_NE(run.end, sim::EndReason::kWorldError) << e.path() << " " << name << ": " << run.error;
      const sim::Metrics m = sim::compute_metrics(run, s);
      EXPECT_FALSE(m.safety.collision) << e.path() << " " << name;
      EXPECT_FALSE(m.lane_end_violation) << e.path() << " " << name;
    }
  }
  EXPECT_GT(files, 0);
}
