#include "merge/scenario/zones.hpp"

namespace merge::scenario {

dmdp::ZoneOffsets zone_offsets(const ZoneSpec& spec, double v_mps, double vehicle_length_m,
                               double ego_length_m) {
  if (spec.kind == ZoneKind::kOffsets) return spec.offsets;
  const double dp = spec.prohibited.standstill_m + spec.prohibited.time_gap_s * v_mps;
  const double dc = spec.caution.standstill_m + spec.caution.time_gap_s * v_mps;
  dmdp::ZoneOffsets o;
  o.pr_m = -vehicle_length_m - dp;
  o.cr_m = -vehicle_length_m - (dc > dp ? dc : dp);
  o.pf_m = ego_length_m + dp;
  o.cf_m = ego_length_m + (dc > dp ? dc : dp);
  return o;
}

dmdp::ZoneBounds zone_bounds(const ZoneSpec& spec, double p_m, double v_mps,
                             double vehicle_length_m, double ego_length_m) {
  const dmdp::ZoneOffsets o = zone_offsets(spec, v_mps, vehicle_length_m, ego_length_m);
  return {p_m + o.cr_m, p_m + o.pr_m, p_m + o.pf_m, p_m + o.cf_m};
}

}  // namespace merge::scenario
