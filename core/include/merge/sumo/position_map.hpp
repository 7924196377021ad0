#pragma once
// Between SUMO's positions (edge, lane index, position of the front bumper along the lane) and
// the project's (lane, l): l is the front bumper on the common longitudinal axis, the ramp
// projected onto the target lane (merge/sumo/road_network.hpp has the layout and lane numbers).
#include <optional>
#include <string>

#include "merge/sumo/road_network.hpp"

namespace merge::sumo {

/// A position on the project's road.
struct RoadPosition {
  int lane = 0;      // 0 = the ego's lane (ramp, acceleration lane), 1 = target lane, 2.. left
  double l_m = 0.0;  // [m] front bumper
};

/// A position in SUMO's network.
struct LanePosition {
  std::string edge;
  int lane = 0;        // SUMO's lane index on the edge (0 = rightmost)
  double pos_m = 0.0;  // [m] front bumper from the lane's start
};

/// The road position of a SUMO position; nothing for an edge or lane not in the network.
std::optional<RoadPosition> to_road(const Network& n, const LanePosition& p);

/// The same from SUMO's lane id ("merge0_1") and position; nothing for an unknown lane (for
/// instance a junction-internal one).
std::optional<RoadPosition> to_road(const Network& n, const std::string& lane_id, double pos_m);

/// The SUMO position of a road position: the edge holding l (an edge's end belongs to the next
/// edge, except at the end of the lane). Throws std::out_of_range naming the lane and l when the
/// lane does not exist there (lane 0 beyond the lane end, a lane the road does not have).
LanePosition to_sumo(const Network& n, const RoadPosition& p);

}  // namespace merge::sumo
