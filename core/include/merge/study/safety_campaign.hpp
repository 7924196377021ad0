#pragma once
// Safety and liveness campaigns (docs/safety.md): many generated scenarios (scenario_generator.hpp)
// run in closed loop by the chosen planners, with the property checked on every run and the
// surrogate measures summed up. `merge-studio safety` prints the tables; the tests assert them.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "merge/sim/metrics.hpp"
#include "merge/sim/simulator.hpp"
#include "merge/study/planner_config.hpp"
#include "merge/study/scenario_generator.hpp"

namespace merge::study {

struct CampaignOptions {
  std::string grid = "R1";          // reference_grid()
  int runs = 100;                   // scenarios
  std::uint64_t first_seed = 1;     // scenario i has seed first_seed + i
  GeneratorOptions generator;       // its grid is replaced by `grid`
  std::vector<PlannerConfig> planners{PlannerConfig{}};
  int jobs = 2;                     // scenarios run at once (each plan on one thread)
  bool initial_feasibility = true;  // also plan the first step of the paper and the safe problems
};

/// One run of one planner on one scenario.
struct RunOutcome {
  std::uint64_t seed = 0;
  int planner = 0;                  // index into CampaignOptions::planners
  sim::Metrics metrics;
};

/// One generated scenario and its runs.
struct ScenarioOutcome {
  GeneratedScenario generated;
  bool paper_first_plan_feasible = false;  // the paper's problem at t = 0 has a safe plan
  bool safe_first_plan_feasible = false;   // the safe model's problem at t = 0 has one
  std::vector<RunOutcome> runs;            // one per planner
};

/// The totals of one planner over a campaign.
struct PlannerSummary {
  std::string label;
  int runs = 0, unsafe = 0;
  int prohibited_before_merge = 0, lane_end = 0, collisions = 0, ego_at_fault = 0;
  int prohibited_after_merge = 0;  // runs too close after the merge (no contact)
  int merged = 0;
  double merge_time_sum_s = 0;     // over the merged runs
  double min_ttc_s = NAN, min_rss_margin_front_m = NAN, min_rss_margin_rear_m = NAN;
  double max_drac_mps2 = NAN;
  double rms_jerk_sum = 0;         // over every run
  double max_speed_excess_mps = 0; // largest v - v_max(l) of any run
  double plan_ms_sum = 0;          // DMDP: the per-plan times of every run, summed
  long plans = 0;                  // and counted
  double mean_plan_ms() const { return plans ? plan_ms_sum / static_cast<double>(plans) : NAN; }
  int runs_with_relaxed = 0, runs_with_backup = 0, runs_with_nominal = 0, runs_with_unverified = 0,
      runs_with_braking = 0;
  int runs_with_fallbacks = 0;     // an infeasible plan at some step
  double merge_rate() const { return runs ? static_cast<double>(merged) / runs : 0.0; }
  double mean_merge_time_s() const { return merged ? merge_time_sum_s / merged : NAN; }
};

struct CampaignResult {
  std::vector<ScenarioOutcome> scenarios;  // in seed order
  std::vector<PlannerSummary> summaries;   // one per planner
  int paper_first_plan_infeasible = 0;
  int safe_first_plan_infeasible = 0;
  double wall_s = 0;
};

/// Runs the campaign; `progress(done, total)` is called from the calling thread.
CampaignResult run_campaign(const CampaignOptions& options,
                            const std::function<void(int, int)>& progress = {});

/// The summary as a Markdown table (one row a planner).
std::string summary_markdown(const CampaignResult& r);

}  // namespace merge::study
