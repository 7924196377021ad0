// The background planner: one thread, the newest request wins, stale jobs are cancelled. A job
// publishes as it goes: the estimate, the first DMDP plan (its trajectory as a preview), the
// closed loops so far every kPartialPeriodMs, then the complete result (value map last).
#include <chrono>
#include <future>
#include <optional>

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

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// The first plan as a run: its trajectory from t = 0, the vehicles at the same times.
sim::Run plan_as_run(const scenario::Scenario& s, const dmdp::PlanResult& res) {
  sim::Run run;
  run.scenario_name = s.name;
  run.planner = sim::PlannerKind::kDmdp;
  std::vector<sim::VehicleMotion> motions;
  for (const auto& v : s.vehicles) motions.emplace_back(v);
  for (std::size_t i = 0; i < res.trajectory.size(); ++i) {
    const dmdp::TrajectoryPoint& p = res.trajectory[i];
    sim::StepRecord r;
    r.t_s = p.t_s;
    r.a_mps2 = p.a_mps2;
    r.v_mps = p.v_mps;
    r.l_m = p.l_m;
    r.j_mps3 = p.j_mps3;
    r.v_max_mps = s.speed_limit.at(p.l_m);
    r.planned = i == 0;
    r.plan_ms = i == 0 ? res.stats.total_ms : 0;
    r.states = i == 0 ? res.stats.states : 0;
    r.decision = i == 0 ? sim::Decision::kNewPlan : sim::Decision::kNone;
    for (const auto& m : motions) {
      const sim::MotionState st = m.at(p.t_s);
      r.vehicles.push_back({st.l_m, st.v_mps, st.a_mps2});
    }
    run.steps.push_back(std::move(r));
  }
  return run;
}

analysis::FigureOptions no_value_map() {
  analysis::FigureOptions fo;
  fo.value_map = false;
  fo.value_map_t_s = 0;
  return fo;
}
}  // namespace

/// One job's stages, run on the worker thread.
struct JobRunner {
  JobRunner(PlanWorker& worker, const scenario::Scenario& scn, std::uint64_t generation)
      : w(worker), s(scn), gen(generation) {
    out.generation = generation;
    out.scenario = scn;
  }
  PlanWorker& w;
  const scenario::Scenario& s;
  std::uint64_t gen;
  Clock::time_point t0 = Clock::now();
  PlanOutcome out;
  std::optional<sim::SimOptions::KnownPlan> known;  // the first plan: the closed loop's first step

  void check() const {
    if (w.stopped(gen)) throw Cancelled{};
  }

  PlanOutcome partial(render::FigureData figures, bool preview) const {
    PlanOutcome p;
    p.generation = gen;
    p.scenario = s;
    p.ok = true;
    p.partial = true;
    p.preview = preview;
    p.value_map_pending = true;
    p.has_estimate = out.has_estimate;
    p.estimate = out.estimate;
    p.figures = std::move(figures);
    p.compute_ms = ms_since(t0);
    p.stages = out.stages;
    return p;
  }

  // Validation and the size of the first plan, before anything is allocated. False: refused.
  bool estimate() {
    w.set_progress("estimate", 0, 0);
    scenario::validate_scenario(s, "scenario");
    out.estimate = w.planner_.estimate(sim::initial_problem(s), s.planner.lattice);
    out.has_estimate = true;
    out.stages.estimate_ms = ms_since(t0);
    {
      std::lock_guard<std::mutex> lock(w.mu_);
      w.estimate_ = out;
    }
    w.wake_frames();
    if (out.estimate.status.ok()) return true;
    out.error = "Refused: " + out.estimate.status.message;
    return false;
  }

  // The first DMDP plan (the same problem as the closed loop's first one), published at once.
  void first_plan() {
    check();
    w.set_progress("first plan", 0, out.estimate.states);
    const auto t = Clock::now();
    dmdp::Problem problem = sim::initial_problem(s);
    const dmdp::PlanResult res = w.planner_.plan(problem, s.planner.lattice);
    out.stages.first_plan_ms = ms_since(t);
    if (res.status.ok()) known = sim::SimOptions::KnownPlan{std::move(problem), s.planner.lattice, res};
    if (!res.status.ok() || res.trajectory.empty()) return;
    render::FigureData f = analysis::build_figure_data(s, {plan_as_run(s, res)}, no_value_map());
    for (auto& e : f.egos) e.planner += " (first plan)";
    w.publish_partial(partial(std::move(f), true));
  }

  std::vector<sim::Run> closed_loops();
  void complete(const std::vector<sim::Run>& runs, bool value_map);
  void add_value_map(const std::vector<sim::Run>& runs);
};

