#pragma once
// How the four zone bounds around a vehicle are sized (docs/model.md §2.1). The bounds are
// positions of the EGO's front bumper; [pr, pf] is prohibited, [cr, pr) and (pf, cf] caution.
//
// Two ways:
//  - kOffsets: plain metre offsets from the vehicle's front position p: bounds = p + offset.
//  - kHeadway: gaps that grow with the vehicle's speed v, as a standstill distance plus a time gap:
//      rear (ego behind the vehicle): bumper gap (p - length) - l_ego >= d  =>  bound = p - length - d
//      front (ego ahead of it):       bumper gap (l_ego - ego_length) - p >= d =>  bound = p + ego_length + d
//    with d = standstill_m + time_gap_s * v for the prohibited and the caution bound separately.
//    The vehicle's measured speed is used over the whole horizon (constant-speed prediction), so
//    the bounds are constant offsets during one plan.
#include "merge/dmdp/problem.hpp"

namespace merge::scenario {

enum class ZoneKind { kOffsets, kHeadway };

/// One headway-based gap: d = standstill_m + time_gap_s * v.
struct Headway {
  double standstill_m = 2.0;  // [m] gap at standstill, >= 0
  double time_gap_s = 0.5;    // [s] time gap, >= 0
};

struct ZoneSpec {
  ZoneKind kind = ZoneKind::kOffsets;
  dmdp::ZoneOffsets offsets{-35.0, -15.0, 15.0, 35.0};  // [m] kOffsets: cr <= pr <= pf <= cf
  Headway prohibited{3.0, 0.3};                         // kHeadway: the prohibited gap
  Headway caution{5.0, 1.0};                            // kHeadway: the ideal (caution) gap
};

/// The offsets (from the vehicle's front position) the spec gives for a vehicle of length
/// `vehicle_length_m` driving at `v_mps`, next to an ego of length `ego_length_m`.
dmdp::ZoneOffsets zone_offsets(const ZoneSpec& spec, double v_mps, double vehicle_length_m,
                               double ego_length_m);

/// The bounds around a vehicle whose front is at p_m, driving at v_mps.
dmdp::ZoneBounds zone_bounds(const ZoneSpec& spec, double p_m, double v_mps,
                             double vehicle_length_m, double ego_length_m);

}  // namespace merge::scenario
