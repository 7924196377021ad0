#include "merge/study/safety_campaign.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

#include "merge/dmdp/planner.hpp"
#include "merge/sim/problem_builder.hpp"

namespace merge::study {

namespace {

bool first_plan_feasible(const scenario::Scenario& s, scenario::PlannerModel model,
                         dmdp::Planner& planner) {
  scenario::Scenario c = s;
  c.planner.model = model;
  c.planner.prediction = {};
  const dmdp::PlanResult r = planner.plan(sim::initial_problem(c), c.planner.lattice);
  return r.status.ok() && r.feasible();
}

// `planner` is the worker's, kept from scenario to scenario: its memory is mapped once, not
// once a plan or a run (the same plans: docs/simulation.md).
ScenarioOutcome run_one(const CampaignOptions& o, std::uint64_t seed, dmdp::Planner& planner) {
  GeneratorOptions g = o.generator;
  g.grid = reference_grid(o.grid, 1);
  ScenarioOutcome out;
  out.generated = generate_scenario(seed, g);
  const scenario::Scenario& s = out.generated.scenario;
  if (o.initial_feasibility) {
    out.paper_first_plan_feasible = first_plan_feasible(s, scenario::PlannerModel::kPaper, planner);
    out.safe_first_plan_feasible = first_plan_feasible(s, scenario::PlannerModel::kSafe, planner);
  }
  sim::SimOptions hooks;
  hooks.dmdp_planner = &planner;
  for (std::size_t i = 0; i < o.planners.size(); ++i) {
    const sim::Run run = run_planner(s, o.planners[i], hooks);
    out.runs.push_back({seed, static_cast<int>(i), sim::compute_metrics(run, configured(s, o.planners[i]))});
  }
  return out;
}

double min_nan(double a, double b) { return std::isnan(a) || b < a ? b : a; }
double max_nan(double a, double b) { return std::isnan(a) || b > a ? b : a; }

void add(PlannerSummary& p, const sim::Metrics& m) {
  const sim::SafetyMeasures& q = m.safety;
  ++p.runs;
  p.unsafe += q.unsafe;
  p.prohibited_before_merge += q.prohibited_steps_before_merge > 0;
  p.prohibited_after_merge += q.prohibited_steps_after_merge > 0;
  p.lane_end += m.lane_end_violation;
  p.collisions += q.collision;
  p.ego_at_fault += q.collision && q.ego_at_fault;
  if (m.merged) {
    ++p.merged;
    p.merge_time_sum_s += m.merge_time_s;
  }
  if (!std::isnan(q.min_ttc_s)) p.min_ttc_s = min_nan(p.min_ttc_s, q.min_ttc_s);
  if (!std::isnan(q.min_rss_margin_front_m))
    p.min_rss_margin_front_m = min_nan(p.min_rss_margin_front_m, q.min_rss_margin_front_m);
  if (!std::isnan(q.min_rss_margin_rear_m))
    p.min_rss_margin_rear_m = min_nan(p.min_rss_margin_rear_m, q.min_rss_margin_rear_m);
  if (!std::isnan(q.max_drac_mps2)) p.max_drac_mps2 = max_nan(p.max_drac_mps2, q.max_drac_mps2);
  p.rms_jerk_sum += m.rms_jerk_mps3;
  p.max_speed_excess_mps = std::max(p.max_speed_excess_mps, m.max_speed_excess_mps);
  p.plan_ms_sum += m.plan_time.avg_ms * m.plan_time.count;
  p.plans += m.plan_time.count;
  p.runs_with_relaxed += m.relaxed_steps > 0;
  p.runs_with_backup += m.backup_steps > 0;
  p.runs_with_nominal += m.nominal_steps > 0;
  p.runs_with_unverified += m.unverified_steps > 0;
  p.runs_with_braking += m.braking_steps > 0;
  p.runs_with_fallbacks += m.fallbacks > 0;
}

std::string num(double x, int digits) {
  if (std::isnan(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

}  // namespace

CampaignResult run_campaign(const CampaignOptions& o, const std::function<void(int, int)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  CampaignResult r;
  r.scenarios.resize(static_cast<std::size_t>(std::max(o.runs, 0)));
  std::atomic<int> next{0}, done{0};
  auto worker = [&] {
    dmdp::Planner planner;
    for (int i = next++; i < o.runs; i = next++) {
      r.scenarios[static_cast<std::size_t>(i)] =
          run_one(o, o.first_seed + static_cast<std::uint64_t>(i), planner);
      ++done;
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::max(1, o.jobs); ++j) threads.emplace_back(worker);
  if (progress) {
    std::thread main_worker(worker);
    while (done.load() < o.runs) {
      progress(done.load(), o.runs);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    main_worker.join();
    progress(o.runs, o.runs);
  } else {
    worker();
  }
  for (auto& t : threads) t.join();
  r.summaries.resize(o.planners.size());
  for (std::size_t i = 0; i < o.planners.size(); ++i) r.summaries[i].label = o.planners[i].label();
  for (const ScenarioOutcome& s : r.scenarios) {
    r.paper_first_plan_infeasible += o.initial_feasibility && !s.paper_first_plan_feasible;
    r.safe_first_plan_infeasible += o.initial_feasibility && !s.safe_first_plan_feasible;
    for (const RunOutcome& run : s.runs) add(r.summaries[static_cast<std::size_t>(run.planner)], run.metrics);
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::string summary_markdown(const CampaignResult& r) {
  std::ostringstream os;
  os << "| planner | runs | unsafe | prohibited before merge | lane end | collisions (ego at fault) "
        "| too close after merge | merged | mean merge t [s] | min TTC [s] | min RSS margin front / "
        "rear [m] | max DRAC [m/s^2] | mean RMS jerk [m/s^3] | max v - v_max [m/s] | runs with "
        "relaxed / backup / nominal-only / unverified / braking | mean plan [ms] |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const PlannerSummary& p : r.summaries) {
    os << "| " << p.label << " | " << p.runs << " | " << p.unsafe << " | "
       << p.prohibited_before_merge << " | " << p.lane_end << " | " << p.collisions << " ("
       << p.ego_at_fault << ") | " << p.prohibited_after_merge << " | " << p.merged << " ("
       << num(100.0 * p.merge_rate(), 1) << " %) | " << num(p.mean_merge_time_s(), 1) << " | "
       << num(p.min_ttc_s, 2) << " | " << num(p.min_rss_margin_front_m, 1) << " / "
       << num(p.min_rss_margin_rear_m, 1) << " | " << num(p.max_drac_mps2, 2) << " | "
       << num(p.runs ? p.rms_jerk_sum / p.runs : NAN, 2) << " | " << num(p.max_speed_excess_mps, 2)
       << " | " << p.runs_with_relaxed << " / " << p.runs_with_backup << " / "
       << p.runs_with_nominal << " / " << p.runs_with_unverified << " / " << p.runs_with_braking
       << " | " << num(p.mean_plan_ms(), 2) << " |\n";
  }
  return os.str();
}

}  // namespace merge::study
