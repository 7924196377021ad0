#include "merge/scenario/scenario_io.hpp"

#include "merge/scenario/traffic_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <system_error>

namespace merge::scenario {

using nlohmann::json;

ScenarioError::ScenarioError(std::string file, std::string pointer, std::string reason)
    : std::runtime_error(file + ": " + (pointer.empty() ? std::string("/") : pointer) + ": " +
                         reason),
      file_(std::move(file)),
      pointer_(std::move(pointer)),
      reason_(std::move(reason)) {}

namespace {

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

const char* type_name(const json& j) { return j.type_name(); }

/// Reads one JSON object field by field, remembering which keys were read, so that unknown keys
/// can be refused at the end. Every error carries the JSON pointer of the field.
class Obj {
 public:
  Obj(const json& j, std::string ptr, const std::string& file)
      : j_(j), ptr_(std::move(ptr)), file_(file) {
    if (!j_.is_object()) fail("", std::string("must be an object, got ") + type_name(j_));
  }

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw ScenarioError(file_, key.empty() ? ptr_ : ptr_ + "/" + key, reason);
  }
  std::string at(const std::string& key) const { return ptr_ + "/" + key; }
  bool has(const std::string& key) const { return j_.contains(key); }

  const json& raw(const std::string& key) {
    used_.insert(key);
    return j_.at(key);
  }

  const json* get(const std::string& key, bool required) {
    used_.insert(key);
    auto it = j_.find(key);
    if (it == j_.end()) {
      if (required) fail(key, "required field is missing");
      return nullptr;
    }
    return &*it;
  }

  void number(const std::string& key, double& out, bool required = false) {
    const json* v = get(key, required);
    if (!v) return;
    if (!v->is_number()) fail(key, std::string("must be a number, got ") + type_name(*v));
    const double x = v->get<double>();
    if (!std::isfinite(x)) fail(key, "must be finite");
    out = x;
  }
  void integer(const std::string& key, int& out, bool required = false) {
    const json* v = get(key, required);
    if (!v) return;
    if (!v->is_number_integer())
      fail(key, std::string("must be an integer, got ") + (v->is_number() ? v->dump() : type_name(*v)));
    // get<long long>() would wrap an unsigned value above LLONG_MAX to a negative number.
    if (v->is_number_unsigned() && v->get<unsigned long long>() > 2000000000ULL)
      fail(key, "integer out of range, got " + v->dump());
    const auto x = v->get<long long>();
    if (x < -2000000000LL || x > 2000000000LL) fail(key, "integer out of range");
    out = static_cast<int>(x);
  }
  void string(const std::string& key, std::string& out, bool required = false) {
    const json* v = get(key, required);
    if (!v) return;
    if (!v->is_string()) fail(key, std::string("must be a string, got ") + type_name(*v));
    out = v->get<std::string>();
  }

  /// Refuses every key that was not read.
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!used_.count(it.key())) fail(it.key(), "unknown field");
  }

 private:
  const json& j_;
  std::string ptr_;
  const std::string& file_;
  std::set<std::string> used_;
};

// ---- checks --------------------------------------------------------------------------------

struct Checker {
  const std::string& file;
  [[noreturn]] void fail(const std::string& ptr, const std::string& reason) const {
    throw ScenarioError(file, ptr, reason);
  }
  void finite(const std::string& p, double x) const {
    if (!std::isfinite(x)) fail(p, "must be finite, got " + fmt(x));
  }
  void positive(const std::string& p, double x) const {
    finite(p, x);
    if (!(x > 0)) fail(p, "must be > 0, got " + fmt(x));
  }
  void non_negative(const std::string& p, double x) const {
    finite(p, x);
    if (!(x >= 0)) fail(p, "must be >= 0, got " + fmt(x));
  }
};

