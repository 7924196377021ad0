// The background planner: one thread, the newest request wins, stale jobs are cancelled.
#include <chrono>

#include "analysis/figure_data_builder.hpp"
#include "app_state.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/behaviour.hpp"
#include "merge/sim/problem_builder.hpp"
#include "merge/sim/simulator.hpp"
#include "merge/study/planner_pair.hpp"

namespace merge::gui {

namespace {
struct Cancelled {};
}  // namespace

PlanWorker::PlanWorker() : thread_([this] { loop(); }) {}

PlanWorker::~PlanWorker() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
    latest_gen_.store(~std::uint64_t{0});  // cancels a running job at its next plan
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void PlanWorker::submit(const scenario::Scenario& s, std::uint64_t generation) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    job_ = s;
    job_gen_ = generation;
    has_job_ = true;
    latest_gen_.store(generation);
  }
  cv_.notify_all();
}

std::optional<PlanOutcome> PlanWorker::take() {
  std::lock_guard<std::mutex> lock(mu_);
  std::optional<PlanOutcome> r = std::move(done_);
  done_.reset();
  return r;
}

std::optional<PlanOutcome> PlanWorker::take_estimate() {
  std::lock_guard<std::mutex> lock(mu_);
  std::optional<PlanOutcome> r = std::move(estimate_);
  estimate_.reset();
  return r;
}

bool PlanWorker::busy() const {
  std::lock_guard<std::mutex> lock(mu_);
  return has_job_ || running_;
}

void PlanWorker::loop() {
  for (;;) {
    scenario::Scenario s;
    std::uint64_t gen = 0;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stop_ || has_job_; });
      if (stop_) return;
      s = std::move(job_);
      gen = job_gen_;
      has_job_ = false;
      running_ = true;
    }
    const auto t0 = std::chrono::steady_clock::now();
    PlanOutcome out;
    out.generation = gen;
    out.scenario = s;
    bool cancelled = false;
    try {
      scenario::validate_scenario(s, "scenario");
      // The size of the first plan, before anything is allocated.
      const dmdp::Problem problem = sim::initial_problem(s);
      dmdp::Planner planner;
      out.estimate = planner.estimate(problem, s.planner.lattice);
      out.has_estimate = true;
      {
        std::lock_guard<std::mutex> lock(mu_);
        estimate_ = out;
      }
      if (!out.estimate.status.ok()) {
        out.error = "Refused: " + out.estimate.status.message;
      } else {
        sim::SimOptions hooks;  // a newer edit cancels this one between plans
        hooks.on_plan = [&](const sim::StepRecord&, const dmdp::Problem&, const dmdp::PlanResult&) {
          if (latest_gen_.load() != gen) throw Cancelled{};
        };
        const std::vector<sim::Run> runs =
            study::run_planners(s, study::scenario_planner_pair(s), hooks);
        if (latest_gen_.load() != gen) throw Cancelled{};
        analysis::FigureOptions fo;
        fo.value_map = true;
        fo.value_map_t_s = 0;
        out.figures = analysis::build_figure_data(s, runs, fo);
        out.ok = true;
        if (!runs[0].error.empty()) out.error = "DMDP: " + runs[0].error;
      }
    } catch (const Cancelled&) {
      cancelled = true;
    } catch (const scenario::ScenarioError& e) {
      out.error = e.what();
    } catch (const std::exception& e) {
      out.error = std::string("Planning failed: ") + e.what();
    }
    out.compute_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard<std::mutex> lock(mu_);
    if (!cancelled) done_ = std::move(out);
    running_ = false;
  }
}

}  // namespace merge::gui
