// The planner's value of the initial state, its first action and its whole greedy plan against
// an exhaustive enumeration of all action sequences (brute_force.hpp), on random small problems,
// and against values derived by hand.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include "brute_force.hpp"
#include "merge/dmdp/lattice.hpp"
#include "merge/dmdp/planner.hpp"
#include "random_problems.hpp"
#include "transition.hpp"

namespace merge::dmdp {
namespace {

using merge_test::BruteForce;
using merge_test::Case;
using merge_test::integrate;
using merge_test::near_rel;
using merge_test::Phys;

constexpr double kRelTol = 1e-12;

int action_index(double j_mps3, double dj) { return static_cast<int>(std::lround(j_mps3 / dj)); }

int g_clear_first_actions = 0;  // first actions compared exactly (no near tie)

// Checks one random problem; returns 0 initial prohibited, 1 no safe sequence, 2 feasible.
int check_case(const Case& c, std::mt19937_64& rng, int id) {
  SCOPED_TRACE("case " + std::to_string(id));
  PlanOptions opt;
  opt.keep_values = true;
  const PlanResult r = plan(c.problem, c.params, opt);
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  if (!r.status.ok()) return -1;
  const BruteForce bf(c.problem, c.params);
  const Phys s0 = bf.ego();
  if (bf.prohibited(0, s0)) {
    EXPECT_EQ(r.feasibility, Feasibility::kInitialStateProhibited);
    EXPECT_EQ(r.value, 0.0);
    return 0;
  }
  const double want = bf.value(0, s0);
  if (want == 0.0) {
    EXPECT_EQ(r.feasibility, Feasibility::kNoSafeSequence);
    EXPECT_EQ(r.value, 0.0);
    return 1;
  }
  EXPECT_EQ(r.feasibility, Feasibility::kFeasible);
  EXPECT_TRUE(near_rel(r.value, want, kRelTol)) << "value " << r.value << " brute force " << want;

  // First action: the brute force's choice when it is clear; otherwise an optimal one.
  EXPECT_EQ(r.jerk_mps3.size(), static_cast<std::size_t>(bf.n_t()));
  if (r.jerk_mps3.empty()) return 2;
  const int got_first = action_index(r.jerk_mps3.front(), bf.dj());
  const int want_first = bf.best_action(0, s0);
  double second = -1.0;
  for (int i = -bf.n_j(); i <= bf.n_j(); ++i)
    if (i != want_first) second = std::fmax(second, bf.q(0, s0, i));
  const double best_q = bf.q(0, s0, want_first);
  if (best_q - second > 1e-9 * best_q) {
    EXPECT_EQ(got_first, want_first) << "Q best " << best_q << " second " << second;
    ++g_clear_first_actions;
  } else {
    EXPECT_TRUE(near_rel(bf.q(0, s0, got_first), best_q, kRelTol));
  }

  // The whole greedy sequence is admissible and its return is the value.
  const double ret = bf.sequence_return(r.jerk_mps3);
  EXPECT_TRUE(near_rel(ret, want, kRelTol)) << "return of the greedy sequence " << ret << " value " << want;

  // The trajectory integrates the jerk sequence with the equations of motion.
  EXPECT_EQ(r.trajectory.size(), r.jerk_mps3.size() + 1);
  Phys x = s0;
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    const TrajectoryPoint& tp = r.trajectory[k];
    EXPECT_NEAR(tp.t_s, static_cast<double>(k) * bf.dt(), 1e-12);
    EXPECT_NEAR(tp.a_mps2, x.a, 1e-10);
    EXPECT_NEAR(tp.v_mps, x.v, 1e-10);
    EXPECT_NEAR(tp.l_m, x.l, 1e-9);
    if (k < r.jerk_mps3.size()) {
      EXPECT_EQ(tp.j_mps3, r.jerk_mps3[k]);
      x = integrate(x, r.jerk_mps3[k], bf.dt());
    } else {
      EXPECT_EQ(tp.j_mps3, 0.0);
    }
  }

