#pragma once
// Tuning sweeps in the GUI: one numeric field of the scenario over a range, the scenario's DMDP
// planner run on every value in a background thread (closed loop, metrics), the points listed
// as they finish. Cancel stops it between runs.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "merge/scenario/scenario.hpp"
#include "merge/sim/metrics.hpp"

namespace merge::gui {

/// What to sweep: the field (a JSON pointer of the format), its label, the values' range.
struct SweepSpec {
  std::string pointer;      // "/vehicles/1/v_mps"
  std::string label;        // "Vehicle v2 > Speed"
  double from = 0, to = 1;  // in the field's own unit (the format's: m, m/s, s, ...)
  int count = 5;            // values, evenly spaced, ends included (2 .. kMaxSweepPoints)
  bool speeds_in_kmh = true;  // the unit of the speeds in the refused values' messages
};
inline constexpr int kMaxSweepPoints = 50;

/// One finished variant.
struct SweepPoint {
  double value = 0;
  std::string error;           // the variant was refused (validation) or the run failed
  bool merged = false, unsafe = false;
  double merge_time_s = 0;     // NaN when not merged
  double min_gap_m = 0;        // [m] smallest bumper gap at or beyond the merge start
  double rms_jerk_mps3 = 0;
  double min_ttc_s = 0;        // [s] after the merge (NaN: no closing gap)
};

/// The point of a DMDP run's metrics at `value` (merged, unsafe and the plotted metrics).
SweepPoint sweep_point_of(double value, const sim::Metrics& m);

/// The values of a spec: `count` values from `from` to `to`.
std::vector<double> sweep_values(const SweepSpec& spec);

/// The base scenario with the field at `value`; throws scenario::ScenarioError when invalid.
scenario::Scenario sweep_variant(const scenario::Scenario& base, const std::string& pointer,
                                 double value);

/// The range a sweep of the field at `pointer` proposes: its value -/+ 50 % (-1 to 1 where it is
/// 0), each end brought in towards the value, to 1e-6 of the distance, as far as the scenario
/// refuses it (an ego speed above the limit at its position, a merge start beyond merge-by), so
/// that every value proposed is a scenario that runs. `from` <= `to`.
struct SweepRange {
  double from = 0, to = 0;
};
SweepRange proposed_range(const scenario::Scenario& base, const std::string& pointer);

/// `r` with each end brought in to the fewest decimals (0 to 3) of the unit it is shown in
/// (`factor`: shown units per file unit, 3.6 for km/h) that keep 90 % of its width: 36 to 100
/// km/h, not 36 to 100.008 (a limit of 27.78 m/s). Within `r`, so a range of values the scenario
/// accepts stays one; `r` itself where no rounding keeps that width.
SweepRange rounded_inward(SweepRange r, double factor);

/// Whether `s` is `base` but for the field at `pointer` (the base itself, or one of its variants).
bool is_variant_of(const scenario::Scenario& s, const scenario::Scenario& base,
                   const std::string& pointer);

class SweepJob {
 public:
  SweepJob(scenario::Scenario base, SweepSpec spec);  // starts the thread
  ~SweepJob();                                         // cancels and joins
  SweepJob(const SweepJob&) = delete;
  SweepJob& operator=(const SweepJob&) = delete;

  void cancel() { cancel_.store(true); }
  bool done() const { return done_.load(); }
  bool cancelled() const { return cancel_.load(); }
  const SweepSpec& spec() const { return spec_; }
  const scenario::Scenario& base() const { return base_; }  // the scenario swept
  /// The points finished so far, in the order of the values.
  std::vector<SweepPoint> points() const;

 private:
  void run();
  scenario::Scenario base_;
  SweepSpec spec_;
  std::atomic<bool> cancel_{false}, done_{false};
  mutable std::mutex mu_;
  std::vector<SweepPoint> points_;
  std::thread thread_;
};

}  // namespace merge::gui
