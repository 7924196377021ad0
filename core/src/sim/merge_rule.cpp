#include "merge/sim/merge_rule.hpp"

#include "merge/scenario/zones.hpp"
#include "merge/sim/rss.hpp"

namespace merge::sim {

ZoneRelation zone_relation(const dmdp::ZoneBounds& z, double l_m) {
  if (l_m >= z.pr_m && l_m <= z.pf_m) return ZoneRelation::kProhibited;
  if (l_m >= z.cr_m && l_m <= z.cf_m) return ZoneRelation::kCaution;
  return ZoneRelation::kFree;
}

std::vector<dmdp::ZoneBounds> real_zones(const scenario::Scenario& s,
                                         const std::vector<VehicleSample>& vehicles) {
  std::vector<dmdp::ZoneBounds> z;
  z.reserve(vehicles.size());
  for (std::size_t i = 0; i < vehicles.size(); ++i)
    z.push_back(scenario::zone_bounds(s.vehicles[i].zones, vehicles[i].l_m, vehicles[i].v_mps,
                                      s.vehicles[i].length_m, s.ego.length_m));
  return z;
}

ZoneRelation worst_relation(const std::vector<PredictedVehicle>& vehicles, double tau, double l) {
  ZoneRelation worst = ZoneRelation::kFree;
  for (const PredictedVehicle& p : vehicles) {
    const double lo = p.lo_m(tau), hi = p.hi_m(tau);
    const dmdp::ZoneBounds z{lo + p.offsets.cr_m, lo + p.offsets.pr_m, hi + p.offsets.pf_m,
                             hi + p.offsets.cf_m};
    const ZoneRelation r = zone_relation(z, l);
    if (r == ZoneRelation::kProhibited) return r;
    if (r == ZoneRelation::kCaution) worst = r;
  }
  return worst;
}

bool merge_allowed(const scenario::Scenario& s, double l, double v,
                   const std::vector<PredictedVehicle>& vehicles, double tau) {
  if (l < s.road.merge_start_m || l >= s.road.lane_end_m) return false;
  const ZoneRelation r = worst_relation(vehicles, tau, l);
  const bool gap_ok = r == ZoneRelation::kFree || (l >= s.road.merge_by_m && r == ZoneRelation::kCaution);
  if (!gap_ok) return false;
  // The new leader: the nearest vehicle whose front is surely ahead of the ego's; the new
  // follower: the nearest whose front is surely at or behind it.
  const PredictedVehicle* leader = nullptr;
  const PredictedVehicle* follower = nullptr;
  double leader_lo = 0, follower_hi = 0;
  for (const PredictedVehicle& p : vehicles) {
    const double lo = p.lo_m(tau), hi = p.hi_m(tau);
    if (lo > l) {
      if (!leader || lo < leader_lo) leader = &p, leader_lo = lo;
    } else if (hi <= l) {
      if (!follower || hi > follower_hi) follower = &p, follower_hi = hi;
    } else {
      return false;  // its front may be level with the ego's
    }
  }
  const auto& rss = s.merge_rule.rss;
  if (leader && leader_lo - leader->length_m - l < rss_safe_distance_m(rss, v, leader->v_mps))
    return false;
  if (follower && l - s.ego.length_m - follower_hi < rss_safe_distance_m(rss, follower->v_mps, v))
    return false;
  return true;
}

}  // namespace merge::sim
