#include "merge/sumo/position_map.hpp"

#include <cstdio>
#include <stdexcept>

namespace merge::sumo {

std::optional<RoadPosition> to_road(const Network& n, const LanePosition& p) {
  const EdgeSpan* e = n.find(p.edge);
  if (!e || p.lane < 0 || p.lane >= e->lanes) return std::nullopt;
  return RoadPosition{p.lane + e->lane_offset, e->start_m + p.pos_m};
}

std::optional<RoadPosition> to_road(const Network& n, const std::string& lane_id, double pos_m) {
  const auto cut = lane_id.rfind('_');
  if (cut == std::string::npos || cut + 1 == lane_id.size()) return std::nullopt;
  int lane = 0;
  for (std::size_t i = cut + 1; i < lane_id.size(); ++i) {
    if (lane_id[i] < '0' || lane_id[i] > '9' || lane > 1000) return std::nullopt;
    lane = lane * 10 + (lane_id[i] - '0');
  }
  return to_road(n, LanePosition{lane_id.substr(0, cut), lane, pos_m});
}

LanePosition to_sumo(const Network& n, const RoadPosition& p) {
  const EdgeSpan* last = nullptr;
  for (const auto& id : p.lane == 0 ? n.ramp_route : n.main_route) {
    const EdgeSpan& e = *n.find(id);
    if (!e.has_lane(p.lane)) continue;
    if (p.l_m >= e.start_m && p.l_m < e.end_m) return {e.id, p.lane - e.lane_offset, p.l_m - e.start_m};
    last = &e;
  }
  if (last && p.l_m == last->end_m) return {last->id, p.lane - last->lane_offset, last->length_m()};
  char buf[160];
  std::snprintf(buf, sizeof buf, "no SUMO lane for road lane %d at l = %.3f m", p.lane, p.l_m);
  throw std::out_of_range(buf);
}

}  // namespace merge::sumo
