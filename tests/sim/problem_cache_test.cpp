// The simulator's cache of problems built before their step (core/src/sim/problem_cache.hpp):
// a problem is given back for the same step and the same inputs, bit for bit, and for nothing
// else; steps two behind the newest are forgotten.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "problem_cache.hpp"

using namespace merge;
using merge::sim::detail::ProblemCache;

namespace {

dmdp::Problem problem_at(double l_m) {
  dmdp::Problem p;
  p.ego = {0.0, 20.0, l_m};
  return p;
}

}  // namespace

TEST(ProblemCache, GivesBackOnlyForTheSameStepAndInputs) {
  ProblemCache cache;
  const sim::EgoKinematics ego{0.25, 19.5, 12.0};
  const std::vector<sim::VehicleSample> seen{{50, 22.2, 0}, {-30, 22.2, 0.5}};
  EXPECT_EQ(cache.find(3, ego, seen, false), nullptr);
  cache.keep(3, ego, seen, false, problem_at(12.0));
  const dmdp::Problem* p = cache.find(3, ego, seen, false);
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(dmdp::identical(*p, problem_at(12.0)));

  EXPECT_EQ(cache.find(4, ego, seen, false), nullptr);  // another step
  EXPECT_EQ(cache.find(3, ego, seen, true), nullptr);   // merged
  sim::EgoKinematics e = ego;
  e.v_mps = std::nextafter(e.v_mps, 100.0);  // one ulp
  EXPECT_EQ(cache.find(3, e, seen, false), nullptr);
  std::vector<sim::VehicleSample> s = seen;
  s[1].a_mps2 = std::nextafter(0.5, 1.0);
  EXPECT_EQ(cache.find(3, ego, s, false), nullptr);
  s = seen;
  s.push_back({100, 20, 0});  // one vehicle more
  EXPECT_EQ(cache.find(3, ego, s, false), nullptr);
  s.resize(1);  // one fewer
  EXPECT_EQ(cache.find(3, ego, s, false), nullptr);
}

TEST(ProblemCache, ForgetsStepsTwoBehindTheNewest) {
  ProblemCache cache;
  const sim::EgoKinematics ego{0, 20, 0};
  const std::vector<sim::VehicleSample> seen{{50, 22.2, 0}};
  cache.keep(1, ego, seen, false, problem_at(1));
  cache.keep(2, ego, seen, false, problem_at(2));
  EXPECT_NE(cache.find(1, ego, seen, false), nullptr);  // one behind the newest: kept
  cache.keep(3, ego, seen, false, problem_at(3));
  EXPECT_EQ(cache.find(1, ego, seen, false), nullptr);
  ASSERT_NE(cache.find(2, ego, seen, false), nullptr);
  EXPECT_TRUE(dmdp::identical(*cache.find(2, ego, seen, false), problem_at(2)));
  EXPECT_TRUE(dmdp::identical(*cache.find(3, ego, seen, false), problem_at(3)));
}