  // The kept value table: V at the initial state, and at states on random walks.
  EXPECT_TRUE(r.values != nullptr);
  if (r.values) {
    const ValueTable& vt = *r.values;
    EXPECT_EQ(vt.value_at(vt.frame.initial), r.value);
    for (int walk = 0; walk < 6; ++walk) {
      LatticeIndex s = vt.frame.initial;
      Phys p = s0;
      for (int k = 0; k < bf.n_t(); ++k) {
        const int i_j = merge_test::uni_int(rng, -bf.n_j(), bf.n_j());
        const Phys n = integrate(p, i_j * bf.dj(), bf.dt());
        if (!bf.available(n)) break;
        s = transition(s, i_j);
        p = n;
        const double v_want = bf.value_any(k + 1, p);
        const double v_got = vt.value_at(s);
        EXPECT_TRUE(near_rel(v_got, v_want, kRelTol))
            << "V at k " << s.k << " g " << s.g << " v " << s.v << " l " << s.l << ": " << v_got
            << " brute force " << v_want;
        if (v_want == 0.0 && bf.prohibited(k + 1, p)) break;
      }
    }
  }
  return 2;
}

/// Checks `n` random small problems drawn from `rng` (each changed by `adjust` first, which may
/// draw from `rng` too) and counts their outcomes, indexed as check_case returns them. Stops at
/// a fatal failure.
std::array<int, 3> check_random_cases(std::mt19937_64& rng, int n,
                                      const std::function<void(Case&)>& adjust = {}) {
  std::array<int, 3> counts{0, 0, 0};
  for (int i = 0; i < n; ++i) {
    Case c = merge_test::random_small_case(rng);
    if (adjust) adjust(c);
    const int kind = check_case(c, rng, i);
    if (kind >= 0) ++counts[static_cast<std::size_t>(kind)];
    if (::testing::Test::HasFatalFailure()) break;
  }
  return counts;
}

TEST(BruteForce, RandomSmallProblemsMatchExhaustiveEnumeration) {
  std::mt19937_64 rng(20240601);
  int with_zones_from = 0, with_vehicles = 0;
  constexpr int kProblems = 1500;
  g_clear_first_actions = 0;
  const std::array<int, 3> counts = check_random_cases(rng, kProblems, [&](Case& c) {
    if (std::isfinite(c.problem.zones_from_m)) ++with_zones_from;
    if (!c.problem.obstacles.empty()) ++with_vehicles;
  });
  if (HasFatalFailure()) return;
  std::printf("[ brute force ] %d problems: %d feasible (%d with a clear first action), %d no safe "
              "sequence, %d initial prohibited; %d with vehicles, %d with finite zones_from\n",
              kProblems, counts[2], g_clear_first_actions, counts[1], counts[0], with_vehicles,
              with_zones_from);
  // The sample must exercise every outcome, or the comparison proves little.
  EXPECT_GE(counts[2], 600);
  EXPECT_GE(g_clear_first_actions, 500);
  EXPECT_GE(counts[1], 100);
  EXPECT_GE(counts[0], 100);
  EXPECT_GE(with_vehicles, 900);
  EXPECT_GE(with_zones_from, 500);
}

// Other random problems, solved with 2 worker threads.
TEST(BruteForce, RandomSmallProblemsWithTwoThreads) {
  std::mt19937_64 rng(77);
  check_random_cases(rng, 60, [](Case& c) { c.params.threads = 2; });
}

// End-of-horizon condition (Problem::terminal) on other random problems: speed rows of 0.5 to
// 2 m/s, each row forbidding zero to three position intervals around the free-motion end position.
TEST(BruteForce, TerminalSetMatchesExhaustiveEnumeration) {
  std::mt19937_64 rng(31337);
  const std::array<int, 3> counts = check_random_cases(rng, 400, [&rng](Case& c) {
    const double t_end = c.params.horizon_steps * c.params.dt_s;
    const double l_end = merge_test::free_position(c.problem.ego, t_end);
    TerminalSet& ts = c.problem.terminal;
    ts.speed_step_mps = merge_test::uni(rng, 0.5, 2.0);
    const double v_end = c.problem.ego.v_mps + c.problem.ego.a_mps2 * t_end;
    const int rows = static_cast<int>(std::ceil((v_end + 4.0) / ts.speed_step_mps));
    ts.forbidden.resize(static_cast<std::size_t>(std::max(rows, 1)));
    for (auto& row : ts.forbidden) {
      double lo = l_end + merge_test::uni(rng, -4.0, 0.0) * c.params.dt_s;
      for (int b = merge_test::uni_int(rng, 0, 3); b > 0; --b) {
        const double hi = lo + merge_test::uni(rng, 0.3, 4.0);
        row.push_back({lo, hi});
        lo = hi + merge_test::uni(rng, 0.3, 4.0);
      }
    }
  });
  if (HasFatalFailure()) return;
  std::printf("[ brute force ] terminal set: %d feasible, %d no safe sequence, %d initial prohibited\n",
              counts[2], counts[1], counts[0]);
  EXPECT_GE(counts[2], 100);
  EXPECT_GE(counts[1], 40);
}

// ---- Hand-computed cases ------------------------------------------------------------------------

double ra(double j, double norm) { return std::exp(-(j / norm) * (j / norm)); }
double rs(double a, double a_norm, double v, double vmax) {
  return std::exp(-(a / a_norm) * (a / a_norm)) * std::exp(-((v - vmax) / vmax) * ((v - vmax) / vmax));
}

// Horizon 1, no vehicles: V = max_j [r_a(j) r_s(s') + gamma r_s(s')/(1-gamma)] over the
// available, non-prohibited successors.
TEST(HandComputed, HorizonOneNoVehiclesIsTheBestOneStepReturn) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    LatticeParams p;
    p.dt_s = merge_test::uni(rng, 0.3, 1.0);
    p.dj_mps3 = merge_test::uni(rng, 0.4, 1.2);
    p.j_max_mps3 = 2.4 * p.dj_mps3;            // n_j = 2
    p.a_max_mps2 = 3.3 * p.dj_mps3 * p.dt_s;   // n_g = 3
    p.v_cap_mps = 40;
    p.horizon_steps = 1;
    p.gamma = merge_test::uni(rng, 0.6, 0.95);
    Problem pr;
    pr.ego = {merge_test::uni(rng, -1, 1) * p.a_max_mps2 * 0.5, merge_test::uni(rng, 10, 20), 3.0};
    const double vmax = pr.ego.v_mps + merge_test::uni(rng, 0.2, 3.0);
    pr.speed_limit = SpeedLimit::constant(vmax);
    double best = 0;
    const double a_norm = 3 * p.dj_mps3 * p.dt_s, j_norm = 2 * p.dj_mps3;
    for (int i = -2; i <= 2; ++i) {
      const double j = i * p.dj_mps3, dt = p.dt_s;
      const double a = pr.ego.a_mps2 + j * dt;
      const double v = pr.ego.v_mps + pr.ego.a_mps2 * dt + j * dt * dt / 2;
      if (std::fabs(a) > p.a_max_mps2 || v > vmax) continue;  // unavailable or prohibited: Q = 0
      const double s = rs(a, a_norm, v, vmax);
      best = std::fmax(best, ra(j, j_norm) * s + p.gamma * s / (1 - p.gamma));
    }
    const PlanResult r = plan(pr, p);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_TRUE(near_rel(r.value, best, kRelTol)) << r.value << " vs " << best;
  }
}