const char* lattice_field(dmdp::ErrorCode c) {
  using E = dmdp::ErrorCode;
  switch (c) {
    case E::kInvalidTimeStep: return "dt_s";
    case E::kInvalidJerkStep: return "dj_mps3";
    case E::kJerkLimitBelowStep: return "j_max_mps3";
    case E::kAccelLimitBelowQuantum: return "a_max_mps2";
    case E::kInvalidSpeedCap: return "v_cap_mps";
    case E::kInvalidHorizon: return "horizon_steps";
    case E::kInvalidGamma: return "gamma";
    case E::kInvalidThinning: return "thinning";
    case E::kInvalidThreads: return "threads";
    case E::kInvalidMemoryBudget: return "memory_budget_mib";
    default: return "";
  }
}

// ---- parsing -------------------------------------------------------------------------------

void parse_headway(const json& j, const std::string& ptr, const std::string& file, Headway& h) {
  Obj o(j, ptr, file);
  o.number("standstill_m", h.standstill_m, true);
  o.number("time_gap_s", h.time_gap_s, true);
  o.finish();
}

void parse_zones(const json& j, const std::string& ptr, const std::string& file, ZoneSpec& z) {
  Obj o(j, ptr, file);
  std::string type;
  o.string("type", type, true);
  if (type == "offsets") {
    z.kind = ZoneKind::kOffsets;
    o.number("cr_m", z.offsets.cr_m, true);
    o.number("pr_m", z.offsets.pr_m, true);
    o.number("pf_m", z.offsets.pf_m, true);
    o.number("cf_m", z.offsets.cf_m, true);
  } else if (type == "headway") {
    z.kind = ZoneKind::kHeadway;
    parse_headway(*o.get("prohibited", true), o.at("prohibited"), file, z.prohibited);
    parse_headway(*o.get("caution", true), o.at("caution"), file, z.caution);
  } else {
    o.fail("type", "must be \"offsets\" or \"headway\", got \"" + type + "\"");
  }
  o.finish();
}

void parse_prediction(const json& j, const std::string& file, PredictionSettings& p) {
  Obj o(j, "/planner/prediction", file);
  std::string type;
  o.string("type", type, true);
  if (type == "constant") {
    p.kind = PredictionKind::kConstantSpeed;
  } else if (type == "bounded") {
    p.kind = PredictionKind::kBoundedAcceleration;
    o.number("accel_mps2", p.accel_mps2);
    o.number("decel_mps2", p.decel_mps2);
  } else {
    o.fail("type", "must be \"constant\" or \"bounded\", got \"" + type + "\"");
  }
  o.finish();
}

void parse_behaviour(const json& j, const std::string& ptr, const std::string& file,
                     Behaviour& b) {
  Obj o(j, ptr, file);
  std::string type;
  o.string("type", type, true);
  b.changes.clear();
  if (type == "constant") {
    b.kind = BehaviourKind::kConstantSpeed;
  } else if (type == "scripted") {
    b.kind = BehaviourKind::kScripted;
    const json* ch = o.get("changes", true);
    if (!ch->is_array()) o.fail("changes", std::string("must be an array, got ") + type_name(*ch));
    for (std::size_t i = 0; i < ch->size(); ++i) {
      Obj c((*ch)[i], o.at("changes") + "/" + std::to_string(i), file);
      SpeedChange s;
      c.number("t_s", s.t_s, true);
      c.number("v_mps", s.v_mps, true);
      c.number("a_mps2", s.a_mps2, true);
      c.finish();
      b.changes.push_back(s);
    }
  } else {
    o.fail("type", "must be \"constant\" or \"scripted\", got \"" + type + "\"");
  }
  o.finish();
}

