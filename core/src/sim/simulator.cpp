#include "merge/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <utility>

#include "merge/sim/committed_plan.hpp"
#include "merge/sim/idm_planner.hpp"
#include "merge/sim/problem_builder.hpp"
#include "problem_cache.hpp"

namespace merge::sim {

namespace {

// The names of an enum's values (run files, CSV columns, tables), looked up in a table.
template <class E, std::size_t N>
const char* name_in(const std::pair<E, const char*> (&names)[N], E value) {
  for (const auto& [v, name] : names)
    if (v == value) return name;
  return "?";
}

constexpr std::pair<PlannerKind, const char*> kPlannerNames[] = {
    {PlannerKind::kDmdp, "dmdp"}, {PlannerKind::kIdm, "idm"}, {PlannerKind::kWorldDriver, "world"}};

constexpr std::pair<Decision, const char*> kDecisionNames[] = {
    {Decision::kNewPlan, "new_plan"},         {Decision::kCommitted, "committed"},
    {Decision::kRelaxedPlan, "relaxed_plan"}, {Decision::kBackup, "backup"},
    {Decision::kNominalOnly, "nominal_only"}, {Decision::kUnverified, "unverified"},
    {Decision::kBraking, "braking"},          {Decision::kIdm, "idm"},
    {Decision::kWorldDriver, "world"},        {Decision::kNone, "none"}};

constexpr std::pair<EndReason, const char*> kEndReasonNames[] = {
    {EndReason::kDuration, "duration"},       {EndReason::kAfterMerge, "after_merge"},
    {EndReason::kStandstill, "standstill"},   {EndReason::kLaneEnd, "lane_end_violation"},
    {EndReason::kCollision, "collision"},     {EndReason::kPlannerError, "planner_error"},
    {EndReason::kLeftWorld, "left_world"},    {EndReason::kWorldError, "world_error"},
    {EndReason::kRecordingEnd, "recording_end"}};

}  // namespace

const char* to_string(PlannerKind k) { return name_in(kPlannerNames, k); }
const char* to_string(Decision d) { return name_in(kDecisionNames, d); }
const char* to_string(EndReason r) { return name_in(kEndReasonNames, r); }

namespace {

std::vector<VehicleSample> samples_at(const std::vector<VehicleMotion>& motions, double t_s) {
  std::vector<VehicleSample> out;
  out.reserve(motions.size());
  for (const auto& m : motions) {
    const MotionState st = m.at(t_s);
    out.push_back({st.l_m, st.v_mps, st.a_mps2});
  }
  return out;
}

/// The state the loop carries from step to step.
struct LoopState {
  EgoKinematics ego;
  bool merged = false;
  double standstill_since = -1;
};

// The vehicle whose body the merged ego's overlaps, or -1.
int collision_with(const scenario::Scenario& s, const StepRecord& r) {
  if (!r.merged) return -1;
  for (std::size_t i = 0; i < r.vehicles.size(); ++i) {
    const double p = r.vehicles[i].l_m;
    if (r.l_m > p - s.vehicles[i].length_m && r.l_m - s.ego.length_m < p) return static_cast<int>(i);
  }
  return -1;
}

// The real zones, the merge rule, collisions and the stop rules at step k. True: the run ends.
bool observe(const scenario::Scenario& s, Run& run, StepRecord& r, LoopState& st, long k,
             long max_steps, bool merge_rule) {
  bool any_prohibited = false, all_free = true;
  for (const auto& z : real_zones(s, r.vehicles)) {
    const ZoneRelation rel = zone_relation(z, st.ego.l_m);
    any_prohibited = any_prohibited || rel == ZoneRelation::kProhibited;
    all_free = all_free && rel == ZoneRelation::kFree;
  }
  if (st.ego.l_m >= s.road.merge_start_m) {
    r.in_prohibited = any_prohibited;
    r.in_caution = !any_prohibited && !all_free;
  }
  const auto mark = [&](bool violation) {
    run.merge.violation = violation;
    run.merge.merged = !violation;
    run.merge.step = static_cast<int>(run.steps.size());
    run.merge.t_s = r.t_s;
    run.merge.l_m = st.ego.l_m;
  };
  if (!st.merged) {
    if (st.ego.l_m >= s.road.lane_end_m) {
      mark(true);
      run.end = EndReason::kLaneEnd;
      return true;
    }
    if (merge_rule && merge_allowed(s, st.ego.l_m, st.ego.v_mps, measured(s, r.vehicles), 0.0)) {
      st.merged = true;
      mark(false);
    }
  }
  r.merged = st.merged;
  r.v_max_mps = st.merged ? s.road.target_lane_speed_limit_mps : s.speed_limit.at(st.ego.l_m);
  r.collision_with = collision_with(s, r);
  if (r.collision_with >= 0) {
    run.end = EndReason::kCollision;
    return true;
  }
  if (k >= max_steps) {
    run.end = EndReason::kDuration;
    return true;
  }
  if (st.merged && r.t_s - run.merge.t_s >= s.sim.after_merge_s - 1e-9) {
    run.end = EndReason::kAfterMerge;
    return true;
  }
  if (!st.merged && st.ego.v_mps < 0.1) {
    if (st.standstill_since < 0) st.standstill_since = r.t_s;
    if (s.sim.standstill_stop_s > 0 && r.t_s - st.standstill_since >= s.sim.standstill_stop_s - 1e-9) {
      run.end = EndReason::kStandstill;
      return true;
    }
  } else {
    st.standstill_since = -1;
  }
  return false;
}

// The motions the safe model may execute at a step, in order of preference, each with the
// continuations it may end in.
struct Candidate {
  CommittedMotion motion;
  std::vector<Continuation> continuations;
  Decision decision;
};

CommittedMotion motion(long k, const std::vector<double>& jerk_mps3, MotionSource source,
                       Continuation cont = {}) {
  CommittedMotion m;
  m.k0 = k;
  m.jerk_mps3 = jerk_mps3;
  m.continuation = cont;
  m.source = source;
  return m;
}

// The first candidate that verifies, or else the best of the unverified ones
// (Verification::better_than).
struct Choice {
  std::optional<CommittedMotion> verified;
  Decision decision = Decision::kUnverified;
  std::optional<CommittedMotion> best_unverified;
  Verification best_failure{false, -2, 0, true};  // worse than any candidate

