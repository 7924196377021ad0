// Properties of the model (docs/model.md §2, §3): termination and feasibility, safety of the
// greedy plan, the tie rule, the anchored lattice against an on-lattice start, the prediction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "brute_force.hpp"
#include "merge/dmdp/lattice.hpp"
#include "merge/dmdp/planner.hpp"
#include "merge/dmdp/problem.hpp"
#include "random_problems.hpp"

namespace merge::dmdp {
namespace {

using merge_test::BruteForce;
using merge_test::Case;
using merge_test::integrate;
using merge_test::near_rel;
using merge_test::Phys;

using merge_test::medium_params;

// Checks a plan independently of the library: every trajectory point is outside every
// prohibited zone (where zones act) and at or below the speed limit, obeys |a| <= a_max,
// 0 <= v <= v_cap, |j| <= j_max, and the points integrate the jerks.
void expect_safe_plan(const Problem& pr, const LatticeParams& p, const PlanResult& r) {
  ASSERT_EQ(r.jerk_mps3.size(), static_cast<std::size_t>(p.horizon_steps));
  ASSERT_EQ(r.trajectory.size(), r.jerk_mps3.size() + 1);
  Phys x{pr.ego.a_mps2, pr.ego.v_mps, pr.ego.l_m};
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    const TrajectoryPoint& tp = r.trajectory[k];
    SCOPED_TRACE("point " + std::to_string(k));
    EXPECT_NEAR(tp.t_s, static_cast<double>(k) * p.dt_s, 1e-12);
    EXPECT_NEAR(tp.a_mps2, x.a, 1e-9);
    EXPECT_NEAR(tp.v_mps, x.v, 1e-9);
    EXPECT_NEAR(tp.l_m, x.l, 1e-8);
    EXPECT_LE(std::fabs(tp.a_mps2), p.a_max_mps2 + 1e-12);
    EXPECT_GE(tp.v_mps, -1e-12);
    EXPECT_LE(tp.v_mps, p.v_cap_mps + 1e-12);
    EXPECT_LE(tp.v_mps, pr.speed_limit.at(tp.l_m) + 1e-12);
    if (tp.l_m >= pr.zones_from_m) {
      for (const Obstacle& o : pr.obstacles) {
        const ZoneBounds& z = o.at_step[k];
        EXPECT_FALSE(tp.l_m >= z.pr_m && tp.l_m <= z.pf_m)
            << "l " << tp.l_m << " in [" << z.pr_m << ", " << z.pf_m << "]";
      }
    }
    if (k < r.jerk_mps3.size()) {
      const double j = r.jerk_mps3[k];
      EXPECT_LE(std::fabs(j), p.j_max_mps3 + 1e-12);
      EXPECT_NEAR(j / p.dj_mps3, std::round(j / p.dj_mps3), 1e-9);  // a lattice action
      EXPECT_EQ(tp.j_mps3, j);
      x = integrate(x, j, p.dt_s);
    }
  }
}

// ---- Termination and feasibility ----------------------------------------------------------------

// A zone that at the last step covers every reachable position: every sequence ends in S_Tp.
TEST(Feasibility, EverySequenceProhibitedByAZoneHasValueExactlyZero) {
  const LatticeParams p = medium_params(8);
  Problem pr;
  pr.ego = {0.3, 20.0, 0.0};
  pr.speed_limit = SpeedLimit::constant(30);
  Obstacle o;
  o.at_step.assign(9, ZoneBounds{-1000, -999, -998, -997});
  o.at_step[8] = {0, 10, 200, 210};  // reachable positions at 4 s are within 60..100 m
  pr.obstacles.push_back(o);
  PlanOptions opt;
  opt.keep_values = true;
  const PlanResult r = plan(pr, p, opt);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.feasibility, Feasibility::kNoSafeSequence);
  EXPECT_EQ(r.value, 0.0);
  EXPECT_FALSE(r.feasible());
  ASSERT_NE(r.values, nullptr);
  // Every state that received a value has value exactly 0.
  for (const ValueLayer& layer : r.values->layers)
    for (double v : layer.value) ASSERT_EQ(v, 0.0) << "k " << layer.k;
}

