#pragma once
// The safe longitudinal distance of Responsibility-Sensitive Safety (Shalev-Shwartz, Shammah,
// Shashua, "On a Formal Model of Safe and Scalable Self-driving Cars", 2017, Definition 1): the
// gap a rear vehicle must keep so that, if the front vehicle brakes at up to `max_brake_front`,
// the rear one (which may accelerate at up to `accel_during_response` for the response time
// `response_time`, then brakes at least at `min_brake_rear`) never hits it:
//
//   d_min = v_r rho + a_acc rho^2 / 2 + (v_r + rho a_acc)^2 / (2 b_min) - v_f^2 / (2 b_max),
//
// floored at 0. The merge rule accepts a gap only when both the new leader and the new follower
// are at least this far from the ego (docs/simulation.md, "Merge rule").
#include "merge/scenario/scenario.hpp"

namespace merge::sim {

/// [m] the RSS safe bumper-to-bumper distance between a rear vehicle at v_rear_mps and a front
/// one at v_front_mps (both >= 0).
double rss_safe_distance_m(const scenario::RssParams& p, double v_rear_mps, double v_front_mps);

}  // namespace merge::sim