void parse_lattice(const json& j, const std::string& ptr, const std::string& file,
                   dmdp::LatticeParams& p) {
  Obj o(j, ptr, file);
  o.number("dt_s", p.dt_s);
  o.number("dj_mps3", p.dj_mps3);
  o.number("j_max_mps3", p.j_max_mps3);
  o.number("a_max_mps2", p.a_max_mps2);
  o.number("v_cap_mps", p.v_cap_mps);
  o.number("gamma", p.gamma);
  o.integer("threads", p.threads);
  if (o.has("horizon_s") && o.has("horizon_steps"))
    o.fail("horizon_s", "give either horizon_s or horizon_steps, not both");
  if (o.has("horizon_s")) {
    double h = 0;
    o.number("horizon_s", h);
    if (!(h > 0)) o.fail("horizon_s", "must be > 0, got " + fmt(h));
    if (!(p.dt_s > 0)) o.fail("dt_s", "must be > 0, got " + fmt(p.dt_s));
    const double steps = h / p.dt_s;
    const double r = std::round(steps);
    if (std::abs(steps - r) > 1e-9 * std::max(1.0, r))
      o.fail("horizon_s", "must be a whole number of time steps dt_s = " + fmt(p.dt_s) +
                              ", got " + fmt(h));
    if (r > dmdp::kMaxHorizonSteps) o.fail("horizon_s", "too many steps: " + fmt(r));
    p.horizon_steps = static_cast<int>(r);
  } else {
    o.integer("horizon_steps", p.horizon_steps);
  }
  if (const json* t = o.get("thinning", false)) {
    const std::string tp = o.at("thinning");
    if (t->is_string()) {
      if (t->get<std::string>() != "exact")
        throw ScenarioError(file, tp, "must be \"exact\", {\"factor\": n} or {\"cell_m\": x}");
      p.thinning = {1, 0.0};
    } else {
      Obj th(*t, tp, file);
      if (th.has("factor") == th.has("cell_m"))
        th.fail("", "give exactly one of \"factor\" (position quanta per cell, 1 = exact) or "
                    "\"cell_m\" (cell size [m])");
      p.thinning = {1, 0.0};
      if (th.has("factor")) {
        th.integer("factor", p.thinning.factor);
        if (p.thinning.factor < 1)
          th.fail("factor", "must be >= 1, got " + std::to_string(p.thinning.factor));
      } else {
        th.number("cell_m", p.thinning.cell_m);
        if (!(p.thinning.cell_m > 0)) th.fail("cell_m", "must be > 0, got " + fmt(p.thinning.cell_m));
      }
      th.finish();
    }
  }
  if (o.has("memory_budget_mib")) {
    double mib = 0;
    o.number("memory_budget_mib", mib);
    if (!(mib > 0) || mib > 1e9) o.fail("memory_budget_mib", "must be in (0, 1e9], got " + fmt(mib));
    p.memory_budget_bytes = static_cast<std::size_t>(mib * 1048576.0);
  }
  if (o.has("origin")) {
    std::string s;
    o.string("origin", s);
    if (s == "anchored") p.origin = dmdp::Origin::kAnchored;
    else if (s == "global") p.origin = dmdp::Origin::kGlobal;
    else o.fail("origin", "must be \"anchored\" or \"global\", got \"" + s + "\"");
  }
  o.finish();
}

}  // namespace

// ---- validation ----------------------------------------------------------------------------