// The speed limit falls to 1 m/s 5 m ahead: at 20 m/s the ego cannot slow down in time.
TEST(Feasibility, EverySequenceProhibitedByTheSpeedLimitHasValueExactlyZero) {
  const LatticeParams p = medium_params(6);
  Problem pr;
  pr.ego = {0.0, 20.0, 0.0};
  pr.speed_limit = SpeedLimit{{{0.0, 25.0}, {5.0, 1.0}}};
  const PlanResult r = plan(pr, p);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.feasibility, Feasibility::kNoSafeSequence);
  EXPECT_EQ(r.value, 0.0);
}

// Two vehicles' zones close in from both sides and meet at the last step.
TEST(Feasibility, ClosingZonesLeaveNoSafeSequence) {
  const LatticeParams p = medium_params(10);
  Problem pr;
  pr.ego = {0.0, 20.0, 0.0};
  pr.speed_limit = SpeedLimit::constant(30);
  // Ahead: 30 m ahead at 14 m/s, prohibited within 15 m of it: [15 + 14t, 45 + 14t]. Behind:
  // 30 m back at 26 m/s: [-45 + 26t, -15 + 26t]. The gap between them, (-15 + 26t, 15 + 14t),
  // closes at t = 2.5 s, when the zones cover [20, 80] and the ego is within 50 +- 6.25 m
  // (|a| <= 2 m/s^2 over 2.5 s from a0 = 0): every sequence is prohibited by k = 5.
  pr.obstacles.push_back(predict_constant_speed(30, 14, ZoneOffsets{-20, -15, 15, 20}, p.dt_s, 10));
  pr.obstacles.push_back(predict_constant_speed(-30, 26, ZoneOffsets{-20, -15, 15, 20}, p.dt_s, 10));
  const PlanResult r = plan(pr, p);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.feasibility, Feasibility::kNoSafeSequence);
  EXPECT_EQ(r.value, 0.0);
}

TEST(Feasibility, InitialStateInsideAZoneOrAboveTheLimitIsProhibited) {
  const LatticeParams p = medium_params(6);
  Problem base;
  base.ego = {0.0, 20.0, 10.0};
  base.speed_limit = SpeedLimit::constant(30);
  {
    Problem pr = base;
    pr.obstacles.push_back(predict_constant_speed(12.5, 20, ZoneOffsets{-30, -5, 5, 30}, p.dt_s, 6));
    const PlanResult r = plan(pr, p);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_EQ(r.feasibility, Feasibility::kInitialStateProhibited);
    EXPECT_EQ(r.value, 0.0);
    // The same vehicle where zones do not act yet (they start 1 m ahead of the ego): feasible.
    pr.zones_from_m = 11.0;
    const PlanResult r2 = plan(pr, p);
    ASSERT_TRUE(r2.status.ok()) << r2.status.message;
    EXPECT_NE(r2.feasibility, Feasibility::kInitialStateProhibited);
  }
  {
    // The zone bounds are closed: l0 = 10 exactly at pr, or exactly at pf, is prohibited
    // (the anchored lattice puts the initial state exactly at l0).
    for (const ZoneBounds& z0 : {ZoneBounds{0, 10.0, 20, 30}, ZoneBounds{0, 1, 10.0, 30}}) {
      Problem pr = base;
      Obstacle o;
      o.at_step.assign(7, ZoneBounds{-1000, -999, -998, -997});
      o.at_step[0] = z0;
      pr.obstacles.push_back(o);
      const PlanResult r = plan(pr, p);
      ASSERT_TRUE(r.status.ok()) << r.status.message;
      EXPECT_EQ(r.feasibility, Feasibility::kInitialStateProhibited) << "zone [" << z0.pr_m << ", " << z0.pf_m << "]";
    }
  }
  {
    Problem pr = base;
    pr.speed_limit = SpeedLimit{{{0, 30}, {8, 30}, {12, 18}}};  // 24 m/s at l = 10
    const PlanResult r = plan(pr, p);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_NE(r.feasibility, Feasibility::kInitialStateProhibited);  // 20 <= 24
    pr.speed_limit = SpeedLimit{{{0, 30}, {8, 30}, {9, 19.5}}};      // 19.5 m/s at l = 10
    const PlanResult r2 = plan(pr, p);
    ASSERT_TRUE(r2.status.ok()) << r2.status.message;
    EXPECT_EQ(r2.feasibility, Feasibility::kInitialStateProhibited);
    EXPECT_EQ(r2.value, 0.0);
    // Exactly at the limit is allowed (prohibited is v > v_max).
    pr.speed_limit = SpeedLimit::constant(20.0);
    const PlanResult r3 = plan(pr, p);
    ASSERT_TRUE(r3.status.ok()) << r3.status.message;
    EXPECT_TRUE(r3.feasible());
  }
}

