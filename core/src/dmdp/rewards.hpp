#pragma once
// The reward terms of the model (docs/model.md §3.1), one implementation shared by the sweep,
// the plan extraction and anyone who wants to plot them.
#include <cmath>
#include <vector>

#include "merge/dmdp/problem.hpp"

namespace merge::dmdp {

/// r_a(j) = exp(-(j / (n_j*dj))^2). jerk_norm_mps3 = n_j*dj.
inline double action_reward(double j_mps3, double jerk_norm_mps3) {
  const double x = j_mps3 / jerk_norm_mps3;
  return std::exp(-(x * x));
}

/// First factor of r_s: exp(-(a / (n_g*qa))^2). accel_norm_mps2 = n_g*qa.
inline double accel_factor(double a_mps2, double accel_norm_mps2) {
  const double x = a_mps2 / accel_norm_mps2;
  return std::exp(-(x * x));
}

/// Second factor of r_s: exp(-((v - vmax)/vmax)^2); where vmax <= 0 its limit exp(-1).
inline double speed_factor(double v_mps, double vmax_mps) {
  if (vmax_mps <= 0.0) return std::exp(-1.0);
  const double x = (v_mps - vmax_mps) / vmax_mps;
  return std::exp(-(x * x));
}

/// r_s(s) from its two factors. Always this product, so that every caller agrees bit for bit.
inline double state_reward(double accel_f, double speed_f) { return accel_f * speed_f; }

/// att(s, i) for one vehicle's bounds at position l_m: 1 outside the caution zones, rising
/// linearly from 0 at the prohibited bound to 1 at the caution bound. Inside [pr, pf]: 0.
inline double attenuation(const ZoneBounds& z, double l_m) {
  if (l_m < z.cr_m || l_m > z.cf_m) return 1.0;
  if (l_m < z.pr_m) return (z.pr_m - l_m) / (z.pr_m - z.cr_m);
  if (l_m > z.pf_m) return (l_m - z.pf_m) / (z.cf_m - z.pf_m);
  return 0.0;
}

}  // namespace merge::dmdp