std::vector<sim::Run> JobRunner::closed_loops() {
  const std::vector<study::PlannerConfig> pair = study::scenario_planner_pair(s);
  w.set_progress("closed loops", 0, out.estimate.states);
  // Internal traffic only: the IDM loop beside the DMDP one (a SUMO world keeps one worker
  // process a thread) and partial runs (another engine's run lists its vehicles at its end).
  const bool internal = s.traffic.engine == scenario::TrafficEngine::kInternal;
  std::atomic<bool> abort_idm{false};  // the DMDP run failed: the IDM run stops too
  sim::SimOptions idm_hooks;
  idm_hooks.on_step = [&](const sim::Run&) {
    if (abort_idm.load()) throw Cancelled{};
    check();
  };
  std::future<sim::Run> idm;
  double idm_ms = 0;
  if (internal)
    idm = std::async(std::launch::async, [&] {
      const auto t = Clock::now();
      sim::Run r = study::run_planner(s, pair[1], idm_hooks);
      idm_ms = ms_since(t);
      return r;
    });
  std::optional<sim::Run> idm_run;
  auto last = Clock::now();
  sim::SimOptions hooks;
  hooks.dmdp_planner = &w.planner_;  // its buffers stay allocated from job to job: no warm-up
  hooks.known_plan = known ? &*known : nullptr;  // its first step is not planned twice
  if (w.plan_ahead_.load()) hooks.plan_ahead = &w.ahead_;  // the same run: next steps on the other core
  hooks.on_plan = [&](const sim::StepRecord& r, const dmdp::Problem&, const dmdp::PlanResult&) {
    check();
    w.set_progress("closed loops", r.t_s, r.states);
  };
  hooks.on_step = [&](const sim::Run& run) {
    check();
    if (!internal || ms_since(last) < PlanWorker::kPartialPeriodMs) return;
    if (!idm_run && idm.valid() &&
        idm.wait_for(std::chrono::seconds(0)) == std::future_status::ready)
      idm_run = idm.get();
    const auto tp = Clock::now();
    std::vector<sim::Run> so_far{run};
    if (idm_run) so_far.push_back(*idm_run);
    w.publish_partial(partial(analysis::build_figure_data(s, so_far, no_value_map()), false));
    out.stages.partials_ms += ms_since(tp);
    last = Clock::now();
  };
  const auto t = Clock::now();
  std::vector<sim::Run> runs;
  try {
    runs.push_back(study::run_planner(s, pair[0], hooks));
  } catch (...) {
    abort_idm.store(true);
    throw;
  }
  out.stages.dmdp_loop_ms = ms_since(t);
  for (const auto& st : runs[0].steps) {
    out.stages.dmdp_plans_ms += st.plan_ms;
    out.stages.dmdp_plans += st.planned;
  }
  if (idm_run) runs.push_back(std::move(*idm_run));
  else if (idm.valid()) runs.push_back(idm.get());
  else {
    const auto ti = Clock::now();
    runs.push_back(study::run_planner(s, pair[1], idm_hooks));
    idm_ms = ms_since(ti);
  }
  out.stages.idm_loop_ms = idm_ms;
  return runs;
}

// The figures without the value map, then (when wanted: published as the last partial outcome
// first) with it.
void JobRunner::complete(const std::vector<sim::Run>& runs, bool value_map) {
  check();
  w.set_progress("figures", s.sim.duration_s, 0);
  const auto t = Clock::now();
  std::vector<sim::Metrics> metrics;
  out.figures = analysis::build_figure_data(s, runs, no_value_map(), &metrics);
  out.dmdp_metrics = metrics.front();  // runs[0] is the DMDP run
  out.stages.figures_ms = ms_since(t);
  out.ok = true;
  if (!runs[0].error.empty()) out.error = "DMDP: " + runs[0].error;
  out.value_map_pending = true;
  if (value_map) {
    w.publish_partial(partial(out.figures, false));
    add_value_map(runs);
  }
}

void JobRunner::add_value_map(const std::vector<sim::Run>& runs) {
  check();
  w.set_progress("value map", s.sim.duration_s, 0);
  const auto t = Clock::now();
  analysis::add_value_map(s, runs, no_value_map(), &out.figures);
  out.stages.value_map_ms = ms_since(t);
  out.value_map_pending = false;
}

PlanWorker::PlanWorker(std::shared_ptr<FrameWake> wake)
    : wake_(std::move(wake)), thread_([this] { loop(); }) {}

void PlanWorker::wake_frames() const {
  if (wake_) wake_->wake();
}

