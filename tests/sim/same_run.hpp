#pragma once
// Two closed-loop runs compared step for step, bit for bit (the tests of replays and of planning
// ahead, whose runs must be those they reproduce).
#include <gtest/gtest.h>

#include <string>

#include "merge/sim/simulator.hpp"

namespace merge::testing {

/// Equal as recorded: both absent, or the same bits.
inline void expect_same_sample(const sim::VehicleSample& a, const sim::VehicleSample& b,
                               const std::string& where) {
  ASSERT_EQ(sim::on_road(a), sim::on_road(b)) << where;
  if (!sim::on_road(a)) return;
  EXPECT_EQ(a.l_m, b.l_m) << where;
  EXPECT_EQ(a.v_mps, b.v_mps) << where;
  EXPECT_EQ(a.a_mps2, b.a_mps2) << where;
}

/// Every step of `b` is the step of `a`: the ego's state and jerk, the decision, whether the
/// plan was feasible and its size, every vehicle's sample; the run's end, merge and fallbacks.
inline void expect_same_run(const sim::Run& a, const sim::Run& b, const std::string& what = "") {
  ASSERT_EQ(a.steps.size(), b.steps.size()) << what;
  EXPECT_EQ(a.end, b.end) << what;
  EXPECT_EQ(a.merge.merged, b.merge.merged) << what;
  EXPECT_EQ(a.merge.step, b.merge.step) << what;
  EXPECT_EQ(a.fallbacks, b.fallbacks) << what;
  ASSERT_EQ(a.vehicles.size(), b.vehicles.size()) << what;
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    const sim::StepRecord& r = a.steps[k];
    const sim::StepRecord& q = b.steps[k];
    const std::string at = what + " step " + std::to_string(k);
    ASSERT_EQ(r.t_s, q.t_s) << at;
    ASSERT_EQ(r.a_mps2, q.a_mps2) << at;
    ASSERT_EQ(r.v_mps, q.v_mps) << at;
    ASSERT_EQ(r.l_m, q.l_m) << at;
    ASSERT_EQ(r.j_mps3, q.j_mps3) << at;
    ASSERT_EQ(r.decision, q.decision) << at;
    ASSERT_EQ(r.feasible, q.feasible) << at;
    ASSERT_EQ(r.states, q.states) << at;
    ASSERT_EQ(r.merged, q.merged) << at;
    ASSERT_EQ(r.vehicles.size(), q.vehicles.size()) << at;
    for (std::size_t i = 0; i < r.vehicles.size(); ++i)
      expect_same_sample(r.vehicles[i], q.vehicles[i], at + ", vehicle " + std::to_string(i));
  }
}

}  // namespace merge::testing