// ---- Safety of the greedy plan ------------------------------------------------------------------

TEST(GreedyPlan, PositiveValueMeansASafePlanWhoseReturnIsTheValue) {
  std::mt19937_64 rng(31);
  int feasible = 0, total = 0, constrained = 0;
  for (int i = 0; i < 16; ++i) {
    const Case c = merge_test::random_medium_case(rng, 12 + i % 5);
    const PlanResult r = plan(c.problem, c.params);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    ++total;
    // Do the vehicles change the plan? (Otherwise the safety check below proves little.)
    Case free = c;
    free.problem.obstacles.clear();
    const PlanResult rf = plan(free.problem, free.params);
    if (rf.jerk_mps3 != r.jerk_mps3) ++constrained;
    if (r.value <= 0) {
      EXPECT_FALSE(r.feasible());
      continue;
    }
    ++feasible;
    EXPECT_TRUE(r.feasible());
    EXPECT_FALSE(r.truncated);
    SCOPED_TRACE("case " + std::to_string(i));
    expect_safe_plan(c.problem, c.params, r);
    // The discounted rewards along the plan add up to the value (no action leads to V = 0).
    const BruteForce bf(c.problem, c.params);
    EXPECT_TRUE(near_rel(bf.sequence_return(r.jerk_mps3), r.value, 1e-12))
        << bf.sequence_return(r.jerk_mps3) << " vs " << r.value;
    // And no single-step deviation from the plan's first action does better.
    for (int i_j = -bf.n_j(); i_j <= bf.n_j(); ++i_j) {
      std::vector<double> alt = r.jerk_mps3;
      alt[0] = i_j * c.params.dj_mps3;
      const double ret = bf.sequence_return(alt);
      if (!std::isnan(ret)) {
        EXPECT_LE(ret, r.value * (1 + 1e-12));
      }
    }
  }
  std::printf("[ greedy plan ] %d of %d medium problems feasible, %d where the vehicles change the plan\n",
              feasible, total, constrained);
  EXPECT_GE(feasible, 8);
  EXPECT_GE(constrained, 6);
}

// ---- Tie rule -----------------------------------------------------------------------------------

