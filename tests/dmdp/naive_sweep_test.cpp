// The optimised planner (reachable rows, stride-6 exact rows, blocked vectorised sweep, threads)
// against the naive bounding-box sweep, which evaluates every state of the lattice's box with
// plain scalar loops: on the same model both must give the same V(initial), bit for bit, on the
// exact lattice and with thinning.
#include <gtest/gtest.h>

#include <random>

#include "merge/dmdp.hpp"

namespace {

using namespace merge::dmdp;

TEST(NaiveSweep, EqualsThePlannerOnRandomProblems) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0, positive = 0;
  for (int i = 0; i < 20; ++i) {
    LatticeParams p;
    p.dt_s = i % 4 == 1 ? 0.5 : 1.0;
    p.dj_mps3 = 1.0;
    p.j_max_mps3 = 2.0;
    p.a_max_mps2 = 1.6 + u(rng);
    p.v_cap_mps = 22.5 + 2 * u(rng);
    p.horizon_steps = p.dt_s < 1.0 ? 3 : 3 + i % 3;
    p.gamma = 0.8 + 0.15 * u(rng);
    p.thinning = (i % 3 == 0) ? Thinning{4, 0.0} : Thinning{1, 0.0};
    p.threads = 1 + i % 2;
    Problem pr;
    pr.ego = {-1.0 + 2 * u(rng), 12.0 + 8 * u(rng), 20 * u(rng)};
    pr.speed_limit = SpeedLimit{{{0.0, 21.0 + 3 * u(rng)}, {60.0, 14.0 + 10 * u(rng)}}};
    pr.zones_from_m = i % 4 == 0 ? -std::numeric_limits<double>::infinity() : 30.0;
    const int vehicles = i % 3;
    for (int v = 0; v < vehicles; ++v) {
      const double offset = (v == 0 ? 35.0 : -35.0) + 10 * u(rng);
      pr.obstacles.push_back(predict_constant_speed(pr.ego.l_m + offset, 14.0 + 6 * u(rng),
                                                    {-25, -8, 8, 25}, p.dt_s, p.horizon_steps));
    }
    const PlanResult fast = plan(pr, p);
    const NaiveResult slow = naive_sweep(pr, p);
    ASSERT_TRUE(fast.status.ok()) << fast.status.message;
    ASSERT_TRUE(slow.status.ok()) << slow.status.message;
    if (fast.feasibility == Feasibility::kInitialStateProhibited) {
      EXPECT_EQ(slow.value, 0.0);
      continue;
    }
    ++compared;
    if (fast.value > 0) ++positive;
    EXPECT_EQ(fast.value, slow.value) << "problem " << i;
    EXPECT_GT(slow.states, fast.stats.states) << "the box holds every reachable state and more";
  }
  EXPECT_GE(compared, 14);
  EXPECT_GE(positive, 8);
}

// Road-like problems on thinned cells (0.5 m, as the reference grid R1): flat limits (uniform
// rows, computed W), a varying limit (stored W), vehicles (dense rows next to uniform ones) and
// end-of-horizon bands (rows excluded whole or in part).
TEST(NaiveSweep, EqualsThePlannerOnThinnedRoadProblems) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int positive = 0;
  for (int i = 0; i < 12; ++i) {
    LatticeParams p;
    p.dt_s = 0.5;
    p.dj_mps3 = 0.5;
    p.j_max_mps3 = 2.0;
    p.a_max_mps2 = 2.0;
    p.v_cap_mps = 30.0;
    p.horizon_steps = 4 + i % 3;
    p.gamma = 0.95;
    p.thinning = {1, 0.5};
    p.threads = 1 + i % 2;
    Problem pr;
    pr.ego = {-0.6 + 1.2 * u(rng), 15.0 + 8 * u(rng), 5 * u(rng)};
    pr.speed_limit = i % 4 == 3 ? SpeedLimit{{{0.0, 24.0}, {40.0, 18.0}}}
                                : SpeedLimit::constant(22.0 + 6 * u(rng));
    pr.zones_from_m = i % 2 == 0 ? -std::numeric_limits<double>::infinity() : 20.0 + 20 * u(rng);
    for (int v = 0; v < i % 3; ++v)
      pr.obstacles.push_back(predict_constant_speed(pr.ego.l_m + (v == 0 ? 45.0 : -40.0) + 10 * u(rng),
                                                    15.0 + 6 * u(rng), {-25, -8, 8, 25}, p.dt_s,
                                                    p.horizon_steps));
    if (i % 3 == 1) {
      const double l_end = pr.ego.l_m + pr.ego.v_mps * p.horizon_steps * p.dt_s;
      // Rows of 0.5 m/s: settled speeds above the initial speed + 1 are forbidden from l_end + 5
      // to l_end + 40, those between it and + 1 on a stretch around l_end.
      TerminalSet& ts = pr.terminal;
      ts.speed_step_mps = 0.5;
      ts.forbidden.resize(80);
      const double lo = l_end - 4 + 4 * u(rng), hi = l_end + 6 * u(rng);
      for (std::size_t r = 0; r < ts.forbidden.size(); ++r) {
        const double v_row = 0.5 * static_cast<double>(r);
        if (v_row > pr.ego.v_mps + 1.0) ts.forbidden[r].push_back({l_end + 5, l_end + 40});
        else if (v_row > pr.ego.v_mps) ts.forbidden[r].push_back({lo, std::max(lo, hi)});
      }
    }
    const PlanResult fast = plan(pr, p);
    const NaiveResult slow = naive_sweep(pr, p);
    ASSERT_TRUE(fast.status.ok()) << fast.status.message;
    ASSERT_TRUE(slow.status.ok()) << slow.status.message;
    if (fast.value > 0) ++positive;
    EXPECT_EQ(fast.value, slow.value) << "problem " << i;
  }
  EXPECT_GE(positive, 8);
}

TEST(NaiveSweep, RefusesABoxOverTheBudget) {
  LatticeParams p;
  p.thinning = {1, 0.0};
  p.memory_budget_bytes = 1 << 20;
  Problem pr;
  pr.ego = {0.0, 20.0, 0.0};
  const NaiveResult r = naive_sweep(pr, p);
  EXPECT_EQ(r.status.code, ErrorCode::kOverMemoryBudget);
  EXPECT_NE(r.status.message.find("MiB"), std::string::npos);
}

}  // namespace
