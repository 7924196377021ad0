#pragma once
// The world the closed loop drives the ego in (docs/simulation.md, "The world"): it measures the
// other vehicles, moves the ego as commanded over one control period, changes its lane at the
// merge, and reports what it detects itself (a collision, the lane end as a wall).
//
// The loop (simulator.hpp) knows only this interface. The internal world (internal_world below)
// drives the scenario's listed vehicles by their behaviours; other engines (the SUMO layer)
// implement it elsewhere, and the choice of engine belongs to the caller.
//
// Vehicles may enter and leave the world: vehicles() is every vehicle seen so far, in the order
// of their first appearance, and each measurement has one sample a known vehicle, not finite
// (NaN, see on_road) while that vehicle is not on the target lane near the ego.
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "merge/scenario/scenario.hpp"
#include "merge/sim/kinematics.hpp"
#include "merge/sim/prediction.hpp"

namespace merge::sim {

/// A measurement at a control step.
struct Observation {
  EgoKinematics ego;                     // the ego's state as the world measures it
  bool ego_changed_lane = false;         // the world's own driver moved the ego to the target lane
  std::vector<VehicleSample> vehicles;   // one a vehicle of World::vehicles(), NaN when absent
  int collision_with = -1;               // index of a vehicle the world saw the ego collide with
  bool stopped_at_lane_end = false;      // the world stopped the unmerged ego at the lane end
  bool ego_left = false;                 // the ego has left the world's road (the run ends)
  bool last = false;                     // the world has no later state (a replay at the end of
                                         // its recording): the run ends here at the latest
};

/// The sample of a vehicle that is not on the road (or out of the ego's range) at a step.
inline VehicleSample absent_sample() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {nan, nan, nan};
}
inline bool on_road(const VehicleSample& v) { return std::isfinite(v.l_m); }

/// What the ego is told to do over the next control period.
struct EgoMotion {
  EgoKinematics next;                    // its state at the period's end (exact constant jerk)
  bool change_lane = false;              // it merges at this step
};

class World {
 public:
  virtual ~World() = default;
  /// The state at t = 0.
  virtual Observation start() = 0;
  /// Moves the world by one control period with the ego's motion; the state at its end.
  virtual Observation advance(const EgoMotion& m) = 0;
  /// Every vehicle seen so far, in the order of first appearance (zones: the scenario's).
  virtual const std::vector<scenario::Vehicle>& vehicles() const = 0;
  /// True when the world's own driver drives the ego (the commands are ignored).
  virtual bool drives_ego() const { return false; }
  /// The other vehicles' samples `periods` (>= 1) control periods after the current state, as
  /// the next calls of advance will measure them whatever the ego does; nullopt when they may
  /// depend on the ego (reactive traffic) or are not known. The loop plans ahead with them
  /// (merge/sim/plan_ahead.hpp).
  virtual std::optional<std::vector<VehicleSample>> foresee(int periods) const {
    (void)periods;
    return std::nullopt;
  }
};

/// The project's own world: the scenario's listed vehicles follow their behaviours exactly, the
/// ego moves exactly as commanded; it detects nothing itself (the loop checks the bodies).
std::unique_ptr<World> internal_world(const scenario::Scenario& s);

}  // namespace merge::sim