void validate_scenario(const Scenario& s, const std::string& file) {
  Checker c{file};
  if (s.version < kOldestFormatVersion || s.version > kFormatVersion)
    c.fail("/version", "unsupported format version " + std::to_string(s.version) +
                           " (this program reads versions " + std::to_string(kOldestFormatVersion) +
                           " to " + std::to_string(kFormatVersion) + ")");
  const Road& r = s.road;
  c.finite("/road/merge_start_m", r.merge_start_m);
  c.finite("/road/lane_end_m", r.lane_end_m);
  if (!(r.lane_end_m > r.merge_start_m))
    c.fail("/road/lane_end_m", "must be > merge_start_m = " + fmt(r.merge_start_m) + ", got " +
                                   fmt(r.lane_end_m));
  c.finite("/road/merge_by_m", r.merge_by_m);
  if (r.merge_by_m < r.merge_start_m || r.merge_by_m > r.lane_end_m)
    c.fail("/road/merge_by_m", "must be in [merge_start_m, lane_end_m] = [" + fmt(r.merge_start_m) +
                                   ", " + fmt(r.lane_end_m) + "], got " + fmt(r.merge_by_m));
  c.positive("/road/target_lane_speed_limit_mps", r.target_lane_speed_limit_mps);

  if (s.speed_limit.points.empty()) c.fail("/speed_limit", "needs at least one point");
  for (std::size_t i = 0; i < s.speed_limit.points.size(); ++i) {
    const std::string p = "/speed_limit/" + std::to_string(i);
    const auto& pt = s.speed_limit.points[i];
    c.finite(p + "/l_m", pt.l_m);
    c.non_negative(p + "/v_mps", pt.v_mps);
    if (i > 0 && !(pt.l_m > s.speed_limit.points[i - 1].l_m))
      c.fail(p + "/l_m", "positions must be strictly increasing, got " + fmt(pt.l_m) + " after " +
                             fmt(s.speed_limit.points[i - 1].l_m));
  }

  c.finite("/ego/l_m", s.ego.l_m);
  c.non_negative("/ego/v_mps", s.ego.v_mps);
  c.finite("/ego/a_mps2", s.ego.a_mps2);
  c.positive("/ego/length_m", s.ego.length_m);
  if (s.ego.v_mps > s.planner.lattice.v_cap_mps)
    c.fail("/ego/v_mps", "must be <= planner v_cap_mps = " + fmt(s.planner.lattice.v_cap_mps) +
                             ", got " + fmt(s.ego.v_mps));
  if (std::abs(s.ego.a_mps2) > s.planner.lattice.a_max_mps2)
    c.fail("/ego/a_mps2", "|a| must be <= planner a_max_mps2 = " +
                              fmt(s.planner.lattice.a_max_mps2) + ", got " + fmt(s.ego.a_mps2));

  std::set<std::string> ids;
  for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
    const std::string p = "/vehicles/" + std::to_string(i);
    const Vehicle& v = s.vehicles[i];
    if (v.id.empty()) c.fail(p + "/id", "must not be empty");
    if (!ids.insert(v.id).second) c.fail(p + "/id", "duplicate id \"" + v.id + "\"");
    c.finite(p + "/l_m", v.l_m);
    c.non_negative(p + "/v_mps", v.v_mps);
    c.positive(p + "/length_m", v.length_m);
    // Inside the merge section the ego runs beside the target lane: a vehicle whose body overlaps
    // the ego's there is a collision at t = 0, not a situation to plan from. (Before the merge
    // section the lanes are apart and vehicles may start level with the ego.)
    if (s.ego.l_m >= r.merge_start_m && v.l_m > s.ego.l_m - s.ego.length_m &&
        v.l_m - v.length_m < s.ego.l_m)
      c.fail(p + "/l_m", "overlaps the ego at the start inside the merge section (vehicle [" +
                             fmt(v.l_m - v.length_m) + ", " + fmt(v.l_m) + "] m, ego [" +
                             fmt(s.ego.l_m - s.ego.length_m) + ", " + fmt(s.ego.l_m) + "] m)");
    const std::string z = p + "/zones";
    if (v.zones.kind == ZoneKind::kOffsets) {
      const auto& o = v.zones.offsets;
      c.finite(z + "/cr_m", o.cr_m);
      c.finite(z + "/pr_m", o.pr_m);
      c.finite(z + "/pf_m", o.pf_m);
      c.finite(z + "/cf_m", o.cf_m);
      if (!(o.cr_m <= o.pr_m)) c.fail(z + "/pr_m", "must be >= cr_m = " + fmt(o.cr_m) + ", got " + fmt(o.pr_m));
      if (!(o.pr_m <= o.pf_m)) c.fail(z + "/pf_m", "must be >= pr_m = " + fmt(o.pr_m) + ", got " + fmt(o.pf_m));
      if (!(o.pf_m <= o.cf_m)) c.fail(z + "/cf_m", "must be >= pf_m = " + fmt(o.pf_m) + ", got " + fmt(o.cf_m));
    } else {
      c.non_negative(z + "/prohibited/standstill_m", v.zones.prohibited.standstill_m);
      c.non_negative(z + "/prohibited/time_gap_s", v.zones.prohibited.time_gap_s);
      c.non_negative(z + "/caution/standstill_m", v.zones.caution.standstill_m);
      c.non_negative(z + "/caution/time_gap_s", v.zones.caution.time_gap_s);
    }
    const std::string b = p + "/behaviour";
    if (v.behaviour.kind == BehaviourKind::kConstantSpeed && !v.behaviour.changes.empty())
      c.fail(b + "/changes", "a constant-speed behaviour has no changes");
    for (std::size_t k = 0; k < v.behaviour.changes.size(); ++k) {
      const std::string q = b + "/changes/" + std::to_string(k);
      const SpeedChange& ch = v.behaviour.changes[k];
      c.non_negative(q + "/t_s", ch.t_s);
      c.non_negative(q + "/v_mps", ch.v_mps);
      c.positive(q + "/a_mps2", ch.a_mps2);
      if (k > 0 && !(ch.t_s > v.behaviour.changes[k - 1].t_s))
        c.fail(q + "/t_s", "change times must be strictly increasing, got " + fmt(ch.t_s) +
                               " after " + fmt(v.behaviour.changes[k - 1].t_s));
    }
  }

  const dmdp::Status st = dmdp::validate(s.planner.lattice);
  if (!st.ok()) {
    const std::string f = lattice_field(st.code);
    c.fail("/planner/lattice" + (f.empty() ? std::string() : "/" + f), st.message);
  }
  c.positive("/planner/control_period_s", s.planner.control_period_s);
  c.non_negative("/planner/prediction/accel_mps2", s.planner.prediction.accel_mps2);
  c.non_negative("/planner/prediction/decel_mps2", s.planner.prediction.decel_mps2);

  const IdmParams& m = s.idm;
  c.non_negative("/idm/time_gap_s", m.time_gap_s);
  c.positive("/idm/max_accel_mps2", m.max_accel_mps2);
  c.positive("/idm/comfort_decel_mps2", m.comfort_decel_mps2);
  c.positive("/idm/delta", m.delta);
  c.non_negative("/idm/min_gap_m", m.min_gap_m);
  c.positive("/idm/max_decel_mps2", m.max_decel_mps2);

  const RssParams& rss = s.merge_rule.rss;
  c.non_negative("/merge_rule/rss/response_time_s", rss.response_time_s);
  c.non_negative("/merge_rule/rss/accel_during_response_mps2", rss.accel_during_response_mps2);
  c.positive("/merge_rule/rss/min_brake_rear_mps2", rss.min_brake_rear_mps2);
  c.positive("/merge_rule/rss/max_brake_front_mps2", rss.max_brake_front_mps2);
  if (rss.max_brake_front_mps2 < rss.min_brake_rear_mps2)
    c.fail("/merge_rule/rss/max_brake_front_mps2",
           "must be >= min_brake_rear_mps2 = " + fmt(rss.min_brake_rear_mps2) + ", got " +
               fmt(rss.max_brake_front_mps2));

  c.positive("/sim/duration_s", s.sim.duration_s);
  c.non_negative("/sim/after_merge_s", s.sim.after_merge_s);
  c.non_negative("/sim/standstill_stop_s", s.sim.standstill_stop_s);
  validate_traffic(s.traffic, "/traffic", file);
  if (s.sim.duration_s / s.planner.control_period_s > 1e7)
    c.fail("/sim/duration_s", "more than 1e7 control periods");
}