// dt 1, dj 1, j_max 1, a_max 1, gamma 0.75, limit 10 m/s, ego (0, 10, 0):
// j = +1 gives v' = 10.5 > 10 (prohibited, Q = 0); j = 0 keeps (0, 10): r = 1 * 1 * 1,
// V(s') = 1/(1 - 0.75) = 4, Q = 1 + 0.75 * 4 = 4; j = -1: a' = -1, v' = 9.5,
// r_s = e^-1 e^-0.0025, Q = r_s (e^-1 + 3) ~ 1.24. So V = 4 exactly and the first action is 0.
TEST(HandComputed, HorizonOneAtTheLimitKeepsSpeed) {
  LatticeParams p;
  p.dt_s = 1;
  p.dj_mps3 = 1;
  p.j_max_mps3 = 1;
  p.a_max_mps2 = 1;
  p.v_cap_mps = 100;
  p.horizon_steps = 1;
  p.gamma = 0.75;
  Problem pr;
  pr.ego = {0, 10, 0};
  pr.speed_limit = SpeedLimit::constant(10);
  for (Origin o : {Origin::kAnchored, Origin::kGlobal}) {
    p.origin = o;
    const PlanResult r = plan(pr, p);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_EQ(r.feasibility, Feasibility::kFeasible);
    EXPECT_DOUBLE_EQ(r.value, 4.0);
    ASSERT_EQ(r.jerk_mps3.size(), 1u);
    EXPECT_EQ(r.jerk_mps3[0], 0.0);
  }
}

// Same lattice, ego (1, 9.2, 0): j = +1 gives a' = 2 > a_max (unavailable); j = 0 gives
// v' = 9.2 + 1 = 10.2 > 10 (prohibited); j = -1 gives a' = 0, v' = 9.2 + 1 - 0.5 = 9.7:
// r_s = exp(-(0.3/10)^2), r_a = e^-1, Q = r_s (e^-1 + 0.75/0.25). First action -1.
TEST(HandComputed, HorizonOneForcedBraking) {
  LatticeParams p;
  p.dt_s = 1;
  p.dj_mps3 = 1;
  p.j_max_mps3 = 1;
  p.a_max_mps2 = 1;
  p.v_cap_mps = 100;
  p.horizon_steps = 1;
  p.gamma = 0.75;
  Problem pr;
  pr.ego = {1, 9.2, 0};
  pr.speed_limit = SpeedLimit::constant(10);
  const PlanResult r = plan(pr, p);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.feasibility, Feasibility::kFeasible);
  const double want = std::exp(-0.03 * 0.03) * (std::exp(-1.0) + 3.0);
  EXPECT_NEAR(r.value, want, 1e-12 * want);
  ASSERT_EQ(r.jerk_mps3.size(), 1u);
  EXPECT_EQ(r.jerk_mps3[0], -1.0);
  ASSERT_EQ(r.trajectory.size(), 2u);
  EXPECT_NEAR(r.trajectory[1].a_mps2, 0.0, 1e-12);
  EXPECT_NEAR(r.trajectory[1].v_mps, 9.7, 1e-12);
  EXPECT_NEAR(r.trajectory[1].l_m, 9.2 + 0.5 - 1.0 / 6.0, 1e-12);
}