// A mirror-symmetric problem: a0 = 0, a speed limit so high that the speed factor is exactly
// exp(-1) everywhere ((v - 1e20)/1e20 == -1 in doubles), no zone except a thin one on the free
// path at k = 1 which prohibits j = 0 only. Then j = +i and j = -i lead to mirror subtrees whose
// values are computed by the same operations on the same numbers: Q(+1) == Q(-1) exactly, and
// the rule takes the negative jerk.
TEST(TieRule, ExactlyEqualQGoesToTheNegativeJerk) {
  for (int n_j : {1, 2}) {
    for (int horizon : {1, 3, 5}) {
      LatticeParams p = medium_params(horizon);
      p.j_max_mps3 = n_j * p.dj_mps3;
      p.a_max_mps2 = 2.2;
      p.gamma = 0.9;
      Problem pr;
      pr.ego = {0.0, 17.3, 5.1};
      pr.speed_limit = SpeedLimit::constant(1e20);
      const double ql = p.dj_mps3 * p.dt_s * p.dt_s * p.dt_s / 6;  // 1/48 m
      const double base = 5.1 + 17.3 * p.dt_s;                      // free path at k = 1
      Obstacle o;
      o.at_step.assign(static_cast<std::size_t>(horizon) + 1, ZoneBounds{-1000, -999, -998, -997});
      o.at_step[1] = {base - 0.7 * ql, base - 0.4 * ql, base + 0.4 * ql, base + 0.7 * ql};
      pr.obstacles.push_back(o);
      SCOPED_TRACE("n_j " + std::to_string(n_j) + " horizon " + std::to_string(horizon));
      // The reference sees the exact tie too, and that the best is |j| = 1.
      const BruteForce bf(pr, p);
      const Phys s0 = bf.ego();
      EXPECT_EQ(bf.q(0, s0, 0), 0.0);
      EXPECT_EQ(bf.q(0, s0, -1), bf.q(0, s0, 1));
      EXPECT_GT(bf.q(0, s0, -1), 0.0);
      if (n_j == 2) {
        EXPECT_GT(bf.q(0, s0, -1), bf.q(0, s0, -2));
      }
      const PlanResult r = plan(pr, p);
      ASSERT_TRUE(r.status.ok()) << r.status.message;
      ASSERT_TRUE(r.feasible());
      EXPECT_TRUE(near_rel(r.value, bf.value(0, s0), 1e-12));
      ASSERT_FALSE(r.jerk_mps3.empty());
      EXPECT_EQ(r.jerk_mps3[0], -p.dj_mps3);
      // Same with threads: the tie must not depend on the order of evaluation.
      p.threads = 3;
      const PlanResult r3 = plan(pr, p);
      ASSERT_FALSE(r3.jerk_mps3.empty());
      EXPECT_EQ(r3.jerk_mps3[0], -p.dj_mps3);
    }
  }
}

// Ties at later steps: the symmetric problem with no zone at all. From a0 = 0 the best is to
// keep j = 0 throughout (r_a = 1, accel factor 1, speed factor exp(-1) for all): V is the
// straight-line return and every action of the plan is 0; the same problem with a zone on the
// free path at k = 2 makes the plan deviate, and at the first deviation (an exact tie between
// +j and -j by symmetry) the jerk is negative.
TEST(TieRule, SymmetricProblemPrefersZeroThenNegative) {
  LatticeParams p = medium_params(4);
  p.a_max_mps2 = 2.2;
  p.gamma = 0.8;
  Problem pr;
  pr.ego = {0.0, 12.7, -3.3};
  pr.speed_limit = SpeedLimit::constant(1e20);
  const PlanResult r0 = plan(pr, p);
  ASSERT_TRUE(r0.feasible());
  for (double j : r0.jerk_mps3) EXPECT_EQ(j, 0.0);
  // V = sum_{k<4} 0.8^k e^-1 + 0.8^4 e^-1 / 0.2 = e^-1 (1 - 0.8^4)/0.2 + e^-1 0.8^4 / 0.2 = 5 e^-1.
  EXPECT_NEAR(r0.value, 5 * std::exp(-1.0), 1e-12);

  const double ql = p.dj_mps3 * p.dt_s * p.dt_s * p.dt_s / 6;
  const double base2 = -3.3 + 12.7 * 2 * p.dt_s;  // free path at k = 2
  Obstacle o;
  o.at_step.assign(5, ZoneBounds{-1000, -999, -998, -997});
  o.at_step[2] = {base2 - 0.5 * ql, base2 - 0.4 * ql, base2 + 0.4 * ql, base2 + 0.5 * ql};
  pr.obstacles.push_back(o);
  const PlanResult r = plan(pr, p);
  ASSERT_TRUE(r.feasible());
  const BruteForce bf(pr, p);
  EXPECT_TRUE(near_rel(r.value, bf.value(0, bf.ego()), 1e-12));
  ASSERT_EQ(r.jerk_mps3.size(), 4u);
  std::size_t first = 0;
  while (first < 4 && r.jerk_mps3[first] == 0.0) ++first;
  ASSERT_LT(first, 2u);  // the path must leave the free path before k = 2
  EXPECT_LT(r.jerk_mps3[first], 0.0) << "first deviation at step " << first;
  EXPECT_EQ(first, static_cast<std::size_t>(bf.best_action(0, bf.ego()) == 0 ? 1 : 0));
}

