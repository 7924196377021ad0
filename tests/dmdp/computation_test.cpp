// The computation (docs/model.md §4): position thinning, threads, planner reuse, the kept
// value table and the size of the reachable lattice.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "brute_force.hpp"
#include "merge/dmdp/lattice.hpp"
#include "merge/dmdp/planner.hpp"
#include "random_problems.hpp"
#include "quanta.hpp"
#include "transition.hpp"

namespace merge::dmdp {
namespace {

using merge_test::BruteForce;
using merge_test::Case;
using merge_test::near_rel;

// Bit-identical results: value, feasibility, jerks, trajectory and the counting stats.
void expect_identical(const PlanResult& a, const PlanResult& b) {
  EXPECT_EQ(a.status.code, b.status.code);
  EXPECT_EQ(a.feasibility, b.feasibility);
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.jerk_mps3, b.jerk_mps3);
  EXPECT_EQ(a.truncated, b.truncated);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    EXPECT_EQ(a.trajectory[k].t_s, b.trajectory[k].t_s);
    EXPECT_EQ(a.trajectory[k].a_mps2, b.trajectory[k].a_mps2);
    EXPECT_EQ(a.trajectory[k].v_mps, b.trajectory[k].v_mps);
    EXPECT_EQ(a.trajectory[k].l_m, b.trajectory[k].l_m);
    EXPECT_EQ(a.trajectory[k].j_mps3, b.trajectory[k].j_mps3);
  }
  EXPECT_EQ(a.stats.states, b.stats.states);
  EXPECT_EQ(a.stats.state_action_pairs, b.stats.state_action_pairs);
  EXPECT_EQ(a.stats.rows, b.stats.rows);
  EXPECT_EQ(a.stats.bytes, b.stats.bytes);
}

std::vector<Case> medium_cases(unsigned seed, int n, int horizon) {
  std::mt19937_64 rng(seed);
  std::vector<Case> out;
  for (int i = 0; i < n; ++i) out.push_back(merge_test::random_medium_case(rng, horizon));
  return out;
}

// ---- Threads ------------------------------------------------------------------------------------

TEST(Threads, OneTwoThreeThreadsAreBitIdentical) {
  int feasible = 0, big = 0;
  for (const Case& c0 : medium_cases(51, 6, 16)) {
    Case c = c0;
    PlanOptions opt;
    opt.keep_values = true;
    c.params.threads = 1;
    const PlanResult r1 = plan(c.problem, c.params, opt);
    ASSERT_TRUE(r1.status.ok()) << r1.status.message;
    if (r1.feasible()) ++feasible;
    if (r1.stats.states > 50000) ++big;
    for (int t : {2, 3}) {
      SCOPED_TRACE("threads " + std::to_string(t));
      c.params.threads = t;
      const PlanResult rt = plan(c.problem, c.params, opt);
      expect_identical(r1, rt);
      // The whole value table, too.
      ASSERT_TRUE(r1.values && rt.values);
      ASSERT_EQ(r1.values->layers.size(), rt.values->layers.size());
      for (std::size_t k = 0; k < r1.values->layers.size(); ++k)
        EXPECT_EQ(r1.values->layers[k].value, rt.values->layers[k].value) << "layer " << k;
    }
  }
  EXPECT_GE(feasible, 3);
  EXPECT_GE(big, 3);  // lattices large enough to be split between the threads
}

TEST(Threads, ThinnedLatticeIsBitIdenticalAcrossThreads) {
  for (const Case& c0 : medium_cases(52, 3, 16)) {
    Case c = c0;
    c.params.thinning.cell_m = 0.25;
    c.params.threads = 1;
    const PlanResult r1 = plan(c.problem, c.params);
    ASSERT_TRUE(r1.status.ok()) << r1.status.message;
    c.params.threads = 2;
    expect_identical(r1, plan(c.problem, c.params));
  }
}

// ---- Thinning -----------------------------------------------------------------------------------

TEST(Thinning, FactorOneIsTheExactLattice) {
  for (const Case& c0 : medium_cases(53, 4, 14)) {
    Case c = c0;
    c.params.thinning = Thinning{};
    const PlanResult exact = plan(c.problem, c.params);
    ASSERT_TRUE(exact.status.ok()) << exact.status.message;
    c.params.thinning = Thinning{1, 0.0};
    expect_identical(exact, plan(c.problem, c.params));
    // A cell below half a quantum rounds to factor 1.
    c.params.thinning = Thinning{7, 0.4 * quanta_of(c.params).ql_m};
    expect_identical(exact, plan(c.problem, c.params));
  }
}