// Horizon 2 by hand with one vehicle's caution zone: dt 1, dj 1, j_max 1, a_max 1.5 (n_g 1),
// gamma 0.5, limit 1000 m/s (never binding; speed factor exp(-((v - 1000)/1000)^2)).
// Ego (0, 10, 0). One vehicle whose zones matter only at k = 2: caution [15, 19.05),
// prohibited [19.05, 20.1], caution (20.1, 25]. Positions at k = 2: (0,0) 20 (prohibited),
// (0,+1) 20.167, (0,-1) 19.833 (prohibited), (+1,0) 21.167, (+1,-1) 21.0, (-1,0) 18.833,
// (-1,+1) 19.0; (+1,+1) and (-1,-1) exceed a_max. The sequences are evaluated below with the
// formulas written out.
TEST(HandComputed, HorizonTwoWithCautionZone) {
  LatticeParams p;
  p.dt_s = 1;
  p.dj_mps3 = 1;
  p.j_max_mps3 = 1;
  p.a_max_mps2 = 1.5;
  p.v_cap_mps = 100;
  p.horizon_steps = 2;
  p.gamma = 0.5;
  Problem pr;
  pr.ego = {0, 10, 0};
  pr.speed_limit = SpeedLimit::constant(1000);
  Obstacle o;
  o.at_step = {{-100, -99, -98, -97}, {-100, -99, -98, -97}, {15, 19.05, 20.1, 25}};
  pr.obstacles.push_back(o);
  // Positions at k = 2 from (0, 10, 0) with jerks (j1, j2):
  //   after j1: a1 = j1, v1 = 10 + j1/2, l1 = 10 + j1/6
  //   after j2: a2 = j1 + j2, v2 = v1 + a1 + j2/2, l2 = l1 + v1 + a1/2 + j2/6
  double best = 0;
  int best_first = 99;
  for (int j1 : {0, -1, 1}) {
    const double a1 = j1, v1 = 10 + j1 / 2.0, l1 = 10 + j1 / 6.0;
    const auto rsf = [](double a, double v) {
      return std::exp(-a * a) * std::exp(-((v - 1000) / 1000) * ((v - 1000) / 1000));
    };
    double v_1 = 0;  // V(s1)
    for (int j2 = -1; j2 <= 1; ++j2) {
      const double a2 = a1 + j2, v2 = v1 + a1 + j2 / 2.0, l2 = l1 + v1 + a1 / 2 + j2 / 6.0;
      if (std::fabs(a2) > 1.5) continue;
      if (l2 >= 19.05 && l2 <= 20.1) continue;  // prohibited: Q = 0
      double att = 1;
      if (l2 > 20.1 && l2 <= 25) att = (l2 - 20.1) / (25 - 20.1);
      if (l2 >= 15 && l2 < 19.05) att = (19.05 - l2) / (19.05 - 15);
      const double term = rsf(a2, v2) / (1 - 0.5);
      v_1 = std::fmax(v_1, att * std::exp(-static_cast<double>(j2 * j2)) * rsf(a2, v2) + 0.5 * term);
    }
    const double q1 = v_1 > 0 ? std::exp(-static_cast<double>(j1 * j1)) * rsf(a1, v1) + 0.5 * v_1 : 0;
    if (q1 > best) {
      best = q1;
      best_first = j1;
    }
  }
  const PlanResult r = plan(pr, p);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_NEAR(r.value, best, 1e-12 * best);
  ASSERT_FALSE(r.jerk_mps3.empty());
  EXPECT_EQ(r.jerk_mps3[0], best_first);
  // The straight path ends at l2 = 20 (inside the zone), so the plan must move: j != (0, 0).
  EXPECT_FALSE(r.jerk_mps3[0] == 0.0 && r.jerk_mps3[1] == 0.0);
}

}  // namespace
}  // namespace merge::dmdp
