#pragma once
// The ego's longitudinal motion: exact integration of constant jerk, and the bounds the safety
// layer needs (the firmest braking, what settling the acceleration moves the ego, a stopping
// distance bound). Units: m, m/s, m/s^2, m/s^3, s.
#include "merge/dmdp/lattice_params.hpp"

namespace merge::sim {

/// The ego's state on the longitudinal axis.
struct EgoKinematics {
  double a_mps2 = 0, v_mps = 0, l_m = 0;
};

/// The state after `T_s` seconds of constant jerk `j_mps3` from `s`, exactly; if the speed would
/// become negative the ego stops at the first time v = 0 and stays (a = 0).
EgoKinematics integrate_jerk(const EgoKinematics& s, double j_mps3, double T_s);

/// The firmest braking the limits allow for one period of `T_s`: jerk -j_max until a = -a_max
/// (the jerk that reaches -a_max exactly at the period's end when that is gentler).
double fallback_jerk(double a_mps2, double j_max_mps3, double a_max_mps2, double T_s);

/// The jerk, for one period of `h_s`, of a jerk-limited change of speed towards `target_mps`
/// with |a| <= accel_mps2 (<= a_max): accelerate (or brake) at up to j_max towards +-accel_mps2,
/// and bring the acceleration back to 0 when the rest of the change is what that takes.
double speed_change_jerk(const EgoKinematics& x, double target_mps, double accel_mps2,
                         double j_max_mps3, double h_s);

/// [m] how far bringing the acceleration to 0 at j_max can move the ego away from the motion at
/// its settled speed: at most a_max^3 / (6 j_max^2).
double settle_margin_m(const dmdp::LatticeParams& lat);

/// [m] an upper bound of the distance to a stop from any state of settled speed u_mps: settle
/// first (at most a_max / j_max seconds at most u + a_max^2 / (2 j_max)), then the jerk-limited
/// stop from (0, u): u^2/(2 a_max) + u a_max/(2 j_max) (trapezoid) or u sqrt(u / j_max) (triangle).
double stop_distance_bound_m(const dmdp::LatticeParams& lat, double u_mps);

}  // namespace merge::sim