// Coarse cells approximate the exact lattice. Medium problems (dt 0.5, dj 1, 16 steps: ql = 2 cm)
// with 0.25 m cells (factor 12) and 0.5 m cells (factor 24): the value stays within a few percent.
TEST(Thinning, CoarseCellsStayCloseToTheExactValue) {
  double worst[2] = {0, 0};
  int n = 0, unsafe = 0, truncated = 0, thinned_plans = 0;
  for (const Case& c0 : medium_cases(54, 8, 16)) {
    Case c = c0;
    const PlanResult exact = plan(c.problem, c.params);
    ASSERT_TRUE(exact.status.ok()) << exact.status.message;
    if (!exact.feasible()) continue;
    ++n;
    int idx = 0;
    for (double cell : {0.25, 0.5}) {
      c.params.thinning = Thinning{1, cell};
      const PlanResult r = plan(c.problem, c.params);
      ASSERT_TRUE(r.status.ok()) << r.status.message;
      EXPECT_LT(r.stats.states, exact.stats.states);
      const double rel = r.feasible() ? std::fabs(r.value - exact.value) / exact.value : 1.0;
      worst[idx] = std::max(worst[idx], rel);
      EXPECT_LT(rel, 0.05) << "cell " << cell << ": " << r.value << " vs exact " << exact.value;
      // The thinned plan still integrates exactly (acceleration and speed are never thinned).
      if (r.feasible()) {
        ++thinned_plans;
        if (r.truncated) ++truncated;
        ASSERT_EQ(r.trajectory.size(), r.jerk_mps3.size() + 1);
        const BruteForce bf(c.problem, c.params);
        merge_test::Phys x{c.problem.ego.a_mps2, c.problem.ego.v_mps, c.problem.ego.l_m};
        bool safe = true;
        for (std::size_t k = 0; k < r.jerk_mps3.size(); ++k) {
          x = merge_test::integrate(x, r.jerk_mps3[k], c.params.dt_s);
          EXPECT_NEAR(r.trajectory[k + 1].l_m, x.l, 1e-8);
          EXPECT_NEAR(r.trajectory[k + 1].v_mps, x.v, 1e-9);
          if (bf.prohibited(static_cast<int>(k) + 1, x)) safe = false;
        }
        if (!safe) ++unsafe;  // thinning is an approximation: reported, not asserted
      }
      ++idx;
    }
    c.params.thinning = Thinning{};
  }
  std::printf("[ thinning ] %d feasible problems; worst relative value error: 0.25 m cells %.3g, "
              "0.5 m cells %.3g; %d thinned plans, %d truncated, %d entering a prohibited state\n",
              n, worst[0], worst[1], thinned_plans, truncated, unsafe);
  EXPECT_GE(n, 4);
}

// ---- Planner reuse ------------------------------------------------------------------------------

TEST(PlannerReuse, AThenBThenAEqualsFreshPlanners) {
  const std::vector<Case> cs = medium_cases(55, 3, 14);
  Case a = cs[0], b = cs[1], small = cs[2];
  b.params.threads = 2;                // a different pool size in between
  small.params.horizon_steps = 6;      // and a smaller lattice
  small.problem.obstacles.clear();
  const PlanResult fresh_a = plan(a.problem, a.params);
  const PlanResult fresh_b = plan(b.problem, b.params);
  const PlanResult fresh_s = plan(small.problem, small.params);
  Planner planner;
  expect_identical(planner.plan(a.problem, a.params), fresh_a);
  expect_identical(planner.plan(b.problem, b.params), fresh_b);
  expect_identical(planner.plan(a.problem, a.params), fresh_a);
  expect_identical(planner.plan(small.problem, small.params), fresh_s);
  expect_identical(planner.plan(a.problem, a.params), fresh_a);
  // A refused request in between leaves the planner usable.
  LatticeParams bad = a.params;
  bad.gamma = 2;
  EXPECT_EQ(planner.plan(a.problem, bad).status.code, ErrorCode::kInvalidGamma);
  expect_identical(planner.plan(a.problem, a.params), fresh_a);
}