Scenario scenario_from_json(const json& j, const std::string& file) {
  Scenario s;
  Obj top(j, "", file);
  top.integer("version", s.version, true);
  if (s.version < kOldestFormatVersion || s.version > kFormatVersion)
    top.fail("version", "unsupported format version " + std::to_string(s.version) +
                            " (this program reads versions " + std::to_string(kOldestFormatVersion) +
                            " to " + std::to_string(kFormatVersion) + ")");
  top.string("name", s.name);
  top.string("description", s.description, true);
  {
    Obj o(*top.get("road", true), "/road", file);
    o.number("merge_start_m", s.road.merge_start_m, true);
    o.number("lane_end_m", s.road.lane_end_m, true);
    s.road.merge_by_m = s.road.lane_end_m;
    o.number("merge_by_m", s.road.merge_by_m);
    o.number("target_lane_speed_limit_mps", s.road.target_lane_speed_limit_mps, true);
    o.finish();
  }
  {
    const json* sl = top.get("speed_limit", true);
    if (!sl->is_array()) top.fail("speed_limit", std::string("must be an array of {l_m, v_mps}, got ") + type_name(*sl));
    s.speed_limit.points.clear();
    for (std::size_t i = 0; i < sl->size(); ++i) {
      Obj o((*sl)[i], "/speed_limit/" + std::to_string(i), file);
      dmdp::SpeedLimitPoint p;
      o.number("l_m", p.l_m, true);
      o.number("v_mps", p.v_mps, true);
      o.finish();
      s.speed_limit.points.push_back(p);
    }
  }
  {
    Obj o(*top.get("ego", true), "/ego", file);
    o.number("l_m", s.ego.l_m, true);
    o.number("v_mps", s.ego.v_mps, true);
    o.number("a_mps2", s.ego.a_mps2);
    o.number("length_m", s.ego.length_m);
    o.finish();
  }
  if (const json* vs = top.get("vehicles", false)) {
    if (!vs->is_array()) top.fail("vehicles", std::string("must be an array, got ") + type_name(*vs));
    for (std::size_t i = 0; i < vs->size(); ++i) {
      const std::string p = "/vehicles/" + std::to_string(i);
      Obj o((*vs)[i], p, file);
      Vehicle v;
      o.string("id", v.id, true);
      o.string("label", v.label);
      o.number("l_m", v.l_m, true);
      o.number("v_mps", v.v_mps, true);
      o.number("length_m", v.length_m);
      if (const json* z = o.get("zones", false)) parse_zones(*z, p + "/zones", file, v.zones);
      if (const json* b = o.get("behaviour", false)) parse_behaviour(*b, p + "/behaviour", file, v.behaviour);
      o.finish();
      s.vehicles.push_back(std::move(v));
    }
  }
  if (const json* pl = top.get("planner", false)) {
    Obj o(*pl, "/planner", file);
    if (const json* l = o.get("lattice", false)) parse_lattice(*l, "/planner/lattice", file, s.planner.lattice);
    o.number("control_period_s", s.planner.control_period_s);
    std::string model = s.planner.model == PlannerModel::kPaper ? "paper" : "safe";
    o.string("model", model);
    if (model == "paper") s.planner.model = PlannerModel::kPaper;
    else if (model == "safe") s.planner.model = PlannerModel::kSafe;
    else o.fail("model", "must be \"safe\" or \"paper\", got \"" + model + "\"");
    if (const json* pr = o.get("prediction", false)) parse_prediction(*pr, file, s.planner.prediction);
    o.finish();
  }
  if (const json* idm = top.get("idm", false)) {
    Obj o(*idm, "/idm", file);
    o.number("time_gap_s", s.idm.time_gap_s);
    o.number("max_accel_mps2", s.idm.max_accel_mps2);
    o.number("comfort_decel_mps2", s.idm.comfort_decel_mps2);
    o.number("delta", s.idm.delta);
    o.number("min_gap_m", s.idm.min_gap_m);
    o.number("max_decel_mps2", s.idm.max_decel_mps2);
    o.finish();
  }
  if (const json* mr = top.get("merge_rule", false)) {
    Obj o(*mr, "/merge_rule", file);
    if (const json* rss = o.get("rss", false)) {
      Obj r(*rss, "/merge_rule/rss", file);
      RssParams& p = s.merge_rule.rss;
      r.number("response_time_s", p.response_time_s);
      r.number("accel_during_response_mps2", p.accel_during_response_mps2);
      r.number("min_brake_rear_mps2", p.min_brake_rear_mps2);
      r.number("max_brake_front_mps2", p.max_brake_front_mps2);
      r.finish();
    }
    o.finish();
  }
  if (const json* sim = top.get("sim", false)) {
    Obj o(*sim, "/sim", file);
    o.number("duration_s", s.sim.duration_s);
    o.number("after_merge_s", s.sim.after_merge_s);
    o.number("standstill_stop_s", s.sim.standstill_stop_s);
    o.finish();
  }
  // Read whatever the version, so that `--set traffic.engine=sumo` works on version 1 files.
  if (const json* t = top.get("traffic", false)) s.traffic = traffic_from_json(*t, "/traffic", file);
  top.finish();
  validate_scenario(s, file);
  return s;
}