// ---- Anchored against global origin -------------------------------------------------------------

// dt 0.5, dj 1.5: qa 0.75, qv 0.1875, ql 1/32, all exact binary fractions, so a state on the
// global lattice has the same physical values in both frames, bit for bit.
TEST(Origin, AnchoredEqualsGlobalForAnOnLatticeStart) {
  std::mt19937_64 rng(41);
  int feasible = 0;
  for (int trial = 0; trial < 8; ++trial) {
    LatticeParams p;
    p.dt_s = 0.5;
    p.dj_mps3 = 1.5;
    p.j_max_mps3 = 3.0;
    p.a_max_mps2 = 2.4;
    p.v_cap_mps = 35.0;
    p.horizon_steps = 10 + trial % 3;
    Problem pr;
    pr.ego = {0.75 * merge_test::uni_int(rng, -2, 2), 0.1875 * merge_test::uni_int(rng, 90, 120),
              0.03125 * merge_test::uni_int(rng, -200, 200)};
    pr.speed_limit = SpeedLimit{{{pr.ego.l_m + merge_test::uni(rng, 10, 40), pr.ego.v_mps + merge_test::uni(rng, 1, 3)},
                                 {pr.ego.l_m + merge_test::uni(rng, 60, 100), pr.ego.v_mps + merge_test::uni(rng, 3, 8)}}};
    pr.zones_from_m = pr.ego.l_m + merge_test::uni(rng, 0, 20);
    pr.obstacles.push_back(predict_constant_speed(pr.ego.l_m + merge_test::uni(rng, 20, 40),
                                                  pr.ego.v_mps + merge_test::uni(rng, -2, 2),
                                                  ZoneOffsets{-25.3, -8.7, 8.1, 24.9}, p.dt_s, p.horizon_steps));
    pr.obstacles.push_back(predict_constant_speed(pr.ego.l_m - merge_test::uni(rng, 20, 40),
                                                  pr.ego.v_mps + merge_test::uni(rng, -1, 3),
                                                  ZoneOffsets{-22.1, -7.9, 9.3, 23.3}, p.dt_s, p.horizon_steps));
    SCOPED_TRACE("trial " + std::to_string(trial));
    p.origin = Origin::kAnchored;
    const PlanResult a = plan(pr, p);
    p.origin = Origin::kGlobal;
    const PlanResult g = plan(pr, p);
    ASSERT_TRUE(a.status.ok() && g.status.ok());
    EXPECT_EQ(a.feasibility, g.feasibility);
    EXPECT_TRUE(near_rel(a.value, g.value, 1e-13)) << a.value << " vs " << g.value;
    EXPECT_EQ(a.jerk_mps3, g.jerk_mps3);
    ASSERT_EQ(a.trajectory.size(), g.trajectory.size());
    for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
      EXPECT_NEAR(a.trajectory[k].a_mps2, g.trajectory[k].a_mps2, 1e-12);
      EXPECT_NEAR(a.trajectory[k].v_mps, g.trajectory[k].v_mps, 1e-12);
      EXPECT_NEAR(a.trajectory[k].l_m, g.trajectory[k].l_m, 1e-12);
    }
    EXPECT_EQ(a.stats.states, g.stats.states);
    if (a.feasible()) ++feasible;
  }
  EXPECT_GE(feasible, 4);
}