// A planner reused over a random sequence of problems (exact and thinned lattices, growing and
// shrinking, 1 and 2 threads) gives what fresh planners give, values included: what one plan
// leaves in the reused memory (grids, tables, value arrays) never leaks into the next.
TEST(PlannerReuse, RandomSequenceEqualsFreshPlanners) {
  std::vector<Case> cs = medium_cases(57, 12, 12);
  const std::vector<Case> longer = medium_cases(58, 6, 18);
  cs.insert(cs.end(), longer.begin(), longer.end());
  std::mt19937_64 rng(57);
  Planner planner;
  PlanOptions opt;
  opt.keep_values = true;
  for (int i = 0; i < 40; ++i) {
    Case c = cs[static_cast<std::size_t>(merge_test::uni_int(rng, 0, static_cast<int>(cs.size()) - 1))];
    c.params.threads = merge_test::uni_int(rng, 1, 2);
    if (merge_test::uni_int(rng, 0, 1) == 1) c.params.thinning = Thinning{merge_test::uni_int(rng, 2, 9), 0.0};
    SCOPED_TRACE("step " + std::to_string(i));
    const PlanResult fresh = plan(c.problem, c.params, opt);
    const PlanResult reused = planner.plan(c.problem, c.params, opt);
    expect_identical(reused, fresh);
    ASSERT_TRUE(fresh.values && reused.values);
    ASSERT_EQ(fresh.values->layers.size(), reused.values->layers.size());
    for (std::size_t k = 0; k < fresh.values->layers.size(); ++k)
      EXPECT_EQ(fresh.values->layers[k].value, reused.values->layers[k].value) << "layer " << k;
  }
}

// ---- Value table --------------------------------------------------------------------------------

TEST(ValueTableTest, KeptValuesMatchThePlan) {
  for (const Case& c : medium_cases(56, 4, 12)) {
    PlanOptions opt;
    opt.keep_values = true;
    const PlanResult r = plan(c.problem, c.params, opt);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    ASSERT_NE(r.values, nullptr);
    const ValueTable& vt = *r.values;
    EXPECT_EQ(vt.layers.size(), static_cast<std::size_t>(c.params.horizon_steps) + 1);
    EXPECT_EQ(vt.value_at(vt.frame.initial), r.value);
    const auto cells = vt.best_over_time_position();
    ASSERT_FALSE(cells.empty());
    double best_t0 = -1;
    int n_t0 = 0;
    std::vector<double> best_k(vt.layers.size(), -1.0);
    for (const auto& cell : cells) {
      const auto k = static_cast<std::size_t>(std::lround(cell.t_s / c.params.dt_s));
      ASSERT_LT(k, best_k.size());
      EXPECT_NEAR(cell.t_s, static_cast<double>(k) * c.params.dt_s, 1e-12);
      best_k[k] = std::max(best_k[k], cell.value);
      if (k == 0) {
        best_t0 = std::max(best_t0, cell.value);
        ++n_t0;
        EXPECT_NEAR(cell.l_m, c.problem.ego.l_m, 1e-9);  // one state at t = 0
      }
    }
    EXPECT_EQ(n_t0, 1);
    EXPECT_EQ(best_t0, r.value);
    // The heat map's maximum per time is the maximum of the layer's stored values.
    for (std::size_t k = 0; k < vt.layers.size(); ++k) {
      double m = -1;
      for (double v : vt.layers[k].value) m = std::max(m, v);
      if (m >= 0) {
        EXPECT_EQ(best_k[k], m) << "layer " << k;
      }
    }
    // V along the greedy plan: value_at of the states the plan visits, against their
    // definition V(s_k) = r_k + gamma V(s_{k+1}) recomputed by the reference.
    if (r.feasible()) {
      const BruteForce bf(c.problem, c.params);
      LatticeIndex s = vt.frame.initial;
      merge_test::Phys x = bf.ego();
      double v_prev = vt.value_at(s);
      for (std::size_t k = 0; k < r.jerk_mps3.size(); ++k) {
        const double j = r.jerk_mps3[k];
        s = transition(s, static_cast<int>(std::lround(j / c.params.dj_mps3)));
        x = merge_test::integrate(x, j, c.params.dt_s);
        const double v_next = vt.value_at(s);
        ASSERT_GT(v_next, 0.0) << "k " << k + 1;
        const double rwd = bf.min_att(static_cast<int>(k) + 1, x.l) * bf.r_a(j) * bf.r_s(x);
        EXPECT_TRUE(near_rel(v_prev, rwd + c.params.gamma * v_next, 1e-12)) << "k " << k;
        v_prev = v_next;
      }
      EXPECT_TRUE(near_rel(v_prev, bf.r_s(x) / (1 - c.params.gamma), 1e-12));
    }
  }
}

