#pragma once
// Everything the figures draw, as plain arrays: filled from the simulator's runs by
// analysis::build_figure_data (app/analysis/figure_data_builder.hpp), or by hand in tests and the GUI. SI units throughout.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "merge/dmdp/problem.hpp"
#include "merge/dmdp/result.hpp"
#include "merge/dmdp/value_table.hpp"

namespace merge::render {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The ego's closed-loop run under one planner.
struct EgoTrack {
  std::string planner;  // shown in legends: "DMDP", "IDM"
  std::vector<double> t_s, l_m, v_mps, a_mps2, j_mps3;  // one sample per control step
  std::vector<double> v_max_mps;                        // the limit at the ego's position
  std::vector<double> plan_t_s, plan_ms;                // calculation time of each re-plan
  int plan_threads = 0;       // threads each re-plan ran on (0: not a DMDP run)
  bool planned_ahead = false;  // the re-plans were made two at a time (sim::PlanAhead)
  bool merged = false;                                  // the merge happened
  double merge_t_s = kNaN, merge_l_m = kNaN;            // where and when
  std::vector<double> unsafe_t_s, unsafe_l_m;           // the unsafe steps (a prohibited zone
                                                        // before the merge, the lane end, a collision)
  std::string safety_note;                              // "" when safe, else what went wrong
  std::string caution_note;  // "" or what fell short without being unsafe, and why, if known
  std::string outcome;  // at a glance: "merged at 7.2 s, 231 m; gap ahead ..." or "no merge: ..."
  bool ghost = false;   // a pinned earlier result, drawn faint and dashed for comparison
};

/// The legend's names of an ego's series, which the figures' CSV files use too: "ego (DMDP)",
/// and the speed limit at its position that the velocity figure draws, "v_max at the ego (DMDP)".
inline std::string ego_series_name(const EgoTrack& e) { return "ego (" + e.planner + ")"; }
inline std::string speed_limit_series_name(const EgoTrack& e) {
  return "v_max at the ego (" + e.planner + ")";
}

/// A target-lane vehicle: its path and its zone bounds (absolute ego positions) over time.
struct VehicleTrack {
  std::string name;      // "v1: lead", shown in legends
  std::string id;        // "v1", shown on the vehicle
  double length_m = 5;   // [m]
  std::vector<double> t_s, l_m, v_mps;  // NaN while the vehicle is not on the road (other engines)
  std::vector<double> cr_m, pr_m, pf_m, cf_m;  // same length as t_s
  /// The run that drove it: an index into FigureData::egos, or -1 when every run saw the same
  /// vehicles (the internal world, where they do not react to the ego). Reactive traffic (SUMO)
  /// differs from run to run: each run's vehicles are listed, the first run's first.
  int run = -1;
};

/// One plan's value function, for the "intermediate result" figure.
struct ValueMap {
  std::string planner = "DMDP";
  double plan_t_s = 0;   // [s] simulation time of the plan (the map's t is relative to it)
  double dt_s = 0.5;     // [s] lattice time step
  double cell_m = 0.5;   // [m] position cell of the value table
  std::vector<dmdp::ValueTable::Cell> cells;          // best value over (a, v) per (t, l)
  std::vector<dmdp::TrajectoryPoint> plan;            // the optimal trajectory
  struct ZoneTrack {                                  // a vehicle's predicted zones
    std::string name;
    std::vector<double> t_s;                          // relative to the plan
    std::vector<double> cr_m, pr_m, pf_m, cf_m;
  };
  std::vector<ZoneTrack> zones;
  double value = 0;  // V(initial state)
};

/// A table of metrics: one column per planner.
struct MetricTable {
  std::vector<std::string> columns;  // planner names
  struct Row {
    std::string name;                 // "merge time [s]"
    std::vector<std::string> values;  // one per column
  };
  std::vector<Row> rows;
};

struct FigureData {
  std::string scenario;     // short name, used in file names: "paper_scenario1"
  std::string description;  // one sentence
  std::vector<EgoTrack> egos;
  std::vector<VehicleTrack> vehicles;
  double merge_start_m = kNaN;  // [m] where the ramp starts beside the target lane
  double merge_by_m = kNaN;     // [m] the merge-by point
  double lane_end_m = kNaN;     // [m] the end of the ramp
  std::vector<dmdp::SpeedLimitPoint> speed_limit;  // ramp v_max(l)
  double target_lane_speed_limit_mps = kNaN;       // v_max once merged
  double a_max_mps2 = 2.0, j_max_mps3 = 2.0;       // planner limits
  bool has_value_map = false;
  ValueMap value_map;
  std::string highlight_vehicle_id;  // drawn emphasised in every figure ("" none): the selection
  MetricTable metrics;
};

/// v_max(l) of a profile: piecewise linear, constant beyond the ends (NaN when empty).
double speed_limit_at(const std::vector<dmdp::SpeedLimitPoint>& points, double l_m);

}  // namespace merge::render