  bool offer(const scenario::Scenario& s, const Candidate& cand, long k, const LoopState& st,
             const std::vector<PredictedVehicle>& pred, long k_end) {
    CommittedMotion c = cand.motion;
    for (const Continuation& cont : cand.continuations) {
      c.continuation = cont;
      const Verification v = verify(s, c, k, st.ego, st.merged, pred, k_end);
      if (v.ok) {
        verified = c;
        decision = cand.decision;
        return true;
      }
      if (v.better_than(best_failure)) {
        best_failure = v;
        best_unverified = c;
      }
    }
    return false;
  }
};

/// The other vehicles' samples some control periods ahead (World::foresee), when the planners
/// will then see the same vehicles as now; nullopt otherwise.
using Foresight = std::function<std::optional<std::vector<VehicleSample>>(int periods)>;

/// The DMDP ego of the safe model.
class SafeDmdp {
 public:
  SafeDmdp(const scenario::Scenario& s, dmdp::Planner& planner, PlanAhead* ahead, Foresight foresee)
      : s_(s), planner_(planner), ahead_(ahead), foresee_(std::move(foresee)) {}

  // Plans, chooses the motion to execute (docs/simulation.md, "Which motion is executed") and
  // returns the state one period later; nullopt: the planner refused (run.error says why).
  std::optional<EgoKinematics> decide(long k, long k_end, StepRecord& r, const LoopState& st,
                                      Run& run, const SimOptions& opt);