TEST(ValueTableTest, NotKeptByDefault) {
  const Case c = medium_cases(57, 1, 8)[0];
  EXPECT_EQ(plan(c.problem, c.params).values, nullptr);
  PlanOptions opt;
  opt.extract_plan = false;
  const PlanResult r = plan(c.problem, c.params, opt);
  ASSERT_TRUE(r.status.ok());
  EXPECT_TRUE(r.jerk_mps3.empty());
  EXPECT_EQ(r.value, plan(c.problem, c.params).value);
}

// ---- Size of the reachable lattice --------------------------------------------------------------

// Breadth-first enumeration of the states reachable from the initial state through available
// actions (no prohibited states here), on the integer lattice anchored at the initial state.
std::int64_t count_reachable(const LatticeParams& p, const EgoState& ego) {
  const double qa = p.dj_mps3 * p.dt_s, qv = qa * p.dt_s / 2;
  const int n_j = static_cast<int>(std::floor(p.j_max_mps3 / p.dj_mps3));
  using S = std::tuple<long long, long long, long long>;  // (g, v, l) indices
  std::set<S> layer{{0, 0, 0}};
  std::int64_t total = 1;
  for (int k = 0; k < p.horizon_steps; ++k) {
    std::set<S> next;
    const double t1 = (k + 1) * p.dt_s;
    for (const auto& [g, v, l] : layer) {
      for (int i = -n_j; i <= n_j; ++i) {
        const long long g2 = g + i, v2 = v + 2 * g + i, l2 = l + 3 * v + 3 * g + i;
        const double a = ego.a_mps2 + static_cast<double>(g2) * qa;
        const double sp = ego.v_mps + ego.a_mps2 * t1 + static_cast<double>(v2) * qv;
        if (std::fabs(a) > p.a_max_mps2 || sp < 0 || sp > p.v_cap_mps) continue;
        next.insert({g2, v2, l2});
      }
    }
    total += static_cast<std::int64_t>(next.size());
    layer.swap(next);
  }
  return total;
}

TEST(LatticeSize, StateCountIsTheReachableSet) {
  const LatticeParams p = merge_test::medium_params(8);
  Problem pr;
  pr.speed_limit = SpeedLimit::constant(50);  // above v_cap: nothing prohibited
  for (const EgoState& e : {EgoState{0, 22, 0}, EgoState{0.37, 1.3, 5.5}, EgoState{-1.1, 33.9, 0}}) {
    pr.ego = e;
    const std::int64_t want = count_reachable(p, e);
    Planner planner;
    const StateEstimate est = planner.estimate(pr, p);
    ASSERT_TRUE(est.status.ok()) << est.status.message;
    const PlanResult r = planner.plan(pr, p);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    std::printf("[ lattice size ] v0 %.2f: reachable %lld, estimate %lld, plan %lld\n", e.v_mps,
                static_cast<long long>(want), static_cast<long long>(est.states),
                static_cast<long long>(r.stats.states));
    // The stored set is the row hull of the reachable set: not smaller, and not much larger.
    EXPECT_GE(est.states, want);
    EXPECT_LE(est.states, want + want / 10);
    EXPECT_EQ(r.stats.states, est.states);
    EXPECT_EQ(r.stats.rows, est.rows);
  }
}

// The reachable count of docs/model.md §5: dt 0.5, dj 1, v0 22, a_max 2, j_max 2, v_cap 35, 10 s: 2.4 million
// (count_reachable above gives exactly 2 412 169; too slow to run here under sanitizers).
TEST(LatticeSize, CountOfTheDocumentedCase) {
  LatticeParams p;
  p.dt_s = 0.5;
  p.dj_mps3 = 1.0;
  p.horizon_steps = 20;
  Problem pr;
  pr.ego = {0, 22, 0};
  pr.speed_limit = SpeedLimit::constant(50);
  Planner planner;
  const StateEstimate est = planner.estimate(pr, p);
  ASSERT_TRUE(est.status.ok()) << est.status.message;
  std::printf("[ lattice size ] docs/model.md §5 case: estimate %lld states (exactly reachable 2412169)\n",
              static_cast<long long>(est.states));
  EXPECT_GE(est.states, 2412169);
  EXPECT_LE(est.states, 2412169 + 2412169 / 10);
}

}  // namespace
}  // namespace merge::dmdp
