#include "merge/sim/kinematics.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace merge::sim {

EgoKinematics integrate_jerk(const EgoKinematics& s, double j, double T) {
  const double v0 = std::max(0.0, s.v_mps), a = s.a_mps2;
  auto v_at = [&](double t) { return v0 + a * t + 0.5 * j * t * t; };
  auto l_at = [&](double t) { return s.l_m + v0 * t + 0.5 * a * t * t + j * t * t * t / 6.0; };
  // Does the speed become negative within (0, T]? Its minimum is at an end or at t* = -a/j (j > 0).
  bool stops = v_at(T) < 0;
  if (!stops && j > 0 && a < 0) {
    const double ts = -a / j;
    if (ts > 0 && ts < T && v_at(ts) < 0) stops = true;
  }
  if (!stops) {
    // The exact discretisation of the triple integrator: x' = Phi(T) x + Gamma(T) j, x = (l, v, a).
    Eigen::Matrix3d phi;
    phi << 1.0, T, 0.5 * T * T,  //
        0.0, 1.0, T,             //
        0.0, 0.0, 1.0;
    const Eigen::Vector3d gamma(T * T * T / 6.0, 0.5 * T * T, T);
    const Eigen::Vector3d x = phi * Eigen::Vector3d(s.l_m, v0, a) + gamma * j;
    return {x(2), std::max(0.0, x(1)), x(0)};
  }
  // The first root of v0 + a t + j t^2 / 2 in [0, T].
  double tau;
  if (std::abs(j) < 1e-12) {
    tau = a < 0 ? v0 / -a : 0.0;
  } else {
    const double disc = std::max(0.0, a * a - 2.0 * j * v0);
    const double r1 = (-a - std::sqrt(disc)) / j, r2 = (-a + std::sqrt(disc)) / j;
    const double lo = std::min(r1, r2), hi = std::max(r1, r2);
    tau = lo >= 0 ? lo : hi;
  }
  tau = std::clamp(tau, 0.0, T);
  return {0.0, 0.0, l_at(tau)};
}

double fallback_jerk(double a_mps2, double j_max, double a_max, double T) {
  return std::clamp((-a_max - a_mps2) / T, -j_max, j_max);
}

double speed_change_jerk(const EgoKinematics& x, double target, double accel, double j_max,
                         double h) {
  const double dv = target - x.v_mps, a = x.a_mps2;
  double a_target = 0.0;
  if (std::abs(dv) > 1e-9) {
    a_target = dv > 0 ? accel : -accel;
    if (a * dv > 0 && std::abs(dv) <= a * a / (2.0 * j_max) + 1e-9) a_target = 0.0;
  }
  return std::clamp((a_target - a) / h, -j_max, j_max);
}

double settle_margin_m(const dmdp::LatticeParams& lat) {
  return std::pow(lat.a_max_mps2, 3) / (6.0 * lat.j_max_mps3 * lat.j_max_mps3) + 0.01;
}

double stop_distance_bound_m(const dmdp::LatticeParams& lat, double u) {
  const double A = lat.a_max_mps2, J = lat.j_max_mps3;
  u = std::max(0.0, u);
  const double settle = (u + A * A / (2.0 * J)) * (A / J);
  const double brake = u >= A * A / J ? u * u / (2.0 * A) + u * A / (2.0 * J) : u * std::sqrt(u / J);
  return settle + brake;
}

}  // namespace merge::sim