  // Plans, untimed and unused, the largest problems of the run before it starts: merged (zones
  // everywhere, the target lane's limit, no wall) from half the speed cap, where the reachable
  // speeds span the most, and from the ego's state; then the first problem itself. So the
  // planner's memory is allocated and touched before the first control period, as a vehicle's
  // planner would at start-up, and no later plan is charged with the page faults of fresh memory.
  void warm_up(const std::vector<VehicleSample>& at0, const EgoKinematics& ego) {
    for (const dmdp::Problem& p : warm_up_problems(at0, ego)) planner_.plan(p, s_.planner.lattice);
  }
  // The same for the background thread of planning ahead, once in its life.
  void warm_up_ahead(const std::vector<VehicleSample>& at0, const EgoKinematics& ego) {
    if (ahead_ == nullptr || ahead_->warmed_up()) return;
    for (const dmdp::Problem& p : warm_up_problems(at0, ego)) ahead_->warm_up(p, s_.planner.lattice);
  }

 private:
  std::vector<Candidate> backups(long k, const LoopState& st,
                                 const std::vector<PredictedVehicle>& pred) const;
  Choice choose(const dmdp::PlanResult& plan, long k, long k_end, const LoopState& st,
                const std::vector<PredictedVehicle>& pred);
  void plan_ahead(long k, const EgoKinematics& next, bool merged);
  std::vector<dmdp::Problem> warm_up_problems(const std::vector<VehicleSample>& at0,
                                              const EgoKinematics& ego) const {
    const auto pred = predict(s_, at0);
    const EgoKinematics mid{0.0, 0.5 * s_.planner.lattice.v_cap_mps, ego.l_m};
    return {make_problem(s_, mid, {}, true, 0.0), make_problem(s_, ego, pred, true, 0.0),
            make_problem(s_, ego, pred, false, 0.0)};
  }

  // The plan of step k's problem: the caller's known plan where it is of this problem (once a
  // run), else planned ahead or here.
  dmdp::PlanResult plan(long k, const dmdp::Problem& problem, Run& run, const SimOptions& opt) {
    const dmdp::LatticeParams& lat = s_.planner.lattice;
    const SimOptions::KnownPlan* known = opt.known_plan;
    if (known != nullptr && !run.took_known_plan && dmdp::identical(known->params, lat) &&
        dmdp::identical(known->problem, problem)) {
      run.took_known_plan = true;
      return known->result;
    }
    return ahead_ != nullptr ? ahead_->plan(k, problem, lat, planner_) : planner_.plan(problem, lat);
  }

