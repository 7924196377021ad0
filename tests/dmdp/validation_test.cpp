// Every invalid request is refused with its own ErrorCode and a message naming the value;
// a refused plan computes nothing (feasibility kNotRun).
#include <gtest/gtest.h>

#include <cctype>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "merge/dmdp/lattice_params.hpp"
#include "merge/dmdp/planner.hpp"
#include "merge/dmdp/problem.hpp"
#include "merge/dmdp/status.hpp"
#include "random_problems.hpp"

namespace merge::dmdp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

LatticeParams small_params() { return merge_test::medium_params(4); }

Problem small_problem() {
  Problem pr;
  pr.ego = {0.1, 20.0, 0.0};
  pr.speed_limit = SpeedLimit::constant(30.0);
  return pr;
}

struct BadCase {
  std::string name;
  std::function<void(Problem&, LatticeParams&)> mutate;
  ErrorCode code;
  std::string must_mention;  // the offending value as the message must name it
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<BadCase> bad_cases() {
  using E = ErrorCode;
  std::vector<BadCase> v;
  auto P = [&](std::string n, std::function<void(LatticeParams&)> f, E c, std::string m) {
    v.push_back({std::move(n), [f](Problem&, LatticeParams& p) { f(p); }, c, std::move(m)});
  };
  auto Q = [&](std::string n, std::function<void(Problem&)> f, E c, std::string m) {
    v.push_back({std::move(n), [f](Problem& pr, LatticeParams&) { f(pr); }, c, std::move(m)});
  };
  // Time step [s].
  P("dt zero", [](LatticeParams& p) { p.dt_s = 0; }, E::kInvalidTimeStep, "0");
  P("dt negative", [](LatticeParams& p) { p.dt_s = -0.25; }, E::kInvalidTimeStep, "-0.25");
  P("dt nan", [](LatticeParams& p) { p.dt_s = kNaN; }, E::kInvalidTimeStep, "nan");
  P("dt inf", [](LatticeParams& p) { p.dt_s = kInf; }, E::kInvalidTimeStep, "inf");
  // Jerk step [m/s^3].
  P("dj zero", [](LatticeParams& p) { p.dj_mps3 = 0; }, E::kInvalidJerkStep, "0");
  P("dj negative", [](LatticeParams& p) { p.dj_mps3 = -1.5; }, E::kInvalidJerkStep, "-1.5");
  P("dj nan", [](LatticeParams& p) { p.dj_mps3 = kNaN; }, E::kInvalidJerkStep, "nan");
  P("dj inf", [](LatticeParams& p) { p.dj_mps3 = kInf; }, E::kInvalidJerkStep, "inf");
  // Largest jerk below the step: no non-zero action.
  P("j_max below dj", [](LatticeParams& p) { p.j_max_mps3 = 0.75; }, E::kJerkLimitBelowStep, "0.75");
  P("j_max zero", [](LatticeParams& p) { p.j_max_mps3 = 0; }, E::kJerkLimitBelowStep, "0");
  P("j_max negative", [](LatticeParams& p) { p.j_max_mps3 = -2; }, E::kJerkLimitBelowStep, "-2");
  P("j_max nan", [](LatticeParams& p) { p.j_max_mps3 = kNaN; }, E::kJerkLimitBelowStep, "nan");
  P("j_max inf", [](LatticeParams& p) { p.j_max_mps3 = kInf; }, E::kJerkLimitBelowStep, "inf");
  // Largest acceleration below the quantum dj*dt = 0.5 m/s^2.
  P("a_max below qa", [](LatticeParams& p) { p.a_max_mps2 = 0.375; }, E::kAccelLimitBelowQuantum, "0.375");
  P("a_max negative", [](LatticeParams& p) { p.a_max_mps2 = -1; }, E::kAccelLimitBelowQuantum, "-1");
  P("a_max nan", [](LatticeParams& p) { p.a_max_mps2 = kNaN; }, E::kAccelLimitBelowQuantum, "nan");
  P("a_max inf", [](LatticeParams& p) { p.a_max_mps2 = kInf; }, E::kAccelLimitBelowQuantum, "inf");
  // Speed cap [m/s].
  P("v_cap zero", [](LatticeParams& p) { p.v_cap_mps = 0; }, E::kInvalidSpeedCap, "0");
  P("v_cap negative", [](LatticeParams& p) { p.v_cap_mps = -3.5; }, E::kInvalidSpeedCap, "-3.5");
  P("v_cap nan", [](LatticeParams& p) { p.v_cap_mps = kNaN; }, E::kInvalidSpeedCap, "nan");
  P("v_cap inf", [](LatticeParams& p) { p.v_cap_mps = kInf; }, E::kInvalidSpeedCap, "inf");
  // Horizon [steps].
  P("horizon zero", [](LatticeParams& p) { p.horizon_steps = 0; }, E::kInvalidHorizon, "0");
  P("horizon negative", [](LatticeParams& p) { p.horizon_steps = -7; }, E::kInvalidHorizon, "-7");
  P("horizon too long", [](LatticeParams& p) { p.horizon_steps = kMaxHorizonSteps + 1; }, E::kInvalidHorizon,
    std::to_string(kMaxHorizonSteps + 1));
  // Decay.
  P("gamma zero", [](LatticeParams& p) { p.gamma = 0; }, E::kInvalidGamma, "0");
  P("gamma one", [](LatticeParams& p) { p.gamma = 1; }, E::kInvalidGamma, "1");
  P("gamma above one", [](LatticeParams& p) { p.gamma = 1.25; }, E::kInvalidGamma, "1.25");
  P("gamma negative", [](LatticeParams& p) { p.gamma = -0.5; }, E::kInvalidGamma, "-0.5");
  P("gamma nan", [](LatticeParams& p) { p.gamma = kNaN; }, E::kInvalidGamma, "nan");
  P("gamma inf", [](LatticeParams& p) { p.gamma = kInf; }, E::kInvalidGamma, "inf");
  // Thinning.
  P("thinning factor zero", [](LatticeParams& p) { p.thinning.factor = 0; }, E::kInvalidThinning, "0");
  P("thinning factor negative", [](LatticeParams& p) { p.thinning.factor = -3; }, E::kInvalidThinning, "-3");
  P("thinning cell negative", [](LatticeParams& p) { p.thinning.cell_m = -0.5; }, E::kInvalidThinning, "-0.5");
  P("thinning cell nan", [](LatticeParams& p) { p.thinning.cell_m = kNaN; }, E::kInvalidThinning, "nan");
  P("thinning cell inf", [](LatticeParams& p) { p.thinning.cell_m = kInf; }, E::kInvalidThinning, "inf");
  // Threads.
  P("threads zero", [](LatticeParams& p) { p.threads = 0; }, E::kInvalidThreads, "0");
  P("threads negative", [](LatticeParams& p) { p.threads = -2; }, E::kInvalidThreads, "-2");
  P("threads too many", [](LatticeParams& p) { p.threads = kMaxThreads + 1; }, E::kInvalidThreads,
    std::to_string(kMaxThreads + 1));
  // Memory budget [bytes].
  P("memory budget zero", [](LatticeParams& p) { p.memory_budget_bytes = 0; }, E::kInvalidMemoryBudget, "0");
  // Initial state.
  Q("ego a nan", [](Problem& pr) { pr.ego.a_mps2 = kNaN; }, E::kInvalidInitialState, "nan");
  Q("ego a inf", [](Problem& pr) { pr.ego.a_mps2 = -kInf; }, E::kInvalidInitialState, "inf");
  Q("ego v negative", [](Problem& pr) { pr.ego.v_mps = -0.5; }, E::kInvalidInitialState, "-0.5");
  Q("ego v above cap", [](Problem& pr) { pr.ego.v_mps = 36.5; }, E::kInvalidInitialState, "36.5");
  Q("ego v nan", [](Problem& pr) { pr.ego.v_mps = kNaN; }, E::kInvalidInitialState, "nan");
  Q("ego v inf", [](Problem& pr) { pr.ego.v_mps = kInf; }, E::kInvalidInitialState, "inf");
  Q("ego l nan", [](Problem& pr) { pr.ego.l_m = kNaN; }, E::kInvalidInitialState, "nan");
  Q("ego l inf", [](Problem& pr) { pr.ego.l_m = kInf; }, E::kInvalidInitialState, "inf");
  // Speed limit.
  Q("limit no points", [](Problem& pr) { pr.speed_limit.points.clear(); }, E::kInvalidSpeedLimit, "");
  Q("limit unsorted", [](Problem& pr) { pr.speed_limit = SpeedLimit{{{10, 20}, {5.5, 25}}}; },
    E::kInvalidSpeedLimit, "5.5");
  Q("limit duplicate", [](Problem& pr) { pr.speed_limit = SpeedLimit{{{10, 20}, {12.5, 22}, {12.5, 25}}}; },
    E::kInvalidSpeedLimit, "12.5");
  Q("limit negative speed", [](Problem& pr) { pr.speed_limit = SpeedLimit{{{0, 20}, {50, -1.5}}}; },
    E::kInvalidSpeedLimit, "-1.5");
  Q("limit nan speed", [](Problem& pr) { pr.speed_limit = SpeedLimit{{{0, kNaN}}}; }, E::kInvalidSpeedLimit,
    "nan");
  Q("limit inf speed", [](Problem& pr) { pr.speed_limit = SpeedLimit{{{0, kInf}}}; }, E::kInvalidSpeedLimit,
    "inf");
  Q("limit nan position", [](Problem& pr) { pr.speed_limit = SpeedLimit{{{0, 20}, {kNaN, 20}}}; },
    E::kInvalidSpeedLimit, "nan");
  Q("limit inf position", [](Problem& pr) { pr.speed_limit = SpeedLimit{{{-kInf, 20}}}; },
    E::kInvalidSpeedLimit, "inf");
  // Obstacles (horizon 4: 5 steps of bounds).
  auto obstacle = [](ZoneBounds z, std::size_t steps) {
    Obstacle o;
    o.at_step.assign(steps, ZoneBounds{100, 110, 120, 130});
    o.at_step[steps / 2] = z;
    return o;
  };
  Q("obstacle too few steps", [=](Problem& pr) { pr.obstacles.push_back(obstacle({100, 110, 120, 130}, 3)); },
    E::kInvalidObstacle, "3");
  Q("obstacle no steps", [](Problem& pr) { pr.obstacles.push_back(Obstacle{}); }, E::kInvalidObstacle, "0");
  Q("obstacle pr > pf", [=](Problem& pr) { pr.obstacles.push_back(obstacle({100, 121.5, 120, 130}, 5)); },
    E::kInvalidObstacle, "121.5");
  Q("obstacle cr > pr", [=](Problem& pr) { pr.obstacles.push_back(obstacle({111.5, 110, 120, 130}, 5)); },
    E::kInvalidObstacle, "111.5");
  Q("obstacle pf > cf", [=](Problem& pr) { pr.obstacles.push_back(obstacle({100, 110, 131.5, 130}, 5)); },
    E::kInvalidObstacle, "131.5");
  Q("obstacle nan bound", [=](Problem& pr) { pr.obstacles.push_back(obstacle({100, kNaN, 120, 130}, 5)); },
    E::kInvalidObstacle, "");
  Q("obstacle inf bound", [=](Problem& pr) { pr.obstacles.push_back(obstacle({-kInf, 110, 120, 130}, 5)); },
    E::kInvalidObstacle, "");
  Q("second obstacle bad", [=](Problem& pr) {
      pr.obstacles.push_back(obstacle({100, 110, 120, 130}, 5));
      pr.obstacles.push_back(obstacle({100, 110, 105.5, 130}, 5));
    },
    E::kInvalidObstacle, "105.5");
  Q("zones_from nan", [](Problem& pr) { pr.zones_from_m = kNaN; }, E::kInvalidObstacle, "nan");
  Q("zones_from +inf", [](Problem& pr) { pr.zones_from_m = kInf; }, E::kInvalidObstacle, "inf");
  return v;
}

TEST(Validation, DefaultsAndTheBaseCaseAreValid) {
  EXPECT_TRUE(validate(LatticeParams{}).ok()) << validate(LatticeParams{}).message;
  const LatticeParams p = small_params();
  EXPECT_TRUE(validate(p).ok()) << validate(p).message;
  EXPECT_TRUE(validate(small_problem(), p.horizon_steps, p.v_cap_mps).ok());
  const PlanResult r = plan(small_problem(), p);
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_TRUE(r.status.message.empty());
  EXPECT_TRUE(r.feasible());
  // Boundary values that are allowed: v0 = 0, v0 = v_cap, j_max = dj, a_max = dj*dt, a zero
  // speed limit, zones_from -infinity, one step, degenerate zones cr = pr = pf = cf.
  Problem pr = small_problem();
  LatticeParams q = p;
  pr.ego.v_mps = 0;
  EXPECT_TRUE(validate(pr, q.horizon_steps, q.v_cap_mps).ok());
  pr.ego.v_mps = q.v_cap_mps;
  EXPECT_TRUE(validate(pr, q.horizon_steps, q.v_cap_mps).ok());
  q.j_max_mps3 = q.dj_mps3;
  q.a_max_mps2 = q.dj_mps3 * q.dt_s;
  q.horizon_steps = 1;
  EXPECT_TRUE(validate(q).ok()) << validate(q).message;
  pr.speed_limit = SpeedLimit{{{0, 0}, {10, 0}}};
  Obstacle o;
  o.at_step.assign(2, ZoneBounds{5, 5, 5, 5});
  pr.obstacles.push_back(o);
  EXPECT_TRUE(validate(pr, q.horizon_steps, q.v_cap_mps).ok()) << validate(pr, q.horizon_steps, q.v_cap_mps).message;
}

TEST(Validation, EveryInvalidInputHasItsOwnCodeAndNamesTheValue) {
  for (const BadCase& bc : bad_cases()) {
    SCOPED_TRACE(bc.name);
    Problem pr = small_problem();
    LatticeParams p = small_params();
    bc.mutate(pr, p);
    // The validators: parameters first, then the problem against them.
    Status st = validate(p);
    if (st.ok()) st = validate(pr, p.horizon_steps, p.v_cap_mps);
    EXPECT_EQ(st.code, bc.code) << to_string(st.code) << ": " << st.message;
    EXPECT_FALSE(st.message.empty());
    EXPECT_NE(lower(st.message).find(lower(bc.must_mention)), std::string::npos)
        << "message '" << st.message << "' does not name '" << bc.must_mention << "'";
    EXPECT_STRNE(to_string(st.code), "unknown");
    // The plan is refused, nothing computed.
    const PlanResult r = plan(pr, p);
    EXPECT_EQ(r.status.code, bc.code) << r.status.message;
    EXPECT_EQ(r.status.message, st.message);
    EXPECT_EQ(r.feasibility, Feasibility::kNotRun);
    EXPECT_FALSE(r.feasible());
    EXPECT_EQ(r.value, 0.0);
    EXPECT_TRUE(r.jerk_mps3.empty());
    EXPECT_TRUE(r.trajectory.empty());
    EXPECT_EQ(r.values, nullptr);
    // The estimate refuses too.
    Planner planner;
    const StateEstimate est = planner.estimate(pr, p);
    EXPECT_EQ(est.status.code, bc.code) << est.status.message;
  }
}

TEST(Validation, CodesAreDistinctWithDistinctNames) {
  std::vector<std::string> names;
  for (int c = 0; c <= static_cast<int>(ErrorCode::kOverMemoryBudget); ++c)
    names.emplace_back(to_string(static_cast<ErrorCode>(c)));
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = i + 1; j < names.size(); ++j) EXPECT_NE(names[i], names[j]);
}