PlanWorker::~PlanWorker() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
    latest_gen_.store(~std::uint64_t{0});  // cancels a running job at its next step
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void PlanWorker::submit(const scenario::Scenario& s, std::uint64_t generation, bool value_map,
                        bool first_plan_only) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    job_ = s;
    job_gen_ = generation;
    job_value_map_ = value_map;
    job_first_only_ = first_plan_only;
    job_map_only_ = false;
    has_job_ = true;
    latest_gen_.store(generation);
  }
  cv_.notify_all();
}

void PlanWorker::request_value_map(std::uint64_t generation) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (has_job_ || latest_gen_.load() != generation) return;  // a newer job will have one
    job_gen_ = generation;
    job_map_only_ = true;
    has_job_ = true;
  }
  cv_.notify_all();
}

void PlanWorker::cancel() {
  std::lock_guard<std::mutex> lock(mu_);
  has_job_ = false;
  cancelled_gen_.store(latest_gen_.load());
  partial_.reset();
}

bool PlanWorker::stopped(std::uint64_t generation) const {
  return latest_gen_.load() != generation || cancelled_gen_.load() >= generation;
}

std::optional<PlanOutcome> PlanWorker::take() {
  std::lock_guard<std::mutex> lock(mu_);
  std::optional<PlanOutcome> r = std::move(done_);
  done_.reset();
  return r;
}

std::optional<PlanOutcome> PlanWorker::take_partial() {
  std::lock_guard<std::mutex> lock(mu_);
  std::optional<PlanOutcome> r = std::move(partial_);
  partial_.reset();
  return r;
}

std::optional<PlanOutcome> PlanWorker::take_estimate() {
  std::lock_guard<std::mutex> lock(mu_);
  std::optional<PlanOutcome> r = std::move(estimate_);
  estimate_.reset();
  return r;
}

PlanProgress PlanWorker::progress() const {
  std::lock_guard<std::mutex> lock(mu_);
  return progress_;
}

bool PlanWorker::busy() const {
  std::lock_guard<std::mutex> lock(mu_);
  return has_job_ || running_;
}

void PlanWorker::publish_partial(PlanOutcome o) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopped(o.generation)) return;
    // The first plan is taken before anything replaces it (the next partial comes a period later).
    if (partial_ && partial_->preview && partial_->generation == o.generation) return;
    partial_ = std::move(o);
  }
  wake_frames();
}

void PlanWorker::set_progress(const std::string& stage, double t_s, std::int64_t states) {
  std::lock_guard<std::mutex> lock(mu_);
  progress_.stage = stage;
  progress_.t_s = t_s;
  if (states > 0) progress_.states = states;
}

// The value map of the last complete outcome (it has its runs); false: nothing to add.
bool PlanWorker::map_only(JobRunner& job) {
  if (!last_ || last_->generation != job.gen || !last_->value_map_pending) return false;
  job.out = *last_;
  job.add_value_map(last_runs_);
  last_ = job.out;
  return true;
}

void PlanWorker::loop() {
  for (;;) {
    scenario::Scenario s;
    std::uint64_t gen = 0;
    bool value_map = true, only_map = false, first_only = false;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stop_ || has_job_; });
      if (stop_) return;
      only_map = job_map_only_;
      if (only_map) s = last_ ? last_->scenario : scenario::Scenario{};
      else s = std::move(job_);
      gen = job_gen_;
      value_map = job_value_map_;
      first_only = job_first_only_;
      has_job_ = false;
      running_ = true;
      progress_ = PlanProgress{true, gen, only_map ? "value map" : "estimate", 0, s.sim.duration_s, 0};
    }
    JobRunner job(*this, s, gen);
    bool cancelled = false;
    try {
      if (only_map) {
        cancelled = !map_only(job);
      } else if (job.estimate()) {
        job.first_plan();
        if (first_only) throw Cancelled{};  // nothing more to publish
        std::vector<sim::Run> runs = job.closed_loops();
        job.complete(runs, value_map);
        last_ = job.out;
        last_runs_ = std::move(runs);
      }
    } catch (const Cancelled&) {
      cancelled = true;
    } catch (const scenario::ScenarioError& e) {
      job.out.error = e.what();
    } catch (const std::exception& e) {
      job.out.error = std::string("Planning failed: ") + e.what();
    }
    job.out.compute_ms += ms_since(job.t0);  // a value map adds to its result's time
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (!cancelled && !stopped(gen)) done_ = std::move(job.out);
      running_ = false;
      progress_.running = false;
    }
    wake_frames();
  }
}

}  // namespace merge::gui