  const scenario::Scenario& s_;
  dmdp::Planner& planner_;
  PlanAhead* ahead_;  // nullptr: no planning ahead
  detail::ProblemCache built_;  // the problems plan_ahead built for the next steps
  Foresight foresee_;
  std::optional<CommittedMotion> committed_;
};

// The backup speed changes, gentlest first and, at one acceleration, nearest the speed limit
// first: every whole m/s from 0 to the limit here (and v_cap), the ego's speed, every vehicle's
// and the limit itself, none above the limit, each at a_max/4, a_max/2 and a_max.
std::vector<Candidate> SafeDmdp::backups(long k, const LoopState& st,
                                         const std::vector<PredictedVehicle>& pred) const {
  const auto& lat = s_.planner.lattice;
  const double limit = std::min(lat.v_cap_mps, st.merged ? s_.road.target_lane_speed_limit_mps
                                                         : s_.speed_limit.at(st.ego.l_m));
  std::vector<double> targets{std::min(st.ego.v_mps, limit), limit};
  for (int u = 0; u <= static_cast<int>(limit); ++u) targets.push_back(u);
  for (const PredictedVehicle& p : pred) targets.push_back(std::min(p.v_mps, limit));
  std::stable_sort(targets.begin(), targets.end(), [limit](double a, double b) {
    return std::abs(a - limit) < std::abs(b - limit);
  });
  std::vector<Candidate> out;
  for (const double accel : {0.25 * lat.a_max_mps2, 0.5 * lat.a_max_mps2, lat.a_max_mps2})
    for (const double u : targets)
      out.push_back({motion(k, {}, MotionSource::kBackup, Continuation::speed(u, accel)),
                     {Continuation::speed(u, accel)},
                     Decision::kBackup});
  return out;
}

// The first candidate that verifies against the prediction: the new plan, the committed motion,
// the relaxed plan, a backup. With a bounded prediction, if none does, the first that verifies
// against the constant-speed prediction (the traffic keeping its speed).
Choice SafeDmdp::choose(const dmdp::PlanResult& plan, long k, long k_end, const LoopState& st,
                        const std::vector<PredictedVehicle>& pred) {
  const auto& lat = s_.planner.lattice;
  const Continuation stop = Continuation::speed(0.0, lat.a_max_mps2);
  std::vector<Candidate> cands;
  if (plan.feasible() && !plan.jerk_mps3.empty())
    cands.push_back({motion(k, plan.jerk_mps3, MotionSource::kPlan), {Continuation::hold(), stop},
                     Decision::kNewPlan});
  if (committed_)
    cands.push_back({*committed_, {committed_->continuation, Continuation::hold(), stop},
                     Decision::kCommitted});
  Choice c;
  for (const Candidate& cand : cands)
    if (c.offer(s_, cand, k, st, pred, k_end)) return c;
  const dmdp::PlanResult relaxed =
      planner_.plan(make_relaxed_problem(s_, st.ego, pred, st.merged), lat);
  if (relaxed.status.ok() && relaxed.feasible() && !relaxed.jerk_mps3.empty()) {
    cands.push_back({motion(k, relaxed.jerk_mps3, MotionSource::kRelaxedPlan),
                     {Continuation::hold(), stop}, Decision::kRelaxedPlan});
    if (c.offer(s_, cands.back(), k, st, pred, k_end)) return c;
  }
  const std::vector<Candidate> extra = backups(k, st, pred);
  for (const Candidate& cand : extra)
    if (c.offer(s_, cand, k, st, pred, k_end)) return c;
  if (s_.planner.prediction.kind == scenario::PredictionKind::kBoundedAcceleration) {
    std::vector<PredictedVehicle> constant = pred;
    for (PredictedVehicle& p : constant) p.bounded = false;
    const dmdp::PlanResult nominal_plan = planner_.plan(
        make_problem(s_, st.ego, constant, st.merged, static_cast<double>(k) * s_.planner.control_period_s), lat);
    if (nominal_plan.status.ok() && nominal_plan.feasible() && !nominal_plan.jerk_mps3.empty())
      cands.insert(cands.begin(), {motion(k, nominal_plan.jerk_mps3, MotionSource::kPlan),
                                   {Continuation::hold(), stop}, Decision::kNominalOnly});
    cands.insert(cands.end(), extra.begin(), extra.end());
    Choice n;
    for (Candidate cand : cands) {
      cand.decision = Decision::kNominalOnly;
      if (n.offer(s_, cand, k, st, constant, k_end)) return n;
    }
    // Nothing verifies at all: the motion that stays clear longest if the traffic keeps its
    // speed (its most likely motion), not against the worst case.
    n.decision = Decision::kUnverified;
    return n;
  }
  return c;
}

/// Records a new plan in the step and the run: its time and size, the caller's hook, whether it
/// is feasible (else one more fallback). False when the planner refused (Run::error set).
bool record_plan(const dmdp::Problem& problem, const dmdp::PlanResult& res, StepRecord& r,
                 Run& run, const SimOptions& opt) {
  r.plan_ms = res.stats.total_ms;
  r.states = res.stats.states;
  if (!res.status.ok()) {
    run.error = res.status.message;
    return false;
  }
  if (opt.on_plan) opt.on_plan(r, problem, res);
  r.feasible = res.feasible() && !res.jerk_mps3.empty();
  if (!r.feasible) {
    ++run.fallbacks;
    if (run.first_fallback_t_s < 0) run.first_fallback_t_s = r.t_s;
  }
  return true;
}

std::optional<EgoKinematics> SafeDmdp::decide(long k, long k_end, StepRecord& r,
                                              const LoopState& st, Run& run,
                                              const SimOptions& opt) {
  const auto& lat = s_.planner.lattice;
  const std::vector<PredictedVehicle> pred = predict(s_, r.vehicles);
  const dmdp::Problem* built = built_.find(k, st.ego, r.vehicles, st.merged);  // when planned ahead
  const dmdp::Problem problem = built != nullptr ? *built : make_problem(s_, st.ego, pred, st.merged, r.t_s);
  const dmdp::PlanResult res = plan(k, problem, run, opt);
  if (!record_plan(problem, res, r, run, opt)) return std::nullopt;
  const Choice c = choose(res, k, k_end, st, pred);
  r.decision = c.decision;
  switch (c.decision) {
    case Decision::kCommitted: run.kept_plans += r.feasible; break;
    case Decision::kRelaxedPlan: ++run.relaxed_steps; break;
    case Decision::kBackup: ++run.backup_steps; break;
    case Decision::kNominalOnly: ++run.nominal_steps; break;
    case Decision::kUnverified: ++run.unverified_steps; break;
    default: break;
  }
  committed_ = c.verified ? c.verified : c.best_unverified;
  double j = 0.0;
  const EgoKinematics next = motion_step(*committed_, st.ego, k, s_.planner.control_period_s, lat, &j);
  r.j_mps3 = j;
  if (ahead_ != nullptr) plan_ahead(k, next, st.merged);
  return next;
}

// Submits the problems of the next two steps as far as they can be told now: the next one from
// the state the chosen motion reaches, the one after as if the ego kept to that motion (it
// usually does: a new plan mostly goes on with the jerk of the last). Built exactly as decide
// will build them, so that an identical problem is recognised, and kept (built_): the next
// step's was mostly built here a step ago, and decide takes its own from there.
void SafeDmdp::plan_ahead(long k, const EgoKinematics& next, bool merged) {
  const auto& lat = s_.planner.lattice;
  const double T = s_.planner.control_period_s;
  EgoKinematics ego = next;
  for (int periods = 1; periods <= 2; ++periods) {
    const std::optional<std::vector<VehicleSample>> seen = foresee_(periods);
    if (!seen) return;
    const long step = k + periods;
    const double t_s = static_cast<double>(step) * T;
    const dmdp::Problem* built = built_.find(step, ego, *seen, merged);
    ahead_->submit(step,
                   built != nullptr ? *built
                                    : built_.keep(step, ego, *seen, merged,
                                                  make_problem(s_, ego, predict(s_, *seen), merged, t_s)),
                   lat);
    ego = motion_step(*committed_, ego, step, T, lat);
  }
}

/// The DMDP ego of the paper model: the new plan whenever it is feasible, else the firmest
/// braking. Nullopt: the planner refused.
std::optional<EgoKinematics> paper_decide(const scenario::Scenario& s, dmdp::Planner& planner,
                                          StepRecord& r, const LoopState& st, Run& run,
                                          const SimOptions& opt) {
  const auto& lat = s.planner.lattice;
  const dmdp::Problem problem = make_paper_problem(s, st.ego, measured(s, r.vehicles), st.merged);
  const dmdp::PlanResult res = planner.plan(problem, lat);
  if (!record_plan(problem, res, r, run, opt)) return std::nullopt;
  if (r.feasible) {
    r.decision = Decision::kNewPlan;
    r.j_mps3 = res.jerk_mps3.front();
  } else {
    ++run.braking_steps;
    r.decision = Decision::kBraking;
    r.j_mps3 = fallback_jerk(st.ego.a_mps2, lat.j_max_mps3, lat.a_max_mps2, s.planner.control_period_s);
  }
  return integrate_jerk(st.ego, r.j_mps3, s.planner.control_period_s);
}

EgoKinematics idm_decide_step(const scenario::Scenario& s, StepRecord& r, const LoopState& st) {
  const double T = s.planner.control_period_s;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<MeasuredVehicle> mv;
  mv.reserve(r.vehicles.size());
  for (std::size_t i = 0; i < r.vehicles.size(); ++i)
    mv.push_back({r.vehicles[i].l_m, r.vehicles[i].v_mps, s.vehicles[i].length_m});
  const IdmDecision d =
      idm_decide(s.idm, st.ego.l_m, st.ego.v_mps, r.v_max_mps, mv, st.merged, s.road.lane_end_m);
  r.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  r.decision = Decision::kIdm;
  r.j_mps3 = (d.a_mps2 - st.ego.a_mps2) / T;
  EgoKinematics next = integrate_jerk({d.a_mps2, st.ego.v_mps, st.ego.l_m}, 0.0, T);
  if (next.v_mps > 0 || d.a_mps2 > 0) next.a_mps2 = d.a_mps2;
  return next;
}

}  // namespace

std::vector<VehicleSample> initial_samples(const scenario::Scenario& s) {
  std::vector<VehicleMotion> motions;
  for (const auto& v : s.vehicles) motions.emplace_back(v);
  return samples_at(motions, 0.0);
}

const std::vector<scenario::Vehicle>& run_vehicles(const Run& run, const scenario::Scenario& s) {
  return run.vehicles.empty() ? s.vehicles : run.vehicles;
}

dmdp::Problem problem_at(const scenario::Scenario& s, const StepRecord& r) {
  const EgoKinematics ego{r.a_mps2, r.v_mps, r.l_m};
  if (s.planner.model == scenario::PlannerModel::kPaper)
    return make_paper_problem(s, ego, measured(s, r.vehicles), r.merged);
  return make_problem(s, ego, predict(s, r.vehicles), r.merged, r.t_s);
}

namespace {

/// The internal world: the listed vehicles' exact motions, the ego exactly as commanded.
class InternalWorld final : public World {
 public:
  explicit InternalWorld(const scenario::Scenario& s)
      : vehicles_(s.vehicles), T_(s.planner.control_period_s) {
    for (const auto& v : s.vehicles) motions_.emplace_back(v);
    ego_ = {s.ego.a_mps2, s.ego.v_mps, s.ego.l_m};
  }
  Observation start() override { return observe(); }
  Observation advance(const EgoMotion& m) override {
    ++k_;
    ego_ = m.next;
    return observe();
  }
  const std::vector<scenario::Vehicle>& vehicles() const override { return vehicles_; }
  std::optional<std::vector<VehicleSample>> foresee(int periods) const override {
    if (periods < 1) return std::nullopt;
    return samples_at(motions_, static_cast<double>(k_ + periods) * T_);  // as observe() then
  }