json scenario_to_json(const Scenario& s) {
  json j;
  j["version"] = kFormatVersion;  // a version 1 scenario is saved as version 2
  j["name"] = s.name;
  j["description"] = s.description;
  j["road"] = {{"merge_start_m", s.road.merge_start_m},
               {"merge_by_m", s.road.merge_by_m},
               {"lane_end_m", s.road.lane_end_m},
               {"target_lane_speed_limit_mps", s.road.target_lane_speed_limit_mps}};
  j["speed_limit"] = json::array();
  for (const auto& p : s.speed_limit.points) j["speed_limit"].push_back({{"l_m", p.l_m}, {"v_mps", p.v_mps}});
  j["ego"] = {{"l_m", s.ego.l_m}, {"v_mps", s.ego.v_mps}, {"a_mps2", s.ego.a_mps2},
              {"length_m", s.ego.length_m}};
  j["vehicles"] = json::array();
  for (const Vehicle& v : s.vehicles) {
    json jv = {{"id", v.id}, {"label", v.label}, {"l_m", v.l_m}, {"v_mps", v.v_mps},
               {"length_m", v.length_m}};
    if (v.zones.kind == ZoneKind::kOffsets) {
      jv["zones"] = {{"type", "offsets"}, {"cr_m", v.zones.offsets.cr_m}, {"pr_m", v.zones.offsets.pr_m},
                     {"pf_m", v.zones.offsets.pf_m}, {"cf_m", v.zones.offsets.cf_m}};
    } else {
      jv["zones"] = {{"type", "headway"},
                     {"prohibited", {{"standstill_m", v.zones.prohibited.standstill_m},
                                     {"time_gap_s", v.zones.prohibited.time_gap_s}}},
                     {"caution", {{"standstill_m", v.zones.caution.standstill_m},
                                  {"time_gap_s", v.zones.caution.time_gap_s}}}};
    }
    if (v.behaviour.kind == BehaviourKind::kConstantSpeed) {
      jv["behaviour"] = {{"type", "constant"}};
    } else {
      json ch = json::array();
      for (const auto& c : v.behaviour.changes)
        ch.push_back({{"t_s", c.t_s}, {"v_mps", c.v_mps}, {"a_mps2", c.a_mps2}});
      jv["behaviour"] = {{"type", "scripted"}, {"changes", ch}};
    }
    j["vehicles"].push_back(jv);
  }
  const dmdp::LatticeParams& p = s.planner.lattice;
  json lat = {{"dt_s", p.dt_s},         {"dj_mps3", p.dj_mps3},       {"j_max_mps3", p.j_max_mps3},
              {"a_max_mps2", p.a_max_mps2}, {"v_cap_mps", p.v_cap_mps}, {"horizon_steps", p.horizon_steps},
              {"gamma", p.gamma},       {"threads", p.threads},
              {"memory_budget_mib", static_cast<double>(p.memory_budget_bytes) / 1048576.0},
              {"origin", p.origin == dmdp::Origin::kAnchored ? "anchored" : "global"}};
  if (p.thinning.cell_m > 0) lat["thinning"] = {{"cell_m", p.thinning.cell_m}};
  else lat["thinning"] = {{"factor", p.thinning.factor}};
  const PredictionSettings& pr = s.planner.prediction;
  json prediction = {{"type", pr.kind == PredictionKind::kBoundedAcceleration ? "bounded" : "constant"}};
  if (pr.kind == PredictionKind::kBoundedAcceleration) {
    prediction["accel_mps2"] = pr.accel_mps2;
    prediction["decel_mps2"] = pr.decel_mps2;
  }
  j["planner"] = {{"lattice", lat},
                  {"control_period_s", s.planner.control_period_s},
                  {"model", s.planner.model == PlannerModel::kPaper ? "paper" : "safe"},
                  {"prediction", prediction}};
  j["idm"] = {{"time_gap_s", s.idm.time_gap_s},       {"max_accel_mps2", s.idm.max_accel_mps2},
              {"comfort_decel_mps2", s.idm.comfort_decel_mps2}, {"delta", s.idm.delta},
              {"min_gap_m", s.idm.min_gap_m},         {"max_decel_mps2", s.idm.max_decel_mps2}};
  const RssParams& rss = s.merge_rule.rss;
  j["merge_rule"] = {{"rss", {{"response_time_s", rss.response_time_s},
                              {"accel_during_response_mps2", rss.accel_during_response_mps2},
                              {"min_brake_rear_mps2", rss.min_brake_rear_mps2},
                              {"max_brake_front_mps2", rss.max_brake_front_mps2}}}};
  j["sim"] = {{"duration_s", s.sim.duration_s}, {"after_merge_s", s.sim.after_merge_s},
              {"standstill_stop_s", s.sim.standstill_stop_s}};
  j["traffic"] = traffic_to_json(s.traffic);
  return j;
}