// An off-lattice start in the global frame is rounded: its plan starts from the rounded state.
TEST(Origin, GlobalFrameStartsFromTheRoundedState) {
  LatticeParams p = medium_params(6);
  p.origin = Origin::kGlobal;
  Problem pr;
  pr.ego = {0.2, 20.04, 0.3};  // qa 0.5, qv 0.125, ql 1/48: rounds to (0, 20.0, 14/48)
  pr.speed_limit = SpeedLimit::constant(25);
  const PlanResult r = plan(pr, p);
  ASSERT_TRUE(r.feasible());
  EXPECT_NEAR(r.trajectory[0].a_mps2, 0.0, 1e-12);
  EXPECT_NEAR(r.trajectory[0].v_mps, 20.0, 1e-12);
  EXPECT_NEAR(r.trajectory[0].l_m, 14.0 / 48.0, 1e-12);
}

// Closed-loop re-planning every 0.1 s (docs/model.md §1.4): apply the first jerk of each plan
// for 0.1 s (equations of motion), then re-plan from the measured state, which is off every
// fixed lattice. The ego is 13 m/s below a constant limit with no vehicles, so the plans start by
// accelerating (j = +1: from (0, 12) the plan is 1 0 0 ... -1). With the anchored lattice the
// acceleration builds up although each period changes it by only 0.1 m/s^2 (< qa/2 = 0.25), and
// the speed rises towards the limit without passing it.
TEST(ClosedLoop, AnchoredLatticeDoesNotFreezeTheAcceleration) {
  LatticeParams p = medium_params(12);
  Problem pr;
  pr.speed_limit = SpeedLimit::constant(25);
  Phys x{0.0, 12.0, 0.0};
  double a_peak = 0;
  Planner planner;
  for (int step = 0; step < 40; ++step) {
    pr.ego = {x.a, x.v, x.l};
    const PlanResult r = planner.plan(pr, p);
    ASSERT_TRUE(r.feasible()) << "step " << step;
    EXPECT_EQ(r.trajectory.front().a_mps2, x.a);  // the plan starts at the measured state
    EXPECT_EQ(r.trajectory.front().v_mps, x.v);
    x = integrate(x, r.jerk_mps3.front(), 0.1);
    a_peak = std::max(a_peak, x.a);
  }
  EXPECT_GT(a_peak, 0.3) << "acceleration never built up";
  EXPECT_GT(x.v, 13.0);
  EXPECT_LE(x.v, 25.0);
}

// ---- Prediction ---------------------------------------------------------------------------------

TEST(Prediction, ConstantSpeedZonesAreOffsetsAroundTheLinearPrediction) {
  const ZoneOffsets off{-41.5, -14.25, 16.5, 38.75};
  const Obstacle o = predict_constant_speed(55.5, 22.2, off, 0.4, 25);
  ASSERT_EQ(o.at_step.size(), 26u);
  for (int k = 0; k <= 25; ++k) {
    const double p = 55.5 + 22.2 * 0.4 * k;  // [m]
    const ZoneBounds& z = o.at_step[static_cast<std::size_t>(k)];
    EXPECT_NEAR(z.cr_m, p - 41.5, 1e-11);
    EXPECT_NEAR(z.pr_m, p - 14.25, 1e-11);
    EXPECT_NEAR(z.pf_m, p + 16.5, 1e-11);
    EXPECT_NEAR(z.cf_m, p + 38.75, 1e-11);
  }
}

TEST(SpeedLimitProfile, PiecewiseLinearAndConstantBeyondTheEnds) {
  const SpeedLimit sl{{{10, 20}, {30, 30}, {40, 10}}};
  EXPECT_DOUBLE_EQ(sl.at(-100), 20);
  EXPECT_DOUBLE_EQ(sl.at(10), 20);
  EXPECT_DOUBLE_EQ(sl.at(20), 25);
  EXPECT_DOUBLE_EQ(sl.at(30), 30);
  EXPECT_DOUBLE_EQ(sl.at(35), 20);
  EXPECT_DOUBLE_EQ(sl.at(40), 10);
  EXPECT_DOUBLE_EQ(sl.at(1e6), 10);
  EXPECT_DOUBLE_EQ(SpeedLimit::constant(13.5).at(-7), 13.5);
}

}  // namespace
}  // namespace merge::dmdp