 private:
  Observation observe() const {
    Observation o;
    o.ego = ego_;
    o.vehicles = samples_at(motions_, static_cast<double>(k_) * T_);
    return o;
  }
  std::vector<scenario::Vehicle> vehicles_;
  std::vector<VehicleMotion> motions_;
  double T_;
  long k_ = 0;
  EgoKinematics ego_;
};

/// What the planners see at a step: the scenario with the vehicles on the road only (in the
/// world's order) and their samples. With the internal world it is the scenario itself.
class View {
 public:
  explicit View(const scenario::Scenario& s) : s_(s) { s_.vehicles.clear(); }
  const scenario::Scenario& scenario() const { return s_; }
  const std::vector<VehicleSample>& samples() const { return samples_; }
  int world_index(int i) const { return i < 0 ? -1 : index_[static_cast<std::size_t>(i)]; }

  void update(const std::vector<scenario::Vehicle>& known, const std::vector<VehicleSample>& obs) {
    std::vector<int> index;
    samples_.clear();
    for (std::size_t i = 0; i < obs.size(); ++i)
      if (on_road(obs[i])) {
        index.push_back(static_cast<int>(i));
        samples_.push_back(obs[i]);
      }
    if (index == index_ && known.size() == known_) return;
    index_ = std::move(index);
    known_ = known.size();
    s_.vehicles.clear();
    for (const int i : index_) s_.vehicles.push_back(known[static_cast<std::size_t>(i)]);
  }

