#include "merge/scenario/traffic_io.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <sstream>

namespace merge::scenario {

using nlohmann::json;

const char* to_string(TrafficEngine e) { return e == TrafficEngine::kSumo ? "sumo" : "internal"; }
const char* to_string(CarFollowModel m) { return m == CarFollowModel::kKrauss ? "krauss" : "idm"; }
const char* to_string(Arrivals a) { return a == Arrivals::kRandom ? "random" : "regular"; }

namespace {

constexpr int kMaxMainLanes = 8;
constexpr std::int64_t kMaxSeed = 2147483647;  // SUMO's --seed is an int
constexpr double kMaxRandomLaneFlowVph = 3600;  // one Bernoulli trial a second

std::string num(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

/// Where a field is: the file and the JSON pointer of the object that holds it.
struct Where {
  const std::string& file;
  std::string object;  // "/traffic/speed"
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw ScenarioError(file, key.empty() ? object : object + "/" + key, reason);
  }
  Where inside(const std::string& key) const { return {file, object + "/" + key}; }
};

void require_object(const json& j, const Where& w) {
  if (!j.is_object()) w.fail("", std::string("must be an object, got ") + j.type_name());
}

/// Refuses every key of `j` that is not in `known` (typos are errors, not ignored settings).
void refuse_unknown(const json& j, std::initializer_list<const char*> known, const Where& w) {
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return it.key() == k; }))
      w.fail(it.key(), "unknown field");
}

/// Sets `out` from j[key] when present; the value must be a finite number.
bool read_number(const json& j, const char* key, double& out, const Where& w) {
  const auto it = j.find(key);
  if (it == j.end()) return false;
  if (!it->is_number()) w.fail(key, std::string("must be a number, got ") + it->type_name());
  const double x = it->get<double>();
  if (!std::isfinite(x)) w.fail(key, "must be finite");
  out = x;
  return true;
}

bool read_integer(const json& j, const char* key, std::int64_t lo, std::int64_t hi,
                  std::int64_t& out, const Where& w) {
  const auto it = j.find(key);
  if (it == j.end()) return false;
  if (!it->is_number_integer())
    w.fail(key, std::string("must be an integer, got ") + (it->is_number() ? it->dump() : it->type_name()));
  const bool too_big = it->is_number_unsigned() && it->get<unsigned long long>() > static_cast<unsigned long long>(hi);
  if (too_big || it->get<long long>() < lo || it->get<long long>() > hi)
    w.fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + it->dump());
  out = it->get<long long>();
  return true;
}

/// Reads j[key] as one of `names` (index into names) when present.
bool read_choice(const json& j, const char* key, std::initializer_list<const char*> names, int& out,
                 const Where& w) {
  const auto it = j.find(key);
  if (it == j.end()) return false;
  std::string all;
  for (const char* n : names) {
    all += all.empty() ? "\"" : " or \"";
    all += n;
    all += '"';
  }
  if (!it->is_string()) w.fail(key, "must be " + all + ", got " + it->dump());
  int i = 0;
  for (const char* n : names) {
    if (it->get<std::string>() == n) {
      out = i;
      return true;
    }
    ++i;
  }
  w.fail(key, "must be " + all + ", got \"" + it->get<std::string>() + "\"");
}

void parse_flows(const json& j, TrafficSpec& t, const Where& w) {
  if (j.contains("flow_vph") && j.contains("lane_flows_vph"))
    w.fail("flow_vph", "give either flow_vph (the whole road) or lane_flows_vph (one a lane), not both");
  double total = 1200.0;
  if (const auto it = j.find("lane_flows_vph"); it != j.end()) {
    if (!it->is_array()) w.fail("lane_flows_vph", std::string("must be an array, got ") + it->type_name());
    t.lane_flows_vph.assign(it->size(), 0.0);
    const Where lanes = w.inside("lane_flows_vph");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& q = (*it)[i];
      if (!q.is_number()) lanes.fail(std::to_string(i), std::string("must be a number, got ") + q.type_name());
      t.lane_flows_vph[i] = q.get<double>();
    }
    return;
  }
  read_number(j, "flow_vph", total, w);
  if (!(total >= 0)) w.fail("flow_vph", "must be >= 0, got " + num(total));
  t.lane_flows_vph.assign(static_cast<std::size_t>(t.main_lanes), total / t.main_lanes);
}

