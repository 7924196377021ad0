#pragma once
// The metrics of one closed-loop run (docs/simulation.md, "Metrics"). Missing values (no merge,
// no front vehicle, ...) are NaN; JSON writes them as null.
#include <cmath>
#include <cstdint>
#include <string>

#include "merge/scenario/scenario.hpp"
#include "merge/sim/simulator.hpp"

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

struct Metrics {
  bool merged = false;            // the ego changed lanes (MergeEvent::merged)
  bool merged_at_lane_end = false;
  bool lane_end_violation = false;  // reached the lane end inside a prohibited zone
  double merge_time_s = NAN;      // [s]
  double merge_position_m = NAN;  // [m] ego front position at the merge
  Gap front, rear;                // at the merge: nearest vehicle ahead / behind (by front position)
  double gap_ratio = NAN;         // front.m / rear.m (balanced: near 1)
  double min_gap_m = NAN;         // [m] smallest bumper gap to any vehicle at the steps where the
                                  //     ego is at or beyond the merge start (< 0: overlap)
  bool entered_prohibited = false;  // some step inside a real vehicle's prohibited zone
  int prohibited_steps = 0;         // how many steps
  double first_prohibited_t_s = NAN;  // [s]
  double max_abs_accel_mps2 = 0;  // [m/s^2] over every step
  double max_abs_jerk_mps3 = 0;   // [m/s^3] over every executed period
  double rms_jerk_mps3 = 0;       // [m/s^3] sqrt(mean of j^2 over the executed periods)
  double mean_abs_speed_error_mps = 0;  // [m/s] mean |v - v_max(l)| over every step
  TimingStats plan_time;          // per decision (Table 1 of the paper)
  double states_avg = 0;          // DMDP states per plan, mean
  std::int64_t states_max = 0;    // and largest
  int fallbacks = 0;              // infeasible DMDP plans (fallback braking)
  double sim_time_s = 0;          // [s] simulated time
  std::string end_reason;         // to_string(EndReason)
};

Metrics compute_metrics(const Run& run, const scenario::Scenario& s);

}  // namespace merge::sim
