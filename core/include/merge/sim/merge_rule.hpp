#pragma once
// When the ego changes lanes (docs/simulation.md, "Merge rule"), and how it stands to the other
// vehicles' zones. The same rule serves the closed loop (on the measured vehicles) and the
// verification of a plan (on predicted intervals, where it holds only if it holds for every
// position the prediction allows).
#include <vector>

#include "merge/dmdp/problem.hpp"
#include "merge/scenario/scenario.hpp"
#include "merge/sim/prediction.hpp"

namespace merge::sim {

/// The ego's relation to one vehicle's zones.
enum class ZoneRelation { kFree, kCaution, kProhibited };
ZoneRelation zone_relation(const dmdp::ZoneBounds& z, double l_m);

/// The bounds around every vehicle at its measured state (scenario order).
std::vector<dmdp::ZoneBounds> real_zones(const scenario::Scenario& s,
                                         const std::vector<VehicleSample>& vehicles);

/// The worst relation of the ego at l_m to the zones of vehicles whose front may be anywhere in
/// [lo_m(tau), hi_m(tau)].
ZoneRelation worst_relation(const std::vector<PredictedVehicle>& vehicles, double tau_s, double l_m);

/// The merge rule at one instant: the ego (not merged, l in [merge_start, lane_end)) may change
/// lanes if (1) it is outside every caution zone, or (2) it is at or beyond merge_by and outside
/// every prohibited zone; and in both cases the gap to every vehicle ahead is at least the RSS
/// distance (ego behind) and the gap to every vehicle behind at least the RSS distance (vehicle
/// behind). `tau_s` is the time since the prediction (0 with measured vehicles).
bool merge_allowed(const scenario::Scenario& s, double l_m, double v_mps,
                   const std::vector<PredictedVehicle>& vehicles, double tau_s);

}  // namespace merge::sim