void parse_speed(const json& j, SpeedDistribution& s, const Where& w) {
  require_object(j, w);
  refuse_unknown(j, {"mean_mps", "dev_mps", "min_mps", "max_mps"}, w);
  const bool mean = read_number(j, "mean_mps", s.mean_mps, w);
  const bool dev = read_number(j, "dev_mps", s.dev_mps, w);
  const bool lo = read_number(j, "min_mps", s.min_mps, w);
  const bool hi = read_number(j, "max_mps", s.max_mps, w);
  if (lo != hi) w.fail(lo ? "max_mps" : "min_mps", "min_mps and max_mps go together");
  if (!mean && !lo) w.fail("", "give mean_mps (and dev_mps), or min_mps and max_mps, or all four");
  if (!mean) s.mean_mps = 0.5 * (s.min_mps + s.max_mps);
  if (!mean && !dev) s.dev_mps = 0.25 * (s.max_mps - s.min_mps);
  if (!lo) {
    s.min_mps = std::max(0.0, s.mean_mps - 3.0 * s.dev_mps);
    s.max_mps = s.mean_mps + 3.0 * s.dev_mps;
  }
}

void parse_car_following(const json& j, CarFollowing& c, const Where& w) {
  require_object(j, w);
  int model = 0;
  read_choice(j, "model", {"idm", "krauss"}, model, w);
  c.model = model == 1 ? CarFollowModel::kKrauss : CarFollowModel::kIdm;
  if (c.model == CarFollowModel::kIdm)
    refuse_unknown(j, {"model", "accel_mps2", "decel_mps2", "emergency_decel_mps2", "tau_s",
                       "min_gap_m", "length_m", "delta"}, w);
  else
    refuse_unknown(j, {"model", "accel_mps2", "decel_mps2", "emergency_decel_mps2", "tau_s",
                       "min_gap_m", "length_m", "sigma"}, w);
  read_number(j, "accel_mps2", c.accel_mps2, w);
  read_number(j, "decel_mps2", c.decel_mps2, w);
  read_number(j, "emergency_decel_mps2", c.emergency_decel_mps2, w);
  read_number(j, "tau_s", c.tau_s, w);
  read_number(j, "min_gap_m", c.min_gap_m, w);
  read_number(j, "length_m", c.length_m, w);
  read_number(j, "delta", c.delta, w);
  read_number(j, "sigma", c.sigma, w);
}

void parse_cooperation(const json& j, Cooperation& c, const Where& w) {
  if (j.is_boolean()) {  // "cooperative": true is short for {"enabled": true}
    c.enabled = j.get<bool>();
    return;
  }
  require_object(j, w);
  refuse_unknown(j, {"enabled", "time_gap_s", "space_gap_m", "max_decel_mps2"}, w);
  if (const auto it = j.find("enabled"); it != j.end()) {
    if (!it->is_boolean()) w.fail("enabled", "must be true or false, got " + it->dump());
    c.enabled = it->get<bool>();
  }
  read_number(j, "time_gap_s", c.time_gap_s, w);
  read_number(j, "space_gap_m", c.space_gap_m, w);
  read_number(j, "max_decel_mps2", c.max_decel_mps2, w);
}

void check_positive(double x, const char* key, const Where& w) {
  if (!(x > 0) || !std::isfinite(x)) w.fail(key, "must be > 0, got " + num(x));
}
void check_non_negative(double x, const char* key, const Where& w) {
  if (!(x >= 0) || !std::isfinite(x)) w.fail(key, "must be >= 0, got " + num(x));
}

void validate_speed(const SpeedDistribution& s, const Where& w) {
  check_positive(s.mean_mps, "mean_mps", w);
  check_non_negative(s.dev_mps, "dev_mps", w);
  check_non_negative(s.min_mps, "min_mps", w);
  if (!(s.max_mps > s.min_mps))
    w.fail("max_mps", "must be > min_mps = " + num(s.min_mps) + ", got " + num(s.max_mps));
  if (s.mean_mps < s.min_mps || s.mean_mps > s.max_mps)
    w.fail("mean_mps", "must be in [min_mps, max_mps] = [" + num(s.min_mps) + ", " +
                           num(s.max_mps) + "], got " + num(s.mean_mps));
}

void validate_car_following(const CarFollowing& c, const Where& w) {
  check_positive(c.accel_mps2, "accel_mps2", w);
  check_positive(c.decel_mps2, "decel_mps2", w);
  check_positive(c.emergency_decel_mps2, "emergency_decel_mps2", w);
  if (c.emergency_decel_mps2 < c.decel_mps2)
    w.fail("emergency_decel_mps2", "must be >= decel_mps2 = " + num(c.decel_mps2) + ", got " +
                                       num(c.emergency_decel_mps2));
  check_positive(c.tau_s, "tau_s", w);
  check_non_negative(c.min_gap_m, "min_gap_m", w);
  check_positive(c.length_m, "length_m", w);
  check_positive(c.delta, "delta", w);
  if (!(c.sigma >= 0 && c.sigma <= 1)) w.fail("sigma", "must be in [0, 1], got " + num(c.sigma));
}

}  // namespace

