#pragma once
// Random small and medium DMDP problems for the property and brute-force tests. Parameters are
// random reals, deliberately not multiples of the quanta, so that no bound sits on a knife edge
// between lattice arithmetic and the reference's doubles.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "merge/dmdp/lattice_params.hpp"
#include "merge/dmdp/problem.hpp"

namespace merge_test {

using merge::dmdp::EgoState;
using merge::dmdp::LatticeParams;
using merge::dmdp::Obstacle;
using merge::dmdp::Problem;
using merge::dmdp::SpeedLimit;
using merge::dmdp::SpeedLimitPoint;
using merge::dmdp::ZoneBounds;
using merge::dmdp::ZoneOffsets;

inline double uni(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline int uni_int(std::mt19937_64& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

struct Case {
  Problem problem;
  LatticeParams params;
};

/// A random speed limit around speed v [m/s] over positions near l [m]: 1..4 points.
inline SpeedLimit random_speed_limit(std::mt19937_64& rng, double l, double v, double span_m) {
  SpeedLimit sl;
  const int n = uni_int(rng, 1, 4);
  double x = l + uni(rng, -0.3, 0.3) * span_m;
  for (int i = 0; i < n; ++i) {
    sl.points.push_back({x, std::max(0.5, v + uni(rng, -1.5, 6.0))});
    x += uni(rng, 0.05, 0.6) * span_m;
  }
  return sl;
}

/// Random zone offsets: cr < pr < 0 < pf < cf (metres around the vehicle).
inline ZoneOffsets random_offsets(std::mt19937_64& rng, double scale) {
  ZoneOffsets o;
  o.pr_m = -uni(rng, 0.2, 1.0) * scale;
  o.pf_m = uni(rng, 0.2, 1.0) * scale;
  o.cr_m = o.pr_m - uni(rng, 0.1, 2.0) * scale;
  o.cf_m = o.pf_m + uni(rng, 0.1, 2.0) * scale;
  return o;
}

/// Free motion of the ego from its initial state at time t [s]: l0 + v0 t + a0 t^2/2 [m].
inline double free_position(const EgoState& e, double t) { return e.l_m + e.v_mps * t + 0.5 * e.a_mps2 * t * t; }

/// Adds 0..max_vehicles vehicles around the ego's free path: either the paper's constant-speed
/// prediction or hand-built bounds per step.
inline void add_random_vehicles(std::mt19937_64& rng, Case& c, int max_vehicles, double spread_m,
                                double zone_scale_m) {
  const int n_t = c.params.horizon_steps;
  const double dt = c.params.dt_s;
  const int n = uni_int(rng, 0, max_vehicles);
  for (int i = 0; i < n; ++i) {
    if (uni_int(rng, 0, 2) != 0) {
      const double pos = c.problem.ego.l_m + uni(rng, -1.0, 1.0) * spread_m;
      const double speed = std::max(0.0, c.problem.ego.v_mps + uni(rng, -3.0, 3.0));
      c.problem.obstacles.push_back(merge::dmdp::predict_constant_speed(
          pos, speed, random_offsets(rng, zone_scale_m), dt, n_t));
    } else {
      Obstacle o;
      for (int k = 0; k <= n_t; ++k) {
        const double centre = free_position(c.problem.ego, k * dt) + uni(rng, -1.0, 1.0) * spread_m;
        const ZoneOffsets off = random_offsets(rng, zone_scale_m);
        o.at_step.push_back({centre + off.cr_m, centre + off.pr_m, centre + off.pf_m, centre + off.cf_m});
      }
      c.problem.obstacles.push_back(o);
    }
  }
}

/// A small problem for exhaustive enumeration: horizon 1..5, n_j 1..3, 0..3 vehicles.
inline Case random_small_case(std::mt19937_64& rng) {
  Case c;
  LatticeParams& p = c.params;
  p.dt_s = uni(rng, 0.3, 1.2);
  p.dj_mps3 = uni(rng, 0.3, 1.6);
  const int n_j = uni_int(rng, 1, 3);
  p.j_max_mps3 = p.dj_mps3 * (n_j + uni(rng, 0.1, 0.9));
  const double qa = p.dj_mps3 * p.dt_s;
  const int n_g = uni_int(rng, 1, 4);
  p.a_max_mps2 = qa * (n_g + uni(rng, 0.1, 0.9));
  p.horizon_steps = uni_int(rng, 1, n_j == 1 ? 6 : n_j == 2 ? 5 : 4);
  p.gamma = uni(rng, 0.5, 0.97);
  p.threads = 1;
  EgoState& e = c.problem.ego;
  e.a_mps2 = uni(rng, -0.9, 0.9) * p.a_max_mps2;
  e.v_mps = uni_int(rng, 0, 4) == 0 ? uni(rng, 0.01, 1.0) : uni(rng, 1.0, 30.0);
  e.l_m = uni(rng, -50, 50);
  p.v_cap_mps = uni_int(rng, 0, 2) == 0 ? e.v_mps + uni(rng, 0.05, 2.0) : e.v_mps + uni(rng, 2.0, 20.0);
  const double travel = std::max(2.0, e.v_mps * p.dt_s * p.horizon_steps);
  c.problem.speed_limit = random_speed_limit(rng, e.l_m, e.v_mps, travel);
  if (uni_int(rng, 0, 1) == 0) c.problem.zones_from_m = e.l_m + uni(rng, -0.2, 0.8) * travel;
  // Zones of the size of the spread of reachable positions, so that they cut the tree.
  const double spread = std::max(0.5, p.j_max_mps3 * std::pow(p.dt_s * p.horizon_steps, 3) / 6.0 +
                                          p.a_max_mps2 * std::pow(p.dt_s * p.horizon_steps, 2) / 2.0);
  add_random_vehicles(rng, c, 3, 2.0 * spread, 0.5 * spread);
  return c;
}

/// The medium lattice of the dmdp tests: dt 0.5 s, dj 1, j_max 2, a_max 2, v_cap 35 and the
/// given horizon (qa 0.5, qv 0.125, ql 1/48).
inline LatticeParams medium_params(int horizon_steps) {
  LatticeParams p;
  p.dt_s = 0.5;
  p.dj_mps3 = 1.0;
  p.j_max_mps3 = 2.0;
  p.a_max_mps2 = 2.0;
  p.v_cap_mps = 35.0;
  p.horizon_steps = horizon_steps;
  return p;
}

/// A medium problem: medium_params, gamma 0.95, 1..2 vehicles.
inline Case random_medium_case(std::mt19937_64& rng, int horizon_steps) {
  Case c;
  LatticeParams& p = c.params;
  p = medium_params(horizon_steps);
  p.gamma = 0.95;
  EgoState& e = c.problem.ego;
  e.a_mps2 = uni(rng, -0.8, 0.8);
  e.v_mps = uni(rng, 15, 25);
  e.l_m = uni(rng, -5, 5);
  c.problem.speed_limit = SpeedLimit{{{e.l_m + uni(rng, 10, 40), e.v_mps + uni(rng, 1, 4)},
                                      {e.l_m + uni(rng, 60, 120), e.v_mps + uni(rng, 4, 9)}}};
  c.problem.zones_from_m = e.l_m + uni(rng, 0, 40);
  // A slower vehicle ahead and, sometimes, a faster one behind, close enough to matter.
  const int n = uni_int(rng, 1, 2);
  for (int i = 0; i < n; ++i) {
    const double pr = uni(rng, 5, 9), pf = uni(rng, 5, 9);
    const double pos = i == 0 ? e.l_m + pr + uni(rng, 1, 20) : e.l_m - pf - uni(rng, 1, 20);
    const double speed = e.v_mps + (i == 0 ? uni(rng, -3, 1) : uni(rng, 0, 4));
    c.problem.obstacles.push_back(merge::dmdp::predict_constant_speed(
        pos, speed, ZoneOffsets{-pr - uni(rng, 10, 25), -pr, pf, pf + uni(rng, 10, 25)}, p.dt_s,
        p.horizon_steps));
  }
  return c;
}

}  // namespace merge_test
