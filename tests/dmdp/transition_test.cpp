// The lattice transition against the equations of motion under constant jerk (docs/model.md §1.2):
//   a' = a + j dt,  v' = v + a dt + j dt^2/2,  l' = l + v dt + a dt^2/2 + j dt^3/6.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "brute_force.hpp"
#include "merge/dmdp/lattice.hpp"
#include "merge/dmdp/lattice_params.hpp"
#include "quanta.hpp"
#include "transition.hpp"

namespace merge::dmdp {
namespace {

using merge_test::integrate;
using merge_test::Phys;

double uni(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
std::int64_t uni_int(std::mt19937_64& rng, std::int64_t lo, std::int64_t hi) {
  return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
}

LatticeParams random_params(std::mt19937_64& rng, Origin origin) {
  LatticeParams p;
  p.dt_s = uni(rng, 0.1, 1.5);      // [s]
  p.dj_mps3 = uni(rng, 0.2, 2.0);   // [m/s^3]
  p.j_max_mps3 = p.dj_mps3 * 3.5;   // n_j = 3
  p.a_max_mps2 = p.dj_mps3 * p.dt_s * 4.5;  // n_g = 4
  p.origin = origin;
  return p;
}

// Checks f(s, i_j) against the equations of motion for random states of one frame.
void check_frame_transitions(std::mt19937_64& rng, Origin origin) {
  for (int trial = 0; trial < 2000; ++trial) {
    const LatticeParams p = random_params(rng, origin);
    ASSERT_TRUE(validate(p).ok()) << validate(p).message;
    const EgoState ego{uni(rng, -2, 2), uni(rng, 0, 35), uni(rng, -500, 500)};
    const LatticeFrame f = LatticeFrame::make(p, ego);
    const LatticeIndex s{static_cast<int>(uni_int(rng, 0, 40)), static_cast<int>(uni_int(rng, -50, 50)),
                         uni_int(rng, -2000, 2000), uni_int(rng, -100000, 100000)};
    const int i_j = static_cast<int>(uni_int(rng, -6, 6));
    const LatticeIndex n = transition(s, i_j);
    const double j = i_j * p.dj_mps3;
    const Phys before{f.accel(s.g), f.speed(s.k, s.v), f.position(s.k, s.l)};
    const Phys want = integrate(before, j, p.dt_s);
    EXPECT_EQ(n.k, s.k + 1);
    // Tolerances: a few ulps of the magnitudes involved (positions up to ~3 km).
    EXPECT_NEAR(f.accel(n.g), want.a, 1e-12 * (1 + std::fabs(want.a) + std::fabs(before.a)));
    EXPECT_NEAR(f.speed(n.k, n.v), want.v, 1e-11 * (1 + std::fabs(want.v) + std::fabs(before.v) +
                                                    std::fabs(f.v0_mps + f.a0_mps2 * f.time(n.k))));
    EXPECT_NEAR(f.position(n.k, n.l), want.l,
                1e-11 * (1 + std::fabs(want.l) + std::fabs(before.l) + std::fabs(f.l0_m) +
                         std::fabs(f.v0_mps * f.time(n.k)) + std::fabs(f.a0_mps2) * f.time(n.k) * f.time(n.k)))
        << "k " << s.k << " g " << s.g << " v " << s.v << " l " << s.l << " j " << i_j;
  }
}

TEST(Transition, MatchesEquationsOfMotionAnchoredFrame) {
  std::mt19937_64 rng(11);
  check_frame_transitions(rng, Origin::kAnchored);
}

TEST(Transition, MatchesEquationsOfMotionGlobalFrame) {
  std::mt19937_64 rng(12);
  check_frame_transitions(rng, Origin::kGlobal);
}

// Several steps in a row from the initial state: the lattice path equals the integrated path.
TEST(Transition, MultiStepPathFromOffLatticeStartMatchesIntegration) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 200; ++trial) {
    const LatticeParams p = random_params(rng, Origin::kAnchored);
    const EgoState ego{uni(rng, -1.3, 1.3), uni(rng, 5, 30), uni(rng, -100, 100)};
    const LatticeFrame f = LatticeFrame::make(p, ego);
    LatticeIndex s = f.initial;
    Phys x{ego.a_mps2, ego.v_mps, ego.l_m};
    for (int k = 0; k < 30; ++k) {
      const int i_j = static_cast<int>(uni_int(rng, -3, 3));
      s = transition(s, i_j);
      x = integrate(x, i_j * p.dj_mps3, p.dt_s);
      ASSERT_EQ(s.k, k + 1);
      EXPECT_NEAR(f.accel(s.g), x.a, 1e-10);
      EXPECT_NEAR(f.speed(s.k, s.v), x.v, 1e-9);
      EXPECT_NEAR(f.position(s.k, s.l), x.l, 1e-8);
    }
  }
}

TEST(LatticeFrame, AnchoredStartsExactlyAtTheInitialState) {
  LatticeParams p;
  p.dt_s = 0.37;
  p.dj_mps3 = 0.61;
  const EgoState ego{0.123, 21.77, -3.4};
  const LatticeFrame f = LatticeFrame::make(p, ego);
  EXPECT_EQ(f.initial, (LatticeIndex{0, 0, 0, 0}));
  EXPECT_EQ(f.accel(0), ego.a_mps2);
  EXPECT_EQ(f.speed(0, 0), ego.v_mps);
  EXPECT_EQ(f.position(0, 0), ego.l_m);
  // Free motion of the initial state at index 0 (a constant, v + a t, l + v t + a t^2/2).
  EXPECT_NEAR(f.speed(5, 0), 21.77 + 0.123 * 5 * 0.37, 1e-12);
  EXPECT_NEAR(f.position(5, 0), -3.4 + 21.77 * 1.85 + 0.5 * 0.123 * 1.85 * 1.85, 1e-11);
}

TEST(LatticeFrame, GlobalRoundsTheInitialStateToTheNearestLatticePoint) {
  LatticeParams p;
  p.dt_s = 0.5;
  p.dj_mps3 = 1.0;  // qa 0.5, qv 0.125, ql 1/48
  p.origin = Origin::kGlobal;
  const EgoState ego{0.3, 22.06, 10.011};
  const LatticeFrame f = LatticeFrame::make(p, ego);
  EXPECT_EQ(f.initial.k, 0);
  EXPECT_EQ(f.initial.g, 1);        // 0.3 / 0.5 = 0.6 -> 1
  EXPECT_EQ(f.initial.v, 176);      // 22.06 / 0.125 = 176.48 -> 176
  EXPECT_EQ(f.initial.l, 481);      // 10.011 * 48 = 480.528 -> 481
  EXPECT_DOUBLE_EQ(f.accel(f.initial.g), 0.5);
  EXPECT_DOUBLE_EQ(f.speed(0, f.initial.v), 22.0);
  EXPECT_NEAR(f.position(0, f.initial.l), 481.0 / 48.0, 1e-12);
  EXPECT_NEAR(f.speed(3, 7), 7 * 0.125, 1e-15);  // no free motion in the global frame
}

TEST(Quanta, DerivedFromTheParameters) {
  LatticeParams p;
  p.dt_s = 0.4;
  p.dj_mps3 = 0.7;
  p.j_max_mps3 = 2.2;   // floor(2.2/0.7) = 3
  p.a_max_mps2 = 1.37;  // qa = 0.28, floor(1.37/0.28) = 4
  const Quanta q = quanta_of(p);
  EXPECT_NEAR(q.qa_mps2, 0.28, 1e-15);
  EXPECT_NEAR(q.qv_mps, 0.7 * 0.16 / 2, 1e-15);
  EXPECT_NEAR(q.ql_m, 0.7 * 0.064 / 6, 1e-15);
  EXPECT_EQ(q.n_j, 3);
  EXPECT_EQ(q.n_g, 4);
  EXPECT_EQ(q.thinning, 1);
  // A cell size takes precedence over the factor: round(cell / ql).
  p.thinning.factor = 5;
  p.thinning.cell_m = 0.05;  // ql = 0.0074667 -> 6.70 -> 7
  EXPECT_EQ(quanta_of(p).thinning, 7);
  p.thinning.cell_m = 0.001;  // below one quantum -> 1
  EXPECT_EQ(quanta_of(p).thinning, 1);
  p.thinning.cell_m = 0;
  EXPECT_EQ(quanta_of(p).thinning, 5);
}

// The index ranges are exactly the indices whose physical value obeys the bound.
TEST(IndexRanges, AccelAndSpeedRangesAreTheAdmissibleIndices) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 500; ++trial) {
    const LatticeParams p = random_params(rng, trial % 2 ? Origin::kAnchored : Origin::kGlobal);
    const double a_max = uni(rng, 0.5, 3.0), v_cap = uni(rng, 5, 40);
    const EgoState ego{uni(rng, -0.9, 0.9) * a_max, uni(rng, 0, 30), uni(rng, -10, 10)};
    const LatticeFrame f = LatticeFrame::make(p, ego);
    const IndexRange ar = accel_range(f, a_max);
    ASSERT_FALSE(ar.empty());
    for (std::int64_t g = ar.lo - 2; g <= ar.hi + 2; ++g) {
      const double a = f.accel(static_cast<int>(g));
      EXPECT_EQ(ar.contains(g), std::fabs(a) <= a_max) << "g " << g << " a " << a;
    }
    const int k = static_cast<int>(uni_int(rng, 0, 20));
    const IndexRange vr = speed_range(f, k, v_cap);
    const double base = f.speed(k, 0);
    // Probe around both ends of the admissible interval.
    const auto lo_guess = static_cast<std::int64_t>(std::floor((0 - base) / f.qv_mps));
    const auto hi_guess = static_cast<std::int64_t>(std::floor((v_cap - base) / f.qv_mps));
    for (std::int64_t i : {lo_guess - 1, lo_guess, lo_guess + 1, lo_guess + 2, hi_guess - 1, hi_guess,
                           hi_guess + 1, hi_guess + 2}) {
      const double v = f.speed(k, i);
      EXPECT_EQ(vr.contains(i), v >= 0 && v <= v_cap) << "k " << k << " i " << i << " v " << v;
    }
  }
}

TEST(IndexRanges, ExactMultipleBoundsAreKept) {
  LatticeParams p;
  p.dt_s = 0.5;
  p.dj_mps3 = 1.0;  // qa = 0.5
  p.origin = Origin::kGlobal;
  const LatticeFrame f = LatticeFrame::make(p, EgoState{0, 10, 0});
  const IndexRange ar = accel_range(f, 2.0);  // exactly 4 quanta
  EXPECT_EQ(ar.lo, -4);
  EXPECT_EQ(ar.hi, 4);
  const IndexRange vr = speed_range(f, 3, 35.0);  // qv = 0.125: 280 quanta
  EXPECT_EQ(vr.lo, 0);
  EXPECT_EQ(vr.hi, 280);
}

TEST(NearestCell, IsFloorOfHalfUp) {
  for (std::int64_t m = 1; m <= 9; ++m) {
    for (std::int64_t d = -200; d <= 200; ++d) {
      const auto want = static_cast<std::int64_t>(
          std::floor(static_cast<double>(d) / static_cast<double>(m) + 0.5));
      EXPECT_EQ(nearest_cell(d, m), want) << "d " << d << " m " << m;
    }
  }
}

}  // namespace
}  // namespace merge::dmdp