void validate_traffic(const TrafficSpec& t, const std::string& prefix, const std::string& file) {
  const Where w{file, prefix};
  if (t.main_lanes < 1 || t.main_lanes > kMaxMainLanes)
    w.fail("main_lanes", "must be in [1, " + std::to_string(kMaxMainLanes) + "], got " +
                             std::to_string(t.main_lanes));
  if (t.lane_flows_vph.size() != static_cast<std::size_t>(t.main_lanes))
    w.fail("lane_flows_vph", "needs one flow a main lane (main_lanes = " +
                                 std::to_string(t.main_lanes) + "), got " +
                                 std::to_string(t.lane_flows_vph.size()));
  const Where lanes = w.inside("lane_flows_vph");
  for (std::size_t i = 0; i < t.lane_flows_vph.size(); ++i) {
    const double q = t.lane_flows_vph[i];
    check_non_negative(q, std::to_string(i).c_str(), lanes);
    if (t.arrivals == Arrivals::kRandom && q > kMaxRandomLaneFlowVph)
      lanes.fail(std::to_string(i), "random arrivals allow at most 3600 veh/h a lane, got " + num(q));
  }
  validate_speed(t.speed, w.inside("speed"));
  validate_car_following(t.car_following, w.inside("car_following"));
  const Where coop = w.inside("cooperative");
  check_positive(t.cooperation.time_gap_s, "time_gap_s", coop);
  check_non_negative(t.cooperation.space_gap_m, "space_gap_m", coop);
  check_positive(t.cooperation.max_decel_mps2, "max_decel_mps2", coop);
  if (t.seed < 0 || t.seed > kMaxSeed)
    w.fail("seed", "must be in [0, " + std::to_string(kMaxSeed) + "], got " + std::to_string(t.seed));
  check_non_negative(t.warmup_s, "warmup_s", w);
  if (!(t.step_s > 0 && t.step_s <= 1)) w.fail("step_s", "must be in (0, 1], got " + num(t.step_s));
}

TrafficSpec traffic_from_json(const json& j, const std::string& prefix, const std::string& file) {
  const Where w{file, prefix};
  require_object(j, w);
  refuse_unknown(j, {"engine", "main_lanes", "flow_vph", "lane_flows_vph", "arrivals", "speed",
                     "car_following", "cooperative", "seed", "warmup_s", "step_s"}, w);
  TrafficSpec t;
  int choice = 0;
  if (read_choice(j, "engine", {"internal", "sumo"}, choice, w))
    t.engine = choice == 1 ? TrafficEngine::kSumo : TrafficEngine::kInternal;
  std::int64_t lanes = t.main_lanes;
  read_integer(j, "main_lanes", 1, kMaxMainLanes, lanes, w);
  t.main_lanes = static_cast<int>(lanes);
  parse_flows(j, t, w);
  if (read_choice(j, "arrivals", {"regular", "random"}, choice, w))
    t.arrivals = choice == 1 ? Arrivals::kRandom : Arrivals::kRegular;
  if (const auto it = j.find("speed"); it != j.end()) parse_speed(*it, t.speed, w.inside("speed"));
  if (const auto it = j.find("car_following"); it != j.end())
    parse_car_following(*it, t.car_following, w.inside("car_following"));
  if (const auto it = j.find("cooperative"); it != j.end())
    parse_cooperation(*it, t.cooperation, w.inside("cooperative"));
  read_integer(j, "seed", 0, kMaxSeed, t.seed, w);
  read_number(j, "warmup_s", t.warmup_s, w);
  read_number(j, "step_s", t.step_s, w);
  validate_traffic(t, prefix, file);
  return t;
}

json traffic_to_json(const TrafficSpec& t) {
  const CarFollowing& c = t.car_following;
  json cf = {{"model", to_string(c.model)},
             {"accel_mps2", c.accel_mps2},
             {"decel_mps2", c.decel_mps2},
             {"emergency_decel_mps2", c.emergency_decel_mps2},
             {"tau_s", c.tau_s},
             {"min_gap_m", c.min_gap_m},
             {"length_m", c.length_m}};
  if (c.model == CarFollowModel::kIdm) cf["delta"] = c.delta;
  else cf["sigma"] = c.sigma;
  return {{"engine", to_string(t.engine)},
          {"main_lanes", t.main_lanes},
          {"lane_flows_vph", t.lane_flows_vph},
          {"arrivals", to_string(t.arrivals)},
          {"speed", {{"mean_mps", t.speed.mean_mps}, {"dev_mps", t.speed.dev_mps},
                     {"min_mps", t.speed.min_mps}, {"max_mps", t.speed.max_mps}}},
          {"car_following", cf},
          {"cooperative", {{"enabled", t.cooperation.enabled},
                           {"time_gap_s", t.cooperation.time_gap_s},
                           {"space_gap_m", t.cooperation.space_gap_m},
                           {"max_decel_mps2", t.cooperation.max_decel_mps2}}},
          {"seed", t.seed},
          {"warmup_s", t.warmup_s},
          {"step_s", t.step_s}};
}

bool operator==(const TrafficSpec& a, const TrafficSpec& b) {
  return traffic_to_json(a) == traffic_to_json(b);
}

}  // namespace merge::scenario
