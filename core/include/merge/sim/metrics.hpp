#pragma once
// The metrics of one closed-loop run (docs/simulation.md, "Metrics"). Missing values (no merge,
// no front vehicle, ...) are NaN; JSON writes them as null.
#include <cmath>
#include <cstdint>
#include <string>

#include "merge/scenario/scenario.hpp"
#include "merge/sim/simulator.hpp"
#include <vector>

namespace merge::sim {

/// Summary of a list of per-plan times.
struct TimingStats {
  int count = 0;      // number of plans
  double min_ms = 0;  // [ms]
  double avg_ms = 0;  // [ms]
  double max_ms = 0;  // [ms]
  double p99_ms = 0;  // [ms] 99th percentile (nearest rank)
};
TimingStats timing_stats(std::vector<double> ms);

/// The gap to one neighbour at the merge.
struct Gap {
  std::string id;   // the neighbour's id, "" when there is none
  double m = NAN;   // [m] bumper-to-bumper gap
  double s = NAN;   // [s] time gap: front: gap / ego speed; rear: gap / rear vehicle's speed
};

/// Surrogate safety measures of one run (docs/simulation.md, "Metrics"). "After the merge":
/// the steps where the ego is in the target lane; its leader is the nearest vehicle whose front
/// is ahead of the ego's front, its follower the nearest at or behind it.
struct SafetyMeasures {
  bool unsafe = false;              // a prohibited zone before the merge, the lane end, or a collision
  int prohibited_steps_before_merge = 0;  // steps inside a real prohibited zone, l >= merge start
  int prohibited_steps_after_merge = 0;   // steps inside one after the merge (too close, no contact)
  bool collision = false;           // after the merge the bodies overlapped
  std::string collision_id;         // with this vehicle
  bool ego_at_fault = false;        // the ego's front ran into the other's rear
  double collision_t_s = NAN;       // [s]
  double min_ttc_s = NAN;           // [s] smallest time-to-collision after the merge (closing gaps only)
  double min_rss_margin_front_m = NAN;  // [m] smallest gap to the leader minus its RSS distance
  double min_rss_margin_rear_m = NAN;   // [m] smallest gap from the follower minus its RSS distance
  double max_drac_mps2 = NAN;       // [m/s^2] largest deceleration the follower needs to avoid a
                                    //         collision, (v_f - v)^2 / (2 gap), closing only
  double caution_time_s = 0;        // [s] time inside a caution zone (l >= merge start)
};

struct Metrics {
  bool merged = false;            // the ego changed lanes (MergeEvent::merged)
  bool lane_end_violation = false;  // reached the lane end unmerged
  double merge_time_s = NAN;      // [s]
  double merge_position_m = NAN;  // [m] ego front position at the merge
  Gap front, rear;                // at the merge: nearest vehicle ahead / behind (by front position)
  double gap_ratio = NAN;         // front.m / rear.m (balanced: near 1)
  double min_gap_m = NAN;         // [m] smallest bumper gap to any vehicle at the steps where the
                                  //     ego is at or beyond the merge start (< 0: overlap)
  bool entered_prohibited = false;  // some step inside a real vehicle's prohibited zone
  int prohibited_steps = 0;         // how many steps
  double first_prohibited_t_s = NAN;  // [s]
  SafetyMeasures safety;
  double max_abs_accel_mps2 = 0;  // [m/s^2] over every step
  double max_abs_jerk_mps3 = 0;   // [m/s^3] over every executed period
  double rms_jerk_mps3 = 0;       // [m/s^3] sqrt(mean of j^2 over the executed periods)
  double mean_abs_speed_error_mps = 0;  // [m/s] mean |v - v_max(l)| over every step
  double max_speed_excess_mps = 0;      // [m/s] largest v - v_max(l) over every step (0: never above)
  TimingStats plan_time;          // per decision (Table 1 of the paper)
  double states_avg = 0;          // DMDP states per plan, mean
  std::int64_t states_max = 0;    // and largest
  int fallbacks = 0;              // infeasible DMDP plans
  int relaxed_steps = 0;          // steps executing a relaxed plan (Run::relaxed_steps)
  int backup_steps = 0;           // ... a backup speed change
  int nominal_steps = 0;          // ... verified at constant speed only (bounded prediction)
  int unverified_steps = 0;       // ... with nothing verified
  int braking_steps = 0;          // paper model: steps of the firmest braking
  double sim_time_s = 0;          // [s] simulated time
  std::string end_reason;         // to_string(EndReason)
};

Metrics compute_metrics(const Run& run, const scenario::Scenario& s);

}  // namespace merge::sim
