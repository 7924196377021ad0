#include "merge/sumo/routes.hpp"

#include <cstdio>

namespace merge::sumo {

namespace {

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string attr(const char* name, const std::string& value) {
  return std::string(" ") + name + "=\"" + value + "\"";
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

/// Flow vehicles end long after any episode.
constexpr double kFlowEndS = 1e6;
/// The listed vehicles' and the ego's speed factors: high enough that their own max speed
/// (set when they are added), not the lane limit, is what they aim for.
constexpr double kUncappedSpeedFactor = 3.0;
/// The externally driven ego: no speed cap of its own below any planner's.
constexpr double kEgoMaxSpeedMps = 70.0;

}  // namespace

std::string vtype_xml(const std::string& id, const scenario::CarFollowing& c,
                      const std::string& extra) {
  std::string s = "  <vType" + attr("id", id);
  s += attr("carFollowModel", c.model == scenario::CarFollowModel::kIdm ? "IDM" : "Krauss");
  s += attr("accel", num(c.accel_mps2)) + attr("decel", num(c.decel_mps2));
  s += attr("emergencyDecel", num(c.emergency_decel_mps2)) + attr("tau", num(c.tau_s));
  s += attr("minGap", num(c.min_gap_m)) + attr("length", num(c.length_m));
  if (c.model == scenario::CarFollowModel::kIdm) s += attr("delta", num(c.delta));
  else s += attr("sigma", num(c.sigma));
  return s + extra + "/>\n";
}

std::string routes_xml(const Network& n, const scenario::TrafficSpec& t) {
  const double limit = n.geometry.target_speed_mps;
  const auto& sp = t.speed;
  const std::string factor = "normc(" + num(sp.mean_mps / limit) + "," + num(sp.dev_mps / limit) +
                             "," + num(sp.min_mps / limit) + "," + num(sp.max_mps / limit) + ")";
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<routes>\n";
  s += vtype_xml(kTrafficType, t.car_following, attr("speedFactor", factor) + attr("laneChangeModel", "LC2013"));
  s += vtype_xml(kListedType, t.car_following,
                 attr("speedFactor", num(kUncappedSpeedFactor)) + attr("speedDev", "0") +
                     attr("laneChangeModel", "LC2013"));
  s += "  <vType" + attr("id", kEgoExternalType) + attr("maxSpeed", num(kEgoMaxSpeedMps)) +
       attr("speedFactor", num(kUncappedSpeedFactor)) + attr("speedDev", "0") +
       attr("accel", "10") + attr("decel", "10") + attr("emergencyDecel", "20") + "/>\n";
  // SUMO's own driver: its defaults (Krauss, LC2013), exactly the lane limit as desired speed.
  s += "  <vType" + attr("id", kEgoSumoType) + attr("carFollowModel", "Krauss") +
       attr("laneChangeModel", "LC2013") + attr("speedFactor", "1") + attr("speedDev", "0") + "/>\n";
  s += "  <route" + attr("id", "main") + attr("edges", join(n.main_route)) + "/>\n";
  s += "  <route" + attr("id", "ramp") + attr("edges", join(n.ramp_route)) + "/>\n";
  for (std::size_t k = 0; k < t.lane_flows_vph.size(); ++k) {
    const double q = t.lane_flows_vph[k];
    if (q <= 0) continue;
    s += "  <flow" + attr("id", "flow" + std::to_string(k)) + attr("type", kTrafficType) +
         attr("route", "main") + attr("begin", "0") + attr("end", num(kFlowEndS)) +
         (t.arrivals == scenario::Arrivals::kRegular ? attr("vehsPerHour", num(q))
                                                     : attr("probability", num(q / 3600.0))) +
         attr("departLane", std::to_string(k)) + attr("departSpeed", "max") +
         attr("departPos", "base") + "/>\n";
  }
  return s + "</routes>\n";
}

}  // namespace merge::sumo
