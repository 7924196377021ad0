#include "merge/sumo/episode.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "merge/sumo/routes.hpp"

namespace merge::sumo {

RoadGeometry road_geometry(const scenario::Scenario& s, const scenario::TrafficSpec& t) {
  RoadGeometry g;
  g.merge_start_m = s.road.merge_start_m;
  g.lane_end_m = s.road.lane_end_m;
  g.target_speed_mps = s.road.target_lane_speed_limit_mps;
  g.ramp_limit = s.speed_limit;
  g.main_lanes = t.main_lanes;
  const double ego_rear = s.ego.l_m - s.ego.length_m;
  g.ramp_start_m = std::min(ego_rear - kRampBeforeEgoM, s.road.merge_start_m - kRampBeforeEgoM);
  double rear = std::min(ego_rear, s.road.merge_start_m);
  double front = s.road.lane_end_m;
  for (const auto& v : s.vehicles) {
    rear = std::min(rear, v.l_m - v.length_m);
    front = std::max(front, v.l_m);
  }
  g.main_start_m = rear - kUpstreamRoadM;
  g.main_end_m = front + kDownstreamRoadM;
  return g;
}

namespace {

/// SUMO names the flow vehicles "flow<lane>.<n>" and the ego "ego": a listed vehicle must not.
void check_ids(const scenario::Scenario& s) {
  for (const auto& v : s.vehicles) {
    const bool flow_like = v.id.rfind("flow", 0) == 0 &&
                           v.id.find_first_not_of("0123456789.", 4) == std::string::npos;
    if (v.id == "ego" || flow_like)
      throw std::invalid_argument("vehicle id \"" + v.id + "\" is taken by SUMO's own vehicles "
                                  "(\"ego\", \"flow<lane>.<n>\"); rename it");
  }
  if (s.ego.l_m >= s.road.lane_end_m)
    throw std::invalid_argument("the ego starts at or beyond the lane end; SUMO has no lane for it");
}

}  // namespace

Episode make_episode(const scenario::Scenario& s, const scenario::TrafficSpec& t, EgoDriver driver,
                     const EpisodeFiles& files) {
  check_ids(s);
  Episode e;
  e.network = make_network(road_geometry(s, t));
  e.net_file = build_network(e.network, files.cache_dir, files.netconvert).net_file;
  e.route_file = cache_text_file(files.cache_dir, "routes", ".rou.xml", routes_xml(e.network, t));
  e.step_s = t.step_s;
  e.warmup_steps = static_cast<int>(std::llround(t.warmup_s / t.step_s));
  e.seed = t.seed;
  e.driver = driver;
  e.cooperation = t.cooperation;
  e.clear_gap_s = t.car_following.tau_s;
  e.clear_gap_m = t.car_following.min_gap_m;
  e.clear_decel_mps2 = t.car_following.decel_mps2;
  for (const auto& v : s.vehicles) e.vehicles.push_back({v.id, 1, v.l_m, v.v_mps, v.length_m});
  e.ego = {"ego", 0, s.ego.l_m, s.ego.v_mps, s.ego.length_m};
  return e;
}

std::vector<std::string> sumo_arguments(const Episode& e) {
  char step[32];
  std::snprintf(step, sizeof step, "%.9g", e.step_s);
  return {"--net-file", e.net_file.string(),
          "--route-files", e.route_file.string(),
          "--step-length", step,
          "--step-method.ballistic", "true",
          "--seed", std::to_string(e.seed),
          "--collision.action", "warn",
          "--collision.check-junctions", "true",
          "--collision.mingap-factor", "0",
          "--time-to-teleport", "-1",
          "--no-step-log", "true",
          "--duration-log.disable", "true"};
}

}  // namespace merge::sumo