 private:
  scenario::Scenario s_;
  std::vector<int> index_;
  std::size_t known_ = static_cast<std::size_t>(-1);
  std::vector<VehicleSample> samples_;
};

// The world's own verdicts at a step (its driver's lane change, its collisions, its wall).
// True: the run ends.
bool world_events(const Observation& o, Run& run, StepRecord& r, LoopState& st, bool drives_ego) {
  if (drives_ego && o.ego_changed_lane && !st.merged) {
    st.merged = true;
    run.merge = {true, false, static_cast<int>(run.steps.size()), r.t_s, st.ego.l_m};
  }
  if (!st.merged && o.stopped_at_lane_end) {
    run.merge = {false, true, static_cast<int>(run.steps.size()), r.t_s, st.ego.l_m};
    run.end = EndReason::kLaneEnd;
    return true;
  }
  if (o.ego_left) {
    run.end = EndReason::kLeftWorld;
    return true;
  }
  if (o.collision_with >= 0) {
    r.merged = st.merged;
    r.collision_with = o.collision_with;
    run.end = EndReason::kCollision;
    return true;
  }
  return false;
}

// The world has no later state (checked after the loop's own rules, which take precedence at
// that step). True: the run ends.
bool world_has_ended(const Observation& o, Run& run) {
  if (!o.last) return false;
  run.end = EndReason::kRecordingEnd;
  return true;
}

// The ego's decision at step k; nullopt: the planner refused.
std::optional<EgoKinematics> decide(const scenario::Scenario& s, long k, long max_steps,
                                    StepRecord& r, const LoopState& st, Run& run,
                                    const SimOptions& options, SafeDmdp& safe,
                                    dmdp::Planner& paper_planner) {
  if (options.planner == PlannerKind::kIdm) return idm_decide_step(s, r, st);
  if (s.planner.model == scenario::PlannerModel::kPaper)
    return paper_decide(s, paper_planner, r, st, run, options);
  return safe.decide(k, max_steps, r, st, run, options);
}

// Plans the first problems once, untimed and unused: the planner allocates and touches its
// buffers, as a vehicle's planner does at start-up, so that the first control period is not
// charged with the page faults of fresh memory.
void warm_up(const scenario::Scenario& s, const View& view, const EgoKinematics& ego,
             PlannerKind planner, SafeDmdp& safe, dmdp::Planner& paper_planner) {
  if (planner != PlannerKind::kDmdp) return;
  if (s.planner.model == scenario::PlannerModel::kPaper)
    paper_planner.plan(make_paper_problem(s, ego, measured(s, view.samples()), false),
                       s.planner.lattice);
  else
    safe.warm_up(view.samples(), ego);
}

// The world's foresight while the same vehicles stay on the road (the planners' view unchanged).
Foresight foresight(const World& world, const View& view) {
  return [&world, &view](int periods) -> std::optional<std::vector<VehicleSample>> {
    std::optional<std::vector<VehicleSample>> seen = world.foresee(periods);
    if (!seen || seen->size() != view.samples().size()) return std::nullopt;
    if (!std::all_of(seen->begin(), seen->end(), on_road)) return std::nullopt;
    return seen;
  };
}

// The run's PlanAhead, reset: the options' for the safe model in a world that can tell its
// traffic's future, else nullptr. The run records how its plans are made.
PlanAhead* plan_ahead_of(const scenario::Scenario& s, const World& world, const SimOptions& o,
                         Run& run) {
  const bool dmdp = o.planner == PlannerKind::kDmdp;
  PlanAhead* ahead = dmdp && s.planner.model == scenario::PlannerModel::kSafe && world.foresee(1)
                         ? o.plan_ahead
                         : nullptr;
  run.planned_ahead = ahead != nullptr;
  run.plan_threads = !dmdp ? 0 : ahead != nullptr ? 1 : s.planner.lattice.threads;
  if (ahead != nullptr) ahead->reset();
  return ahead;
}

// Every step has one sample a vehicle of the run (those that appeared after it: absent).
void pad_vehicles(Run& run) {
  for (StepRecord& r : run.steps) r.vehicles.resize(run.vehicles.size(), absent_sample());
}

}  // namespace

Run simulate(const scenario::Scenario& s, const SimOptions& options) {
  const std::unique_ptr<World> world = internal_world(s);
  return simulate(s, *world, options);
}

std::unique_ptr<World> internal_world(const scenario::Scenario& s) {
  return std::make_unique<InternalWorld>(s);
}

Run simulate(const scenario::Scenario& s, World& world, const SimOptions& options) {
  Run run;
  run.scenario_name = s.name;
  run.planner = options.planner;
  const double T = s.planner.control_period_s;
  const bool world_driver = options.planner == PlannerKind::kWorldDriver;
  if (world_driver != world.drives_ego()) {
    run.end = EndReason::kPlannerError;
    run.error = world_driver ? "this world has no driver of its own for the ego"
                             : "this world drives the ego itself: use its own driver";
    return run;
  }
  Observation obs = world.start();
  LoopState st;
  st.ego = obs.ego;
  View view(s);
  view.update(world.vehicles(), obs.vehicles);
  // One planner for the run's DMDP model (safe or paper): the options' or the run's own.
  dmdp::Planner own_planner;
  dmdp::Planner& planner = options.dmdp_planner != nullptr ? *options.dmdp_planner : own_planner;
  PlanAhead* ahead = plan_ahead_of(s, world, options, run);
  // However the run ends (a hook may throw), nothing is left for the background thread to plan.
  struct ResetOnExit {
    PlanAhead* ahead;
    ~ResetOnExit() {
      if (ahead != nullptr) ahead->reset();
    }
  } const reset_on_exit{ahead};
  SafeDmdp safe(view.scenario(), planner, ahead, foresight(world, view));
  safe.warm_up_ahead(view.samples(), st.ego);
  if (options.dmdp_planner == nullptr)
    warm_up(view.scenario(), view, st.ego, options.planner, safe, planner);
  const long max_steps = static_cast<long>(std::ceil(s.sim.duration_s / T - 1e-9));

  for (long k = 0;; ++k) {
    StepRecord r;
    r.t_s = static_cast<double>(k) * T;
    r.a_mps2 = st.ego.a_mps2;
    r.v_mps = st.ego.v_mps;
    r.l_m = st.ego.l_m;
    r.vehicles = view.samples();
    const bool ends = world_events(obs, run, r, st, world_driver) ||
                      observe(view.scenario(), run, r, st, k, max_steps, !world_driver) ||
                      world_has_ended(obs, run);
    if (r.collision_with >= 0 && obs.collision_with < 0)
      r.collision_with = view.world_index(r.collision_with);
    if (ends) {
      r.vehicles = obs.vehicles;
      run.steps.push_back(std::move(r));
      break;
    }
    r.planned = true;
    std::optional<EgoKinematics> next = st.ego;
    if (world_driver) r.decision = Decision::kWorldDriver;
    else next = decide(view.scenario(), k, max_steps, r, st, run, options, safe, planner);
    r.vehicles = obs.vehicles;  // the record holds every vehicle of the world, in its order
    if (!next) {
      run.end = EndReason::kPlannerError;
      r.planned = false;
      run.steps.push_back(std::move(r));
      break;
    }
    const bool merges_now =
        run.merge.merged && run.merge.step == static_cast<int>(run.steps.size());
    run.steps.push_back(std::move(r));
    if (options.on_step) options.on_step(run);
    obs = world.advance({*next, merges_now});
    if (world_driver) run.steps.back().j_mps3 = (obs.ego.a_mps2 - st.ego.a_mps2) / T;
    st.ego = obs.ego;
    view.update(world.vehicles(), obs.vehicles);
  }
  run.vehicles = world.vehicles();
  pad_vehicles(run);
  return run;
}

}  // namespace merge::sim