// A fine lattice under a small budget: refused before any value is allocated.
// dt 0.5, dj 0.5, 20 steps, v0 22, no binding limit: 18.4 million states (docs/model.md §5).
TEST(Validation, OverMemoryBudgetIsRefusedAndEstimated) {
  LatticeParams p;
  Problem pr;
  pr.ego = {0, 22, 0};
  pr.speed_limit = SpeedLimit::constant(40);
  Planner planner;
  // The default budget fits, and the count is that of docs/model.md §5.
  const StateEstimate fits = planner.estimate(pr, p);
  EXPECT_TRUE(fits.status.ok()) << fits.status.message;
  // The 18.4 million is the exactly reachable set; the planner counts its row hull,
  // which may hold a few percent more.
  EXPECT_GE(fits.states, 18350000);
  EXPECT_LE(fits.states, 18400000 * 105 / 100);
  EXPECT_LE(fits.bytes, fits.budget_bytes);
  EXPECT_EQ(fits.budget_bytes, p.memory_budget_bytes);
  // At least 8 bytes (a double value) per state.
  EXPECT_GE(fits.bytes, 8 * static_cast<std::size_t>(fits.states));

  for (std::size_t budget : {std::size_t{1} << 20, std::size_t{50} << 20, fits.bytes - 1}) {
    SCOPED_TRACE("budget " + std::to_string(budget));
    p.memory_budget_bytes = budget;
    const StateEstimate est = planner.estimate(pr, p);
    EXPECT_EQ(est.status.code, ErrorCode::kOverMemoryBudget) << est.status.message;
    EXPECT_EQ(est.budget_bytes, budget);
    EXPECT_GT(est.bytes, est.budget_bytes);
    EXPECT_FALSE(est.status.message.empty());
    const PlanResult r = planner.plan(pr, p);
    EXPECT_EQ(r.status.code, ErrorCode::kOverMemoryBudget) << r.status.message;
    EXPECT_EQ(r.feasibility, Feasibility::kNotRun);
    EXPECT_EQ(r.value, 0.0);
    EXPECT_TRUE(r.jerk_mps3.empty());
    EXPECT_TRUE(r.trajectory.empty());
    // Once the row index fits, the refusal reports the full state count.
    if (budget > (std::size_t{10} << 20)) {
      EXPECT_EQ(est.states, fits.states);
      EXPECT_EQ(est.bytes, fits.bytes);
      EXPECT_EQ(est.rows, fits.rows);
    }
  }
  // The message names the estimate and the limit (in MiB for these sizes).
  p.memory_budget_bytes = std::size_t{50} << 20;
  const StateEstimate est = planner.estimate(pr, p);
  EXPECT_NE(est.status.message.find("50.0 MiB"), std::string::npos) << est.status.message;
  EXPECT_NE(est.status.message.find(std::to_string(fits.states)), std::string::npos) << est.status.message;
}

}  // namespace
}  // namespace merge::dmdp