namespace {

/// Non-printable and non-ASCII bytes as \xNN, so that an error message quoting a hostile file
/// (nlohmann's "last read: '...'") is plain ASCII for terminals and the GUI.
std::string printable(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    if (u >= 0x20 && u < 0x7f) {
      out += ch;
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    }
  }
  return out;
}

}  // namespace

nlohmann::json load_scenario_json(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const std::string file = path.string();
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw ScenarioError(file, "", "cannot open the file for reading");
  if (!fs::is_regular_file(st)) throw ScenarioError(file, "", "not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw ScenarioError(file, "", "cannot read the file size: " + ec.message());
  if (size > kMaxScenarioFileBytes)
    throw ScenarioError(file, "", "file too large: " + std::to_string(size) + " bytes (limit " +
                                      std::to_string(kMaxScenarioFileBytes) + " bytes)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(file, "", "cannot open the file for reading");
  std::string text;
  text.resize(static_cast<std::size_t>(size));
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  // The file may have grown since file_size: refuse rather than read without bound.
  if (in.peek() != std::char_traits<char>::eof())
    throw ScenarioError(file, "", "file changed while it was read");
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number that overflows a double ("1e400").
    throw ScenarioError(file, "", "not valid JSON: " + printable(e.what()));
  }
}

Scenario load_scenario(const std::filesystem::path& path) {
  return scenario_from_json(load_scenario_json(path), path.string());
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const std::string base = path.filename().string();
  if (base.empty() || base == "." || base == "..")
    throw std::runtime_error(path.string() + ": not a file name");
  auto sys_error = [&](const std::string& what) {
    return std::runtime_error(path.string() + ": " + what + ": " + std::strerror(errno));
  };
  // A new, exclusive temporary file next to the target (same file system, so rename is atomic).
  std::random_device rd;
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
    tmp = (dir / ("." + base + ".tmp" + std::to_string(rd()))).string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) throw sys_error("cannot create a temporary file in " + dir.string());
  auto abandon = [&](const std::string& what) {
    const auto err = sys_error(what);
    ::close(fd);
    ::unlink(tmp.c_str());
    return err;
  };
  std::size_t off = 0;
  while (off < text.size()) {
    const ssize_t w = ::write(fd, text.data() + off, text.size() - off);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw abandon("write failed");
    }
    off += static_cast<std::size_t>(w);
  }
  // The data must be on disk before the rename makes it the target (else a power cut can leave
  // an empty file under the target's name).
  if (::fsync(fd) != 0) throw abandon("fsync failed");
  if (::close(fd) != 0) {
    const auto err = sys_error("close failed");
    ::unlink(tmp.c_str());
    throw err;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const auto err = sys_error("cannot rename the temporary file " + tmp);
    ::unlink(tmp.c_str());
    throw err;
  }
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void save_scenario(const Scenario& s, const std::filesystem::path& path) {
  write_file_atomically(path, scenario_to_json(s).dump(2) + "\n");
}

bool operator==(const Scenario& a, const Scenario& b) {
  return scenario_to_json(a) == scenario_to_json(b);
}

}  // namespace merge::scenario
