#pragma once
// The baseline: a planner built on the Intelligent Driver Model (Treiber, Hennecke, Helbing,
// "Congested traffic states in empirical observations and microscopic simulations", Phys. Rev. E
// 62, 2000):
//   a = a_max * [1 - (v/v0)^delta - (s*(v, dv)/s)^2],  s* = s0 + max(0, v*T + v*dv/(2*sqrt(a_max*b)))
// with s the bumper-to-bumper gap to the leader and dv = v - v_leader. As the paper's baseline
// it follows the vehicle ahead and ignores the ones behind (docs/simulation.md).
#include <vector>

#include "merge/scenario/scenario.hpp"

namespace merge::sim {

/// The IDM acceleration [m/s^2] (unclamped) for speed v_mps, desired speed v0_mps and a leader at
/// bumper gap gap_m driving at v_lead_mps. No leader: pass has_leader = false.
/// v0 <= 0: the free-road term is taken as 1 (v = 0) or +infinity (v > 0), so the model stops.
/// gap_m <= 0 is treated as a gap of 1 mm (the strongest braking).
double idm_acceleration(const scenario::IdmParams& p, double v_mps, double v0_mps,
                        bool has_leader, double gap_m = 0, double v_lead_mps = 0);

/// A target-lane vehicle as the IDM ego measures it.
struct MeasuredVehicle {
  double l_m = 0;       // [m] front-bumper position
  double v_mps = 0;     // [m/s]
  double length_m = 5;  // [m]
};

/// What the IDM ego decided in one control period.
struct IdmDecision {
  double a_mps2 = 0;       // [m/s^2] commanded acceleration, clamped to [-max_decel, max_accel]
  int leader = -1;         // index of the leading vehicle, -1 none
  bool lane_end_limits = false;  // the lane-end obstacle gave the smaller acceleration
};

/// The IDM ego's command. Leader: the nearest vehicle whose front is ahead of the ego's front
/// (projected onto the ramp). Desired speed: v_max_mps (the limit at the ego's position). While
/// not merged, the lane end is a standing obstacle (gap lane_end_m - l, speed 0); the command is
/// the smaller of the two IDM accelerations.
IdmDecision idm_decide(const scenario::IdmParams& p, double ego_l_m, double ego_v_mps,
                       double v_max_mps, const std::vector<MeasuredVehicle>& vehicles,
                       bool merged, double lane_end_m);

}  // namespace merge::sim
