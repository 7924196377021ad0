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
#include <initializer_list>
#include <random>
#include <set>
#include <sstream>
#include <system_error>

namespace merge::scenario {

using nlohmann::json;

ScenarioError::ScenarioError(std::string file, std::string pointer, std::string reason,
                             std::optional<SpeedBound> bound)
    : std::runtime_error(file + ": " + (pointer.empty() ? std::string("/") : pointer) + ": " +
                         reason),
      file_(std::move(file)),
      pointer_(std::move(pointer)),
      reason_(std::move(reason)),
      bound_(std::move(bound)) {}

namespace {

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}

const char* type_name(const json& j) { return j.type_name(); }

/// The reason given for a string that is neither of two choices.
std::string not_one_of(const char* a, const char* b, const std::string& got) {
  return std::string("must be \"") + a + "\" or \"" + b + "\", got \"" + got + "\"";
}

bool supported_version(int version) {
  return version >= kOldestFormatVersion && version <= kFormatVersion;
}

std::string unsupported_version(int version) {
  return "unsupported format version " + std::to_string(version) + " (this program reads versions " +
         std::to_string(kOldestFormatVersion) + " to " + std::to_string(kFormatVersion) + ")";
}

/// A number field of a JSON object and where to store it (Obj::numbers).
struct NumberField {
  const char* key;
  double* out;
  bool required = false;
};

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

  /// The array at `key` (nullptr if it is absent and not required); anything else is refused as
  /// not being `what`.
  const json* array(const std::string& key, bool required, const char* what = "an array") {
    const json* v = get(key, required);
    if (v && !v->is_array()) fail(key, std::string("must be ") + what + ", got " + type_name(*v));
    return v;
  }

  void number(const std::string& key, double& out, bool required = false) {
    const json* v = get(key, required);
    if (!v) return;
    if (!v->is_number()) fail(key, std::string("must be a number, got ") + type_name(*v));
    const double x = v->get<double>();
    if (!std::isfinite(x)) fail(key, "must be finite");
    out = x;
  }
  /// number() of each field, in order.
  void numbers(std::initializer_list<NumberField> fields) {
    for (const NumberField& f : fields) number(f.key, *f.out, f.required);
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

/// What a number field must be; every rule also asks for a finite number.
enum class Rule { kFinite, kPositive, kNonNegative };

/// One row of a table of field checks (Checker::fields).
struct FieldRule {
  const char* field;  // its pointer below the table's prefix
  Rule rule;
  double value;
};

struct Checker {
  const std::string& file;
  [[noreturn]] void fail(const std::string& ptr, const std::string& reason) const {
    throw ScenarioError(file, ptr, reason);
  }
  void check(const std::string& p, Rule rule, double x) const {
    if (!std::isfinite(x)) fail(p, "must be finite, got " + fmt(x));
    if (rule == Rule::kPositive && !(x > 0)) fail(p, "must be > 0, got " + fmt(x));
    if (rule == Rule::kNonNegative && !(x >= 0)) fail(p, "must be >= 0, got " + fmt(x));
  }
  /// The rows in order, each at prefix/field: the first one broken throws.
  void fields(const std::string& prefix, std::initializer_list<FieldRule> rows) const {
    for (const FieldRule& f : rows) check(prefix + "/" + f.field, f.rule, f.value);
  }
  /// The field at p, x, must be >= the field `lo_name`, lo.
  void at_least(const std::string& p, const char* lo_name, double lo, double x) const {
    if (!(lo <= x)) fail(p, std::string("must be >= ") + lo_name + " = " + fmt(lo) + ", got " + fmt(x));
  }
  /// The field at p, x, must be above the one before it, prev (`what`: "positions", ...).
  void increasing(const std::string& p, const char* what, double prev, double x) const {
    if (!(x > prev))
      fail(p, std::string(what) + " must be strictly increasing, got " + fmt(x) + " after " + fmt(prev));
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

void check_road(const Checker& c, const Road& r) {
  c.fields("/road", {{"merge_start_m", Rule::kFinite, r.merge_start_m},
                     {"lane_end_m", Rule::kFinite, r.lane_end_m}});
  if (!(r.lane_end_m > r.merge_start_m))
    c.fail("/road/lane_end_m", "must be > merge_start_m = " + fmt(r.merge_start_m) + ", got " +
                                   fmt(r.lane_end_m));
  c.check("/road/merge_by_m", Rule::kFinite, r.merge_by_m);
  if (r.merge_by_m < r.merge_start_m || r.merge_by_m > r.lane_end_m)
    c.fail("/road/merge_by_m", "must be in [merge_start_m, lane_end_m] = [" + fmt(r.merge_start_m) +
                                   ", " + fmt(r.lane_end_m) + "], got " + fmt(r.merge_by_m));
  c.check("/road/target_lane_speed_limit_mps", Rule::kPositive, r.target_lane_speed_limit_mps);
}

void check_speed_limit(const Checker& c, const dmdp::SpeedLimit& limit) {
  if (limit.points.empty()) c.fail("/speed_limit", "needs at least one point");
  for (std::size_t i = 0; i < limit.points.size(); ++i) {
    const std::string p = "/speed_limit/" + std::to_string(i);
    const dmdp::SpeedLimitPoint& pt = limit.points[i];
    c.fields(p, {{"l_m", Rule::kFinite, pt.l_m}, {"v_mps", Rule::kNonNegative, pt.v_mps}});
    if (i > 0) c.increasing(p + "/l_m", "positions", limit.points[i - 1].l_m, pt.l_m);
  }
}

void check_ego(const Checker& c, const Ego& ego, const dmdp::LatticeParams& lattice) {
  c.fields("/ego", {{"l_m", Rule::kFinite, ego.l_m},
                    {"v_mps", Rule::kNonNegative, ego.v_mps},
                    {"a_mps2", Rule::kFinite, ego.a_mps2},
                    {"length_m", Rule::kPositive, ego.length_m}});
  if (ego.v_mps > lattice.v_cap_mps)
    throw ScenarioError(c.file, "/ego/v_mps",
                        "must be <= planner v_cap_mps = " + fmt(lattice.v_cap_mps) + " m/s (" +
                            fmt(lattice.v_cap_mps * 3.6) + " km/h), got " + fmt(ego.v_mps) +
                            " m/s (" + fmt(ego.v_mps * 3.6) + " km/h)",
                        SpeedBound{"/planner/lattice/v_cap_mps", lattice.v_cap_mps, ego.v_mps, ""});
  if (std::abs(ego.a_mps2) > lattice.a_max_mps2)
    c.fail("/ego/a_mps2", "|a| must be <= planner a_max_mps2 = " + fmt(lattice.a_max_mps2) +
                              ", got " + fmt(ego.a_mps2));
}

// A start above the ramp's limit is a prohibited initial state (docs/model.md, 2.4): no plan
// exists, and the closed loop could only fall back step after step. Such a scenario is outside
// the model and refused here, with the limit it breaks.
void check_start_within_limit(const Checker& c, const Ego& ego, const dmdp::SpeedLimit& limit) {
  const double v_max = limit.at(ego.l_m);
  if (ego.v_mps > v_max * (1 + 1e-12)) {
    const std::string name = "the speed limit at the ego's position, v_max(" + fmt(ego.l_m) + " m)";
    throw ScenarioError(c.file, "/ego/v_mps",
                        "must be <= " + name + " = " + fmt(v_max) + " m/s (" + fmt(v_max * 3.6) +
                            " km/h), got " + fmt(ego.v_mps) + " m/s (" + fmt(ego.v_mps * 3.6) +
                            " km/h; a start above the limit is a prohibited state)",
                        SpeedBound{"/speed_limit", v_max, ego.v_mps, name});
  }
}

// Inside the merge section the ego runs beside the target lane: a vehicle whose body overlaps the
// ego's there is a collision at t = 0, not a situation to plan from. (Before the merge section
// the lanes are apart and vehicles may start level with the ego.)
void check_start_apart(const Checker& c, const std::string& p, const Vehicle& v, const Ego& ego,
                       const Road& r) {
  if (ego.l_m >= r.merge_start_m && v.l_m > ego.l_m - ego.length_m && v.l_m - v.length_m < ego.l_m)
    c.fail(p + "/l_m", "overlaps the ego at the start inside the merge section (vehicle [" +
                           fmt(v.l_m - v.length_m) + ", " + fmt(v.l_m) + "] m, ego [" +
                           fmt(ego.l_m - ego.length_m) + ", " + fmt(ego.l_m) + "] m)");
}

void check_zones(const Checker& c, const std::string& z, const ZoneSpec& zones) {
  if (zones.kind == ZoneKind::kOffsets) {
    const dmdp::ZoneOffsets& o = zones.offsets;
    c.fields(z, {{"cr_m", Rule::kFinite, o.cr_m},
                 {"pr_m", Rule::kFinite, o.pr_m},
                 {"pf_m", Rule::kFinite, o.pf_m},
                 {"cf_m", Rule::kFinite, o.cf_m}});
    c.at_least(z + "/pr_m", "cr_m", o.cr_m, o.pr_m);
    c.at_least(z + "/pf_m", "pr_m", o.pr_m, o.pf_m);
    c.at_least(z + "/cf_m", "pf_m", o.pf_m, o.cf_m);
  } else {
    c.fields(z, {{"prohibited/standstill_m", Rule::kNonNegative, zones.prohibited.standstill_m},
                 {"prohibited/time_gap_s", Rule::kNonNegative, zones.prohibited.time_gap_s},
                 {"caution/standstill_m", Rule::kNonNegative, zones.caution.standstill_m},
                 {"caution/time_gap_s", Rule::kNonNegative, zones.caution.time_gap_s}});
  }
}

void check_behaviour(const Checker& c, const std::string& b, const Behaviour& behaviour) {
  if (behaviour.kind == BehaviourKind::kConstantSpeed && !behaviour.changes.empty())
    c.fail(b + "/changes", "a constant-speed behaviour has no changes");
  for (std::size_t k = 0; k < behaviour.changes.size(); ++k) {
    const std::string q = b + "/changes/" + std::to_string(k);
    const SpeedChange& ch = behaviour.changes[k];
    c.fields(q, {{"t_s", Rule::kNonNegative, ch.t_s},
                 {"v_mps", Rule::kNonNegative, ch.v_mps},
                 {"a_mps2", Rule::kPositive, ch.a_mps2}});
    if (k > 0) c.increasing(q + "/t_s", "change times", behaviour.changes[k - 1].t_s, ch.t_s);
  }
}

void check_vehicles(const Checker& c, const Scenario& s) {
  std::set<std::string> ids;
  for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
    const std::string p = "/vehicles/" + std::to_string(i);
    const Vehicle& v = s.vehicles[i];
    if (v.id.empty()) c.fail(p + "/id", "must not be empty");
    if (!ids.insert(v.id).second) c.fail(p + "/id", "duplicate id \"" + v.id + "\"");
    c.fields(p, {{"l_m", Rule::kFinite, v.l_m},
                 {"v_mps", Rule::kNonNegative, v.v_mps},
                 {"length_m", Rule::kPositive, v.length_m}});
    check_start_apart(c, p, v, s.ego, s.road);
    check_zones(c, p + "/zones", v.zones);
    check_behaviour(c, p + "/behaviour", v.behaviour);
  }
}

void check_planner(const Checker& c, const PlannerSettings& planner) {
  const dmdp::Status st = dmdp::validate(planner.lattice);
  if (!st.ok()) {
    const std::string f = lattice_field(st.code);
    c.fail("/planner/lattice" + (f.empty() ? std::string() : "/" + f), st.message);
  }
  c.fields("/planner", {{"control_period_s", Rule::kPositive, planner.control_period_s},
                        {"prediction/accel_mps2", Rule::kNonNegative, planner.prediction.accel_mps2},
                        {"prediction/decel_mps2", Rule::kNonNegative, planner.prediction.decel_mps2}});
}

void check_idm(const Checker& c, const IdmParams& m) {
  c.fields("/idm", {{"time_gap_s", Rule::kNonNegative, m.time_gap_s},
                    {"max_accel_mps2", Rule::kPositive, m.max_accel_mps2},
                    {"comfort_decel_mps2", Rule::kPositive, m.comfort_decel_mps2},
                    {"delta", Rule::kPositive, m.delta},
                    {"min_gap_m", Rule::kNonNegative, m.min_gap_m},
                    {"max_decel_mps2", Rule::kPositive, m.max_decel_mps2}});
}

void check_rss(const Checker& c, const RssParams& rss) {
  c.fields("/merge_rule/rss",
           {{"response_time_s", Rule::kNonNegative, rss.response_time_s},
            {"accel_during_response_mps2", Rule::kNonNegative, rss.accel_during_response_mps2},
            {"min_brake_rear_mps2", Rule::kPositive, rss.min_brake_rear_mps2},
            {"max_brake_front_mps2", Rule::kPositive, rss.max_brake_front_mps2}});
  c.at_least("/merge_rule/rss/max_brake_front_mps2", "min_brake_rear_mps2", rss.min_brake_rear_mps2,
             rss.max_brake_front_mps2);
}

void check_sim(const Checker& c, const Scenario& s) {
  c.fields("/sim", {{"duration_s", Rule::kPositive, s.sim.duration_s},
                    {"after_merge_s", Rule::kNonNegative, s.sim.after_merge_s},
                    {"standstill_stop_s", Rule::kNonNegative, s.sim.standstill_stop_s}});
  validate_traffic(s.traffic, "/traffic", c.file);
  if (s.sim.duration_s / s.planner.control_period_s > 1e7)
    c.fail("/sim/duration_s", "more than 1e7 control periods");
}

// ---- parsing -------------------------------------------------------------------------------

/// Reads an object made of number fields only.
void parse_numbers(const json& j, const std::string& ptr, const std::string& file,
                   std::initializer_list<NumberField> fields) {
  Obj o(j, ptr, file);
  o.numbers(fields);
  o.finish();
}

void parse_headway(const json& j, const std::string& ptr, const std::string& file, Headway& h) {
  parse_numbers(j, ptr, file, {{"standstill_m", &h.standstill_m, true}, {"time_gap_s", &h.time_gap_s, true}});
}

void parse_zones(const json& j, const std::string& ptr, const std::string& file, ZoneSpec& z) {
  Obj o(j, ptr, file);
  std::string type;
  o.string("type", type, true);
  if (type == "offsets") {
    z.kind = ZoneKind::kOffsets;
    o.numbers({{"cr_m", &z.offsets.cr_m, true},
               {"pr_m", &z.offsets.pr_m, true},
               {"pf_m", &z.offsets.pf_m, true},
               {"cf_m", &z.offsets.cf_m, true}});
  } else if (type == "headway") {
    z.kind = ZoneKind::kHeadway;
    parse_headway(*o.get("prohibited", true), o.at("prohibited"), file, z.prohibited);
    parse_headway(*o.get("caution", true), o.at("caution"), file, z.caution);
  } else {
    o.fail("type", not_one_of("offsets", "headway", type));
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
    o.numbers({{"accel_mps2", &p.accel_mps2}, {"decel_mps2", &p.decel_mps2}});
  } else {
    o.fail("type", not_one_of("constant", "bounded", type));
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
    const json* ch = o.array("changes", true);
    for (std::size_t i = 0; i < ch->size(); ++i) {
      SpeedChange s;
      parse_numbers((*ch)[i], o.at("changes") + "/" + std::to_string(i), file,
                    {{"t_s", &s.t_s, true}, {"v_mps", &s.v_mps, true}, {"a_mps2", &s.a_mps2, true}});
      b.changes.push_back(s);
    }
  } else {
    o.fail("type", not_one_of("constant", "scripted", type));
  }
  o.finish();
}

// horizon_s: a whole number of time steps dt_s.
int horizon_steps_of(Obj& o, double dt_s) {
  double h = 0;
  o.number("horizon_s", h);
  if (!(h > 0)) o.fail("horizon_s", "must be > 0, got " + fmt(h));
  if (!(dt_s > 0)) o.fail("dt_s", "must be > 0, got " + fmt(dt_s));
  const double steps = h / dt_s;
  const double r = std::round(steps);
  if (std::abs(steps - r) > 1e-9 * std::max(1.0, r))
    o.fail("horizon_s", "must be a whole number of time steps dt_s = " + fmt(dt_s) + ", got " + fmt(h));
  if (r > dmdp::kMaxHorizonSteps) o.fail("horizon_s", "too many steps: " + fmt(r));
  return static_cast<int>(r);
}

// thinning: "exact", {"factor": n} or {"cell_m": x}.
void parse_thinning(const json& t, const std::string& ptr, const std::string& file,
                    dmdp::Thinning& thinning) {
  if (t.is_string()) {
    if (t.get<std::string>() != "exact")
      throw ScenarioError(file, ptr, "must be \"exact\", {\"factor\": n} or {\"cell_m\": x}");
    thinning = {1, 0.0};
    return;
  }
  Obj th(t, ptr, file);
  if (th.has("factor") == th.has("cell_m"))
    th.fail("", "give exactly one of \"factor\" (position quanta per cell, 1 = exact) or "
                "\"cell_m\" (cell size [m])");
  thinning = {1, 0.0};
  if (th.has("factor")) {
    th.integer("factor", thinning.factor);
    if (thinning.factor < 1) th.fail("factor", "must be >= 1, got " + std::to_string(thinning.factor));
  } else {
    th.number("cell_m", thinning.cell_m);
    if (!(thinning.cell_m > 0)) th.fail("cell_m", "must be > 0, got " + fmt(thinning.cell_m));
  }
  th.finish();
}

void parse_lattice(const json& j, const std::string& ptr, const std::string& file,
                   dmdp::LatticeParams& p) {
  Obj o(j, ptr, file);
  o.numbers({{"dt_s", &p.dt_s},
             {"dj_mps3", &p.dj_mps3},
             {"j_max_mps3", &p.j_max_mps3},
             {"a_max_mps2", &p.a_max_mps2},
             {"v_cap_mps", &p.v_cap_mps},
             {"gamma", &p.gamma}});
  o.integer("threads", p.threads);
  if (o.has("horizon_s") && o.has("horizon_steps"))
    o.fail("horizon_s", "give either horizon_s or horizon_steps, not both");
  if (o.has("horizon_s")) p.horizon_steps = horizon_steps_of(o, p.dt_s);
  else o.integer("horizon_steps", p.horizon_steps);
  if (const json* t = o.get("thinning", false)) parse_thinning(*t, o.at("thinning"), file, p.thinning);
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
    else o.fail("origin", not_one_of("anchored", "global", s));
  }
  o.finish();
}

void parse_road(const json& j, const std::string& file, Road& road) {
  Obj o(j, "/road", file);
  o.number("merge_start_m", road.merge_start_m, true);
  o.number("lane_end_m", road.lane_end_m, true);
  road.merge_by_m = road.lane_end_m;  // unless given
  o.number("merge_by_m", road.merge_by_m);
  o.number("target_lane_speed_limit_mps", road.target_lane_speed_limit_mps, true);
  o.finish();
}

void parse_speed_limit(Obj& top, const std::string& file, dmdp::SpeedLimit& limit) {
  const json* sl = top.array("speed_limit", true, "an array of {l_m, v_mps}");
  limit.points.clear();
  for (std::size_t i = 0; i < sl->size(); ++i) {
    dmdp::SpeedLimitPoint p;
    parse_numbers((*sl)[i], "/speed_limit/" + std::to_string(i), file,
                  {{"l_m", &p.l_m, true}, {"v_mps", &p.v_mps, true}});
    limit.points.push_back(p);
  }
}

Vehicle parse_vehicle(const json& j, const std::string& ptr, const std::string& file) {
  Obj o(j, ptr, file);
  Vehicle v;
  o.string("id", v.id, true);
  o.string("label", v.label);
  o.number("l_m", v.l_m, true);
  o.number("v_mps", v.v_mps, true);
  o.number("length_m", v.length_m);
  if (const json* z = o.get("zones", false)) parse_zones(*z, ptr + "/zones", file, v.zones);
  if (const json* b = o.get("behaviour", false)) parse_behaviour(*b, ptr + "/behaviour", file, v.behaviour);
  o.finish();
  return v;
}

void parse_planner(const json& j, const std::string& file, PlannerSettings& planner) {
  Obj o(j, "/planner", file);
  if (const json* l = o.get("lattice", false)) parse_lattice(*l, "/planner/lattice", file, planner.lattice);
  o.number("control_period_s", planner.control_period_s);
  std::string model = planner.model == PlannerModel::kPaper ? "paper" : "safe";
  o.string("model", model);
  if (model == "paper") planner.model = PlannerModel::kPaper;
  else if (model == "safe") planner.model = PlannerModel::kSafe;
  else o.fail("model", not_one_of("safe", "paper", model));
  if (const json* pr = o.get("prediction", false)) parse_prediction(*pr, file, planner.prediction);
  o.finish();
}

void parse_merge_rule(const json& j, const std::string& file, MergeRule& rule) {
  Obj o(j, "/merge_rule", file);
  if (const json* rss = o.get("rss", false)) {
    RssParams& p = rule.rss;
    parse_numbers(*rss, "/merge_rule/rss", file,
                  {{"response_time_s", &p.response_time_s},
                   {"accel_during_response_mps2", &p.accel_during_response_mps2},
                   {"min_brake_rear_mps2", &p.min_brake_rear_mps2},
                   {"max_brake_front_mps2", &p.max_brake_front_mps2}});
  }
  o.finish();
}

}  // namespace

// ---- validation ----------------------------------------------------------------------------

void validate_scenario(const Scenario& s, const std::string& file) {
  const Checker c{file};
  if (!supported_version(s.version)) c.fail("/version", unsupported_version(s.version));
  check_road(c, s.road);
  check_speed_limit(c, s.speed_limit);
  check_ego(c, s.ego, s.planner.lattice);
  check_start_within_limit(c, s.ego, s.speed_limit);
  check_vehicles(c, s);
  check_planner(c, s.planner);
  check_idm(c, s.idm);
  check_rss(c, s.merge_rule.rss);
  check_sim(c, s);
}

Scenario scenario_from_json(const json& j, const std::string& file) {
  Scenario s;
  Obj top(j, "", file);
  top.integer("version", s.version, true);
  if (!supported_version(s.version)) top.fail("version", unsupported_version(s.version));
  top.string("name", s.name);
  top.string("description", s.description, true);
  parse_road(*top.get("road", true), file, s.road);
  parse_speed_limit(top, file, s.speed_limit);
  parse_numbers(*top.get("ego", true), "/ego", file,
                {{"l_m", &s.ego.l_m, true}, {"v_mps", &s.ego.v_mps, true},
                 {"a_mps2", &s.ego.a_mps2}, {"length_m", &s.ego.length_m}});
  if (const json* vs = top.array("vehicles", false))
    for (std::size_t i = 0; i < vs->size(); ++i)
      s.vehicles.push_back(parse_vehicle((*vs)[i], "/vehicles/" + std::to_string(i), file));
  if (const json* pl = top.get("planner", false)) parse_planner(*pl, file, s.planner);
  if (const json* idm = top.get("idm", false))
    parse_numbers(*idm, "/idm", file,
                  {{"time_gap_s", &s.idm.time_gap_s}, {"max_accel_mps2", &s.idm.max_accel_mps2},
                   {"comfort_decel_mps2", &s.idm.comfort_decel_mps2}, {"delta", &s.idm.delta},
                   {"min_gap_m", &s.idm.min_gap_m}, {"max_decel_mps2", &s.idm.max_decel_mps2}});
  if (const json* mr = top.get("merge_rule", false)) parse_merge_rule(*mr, file, s.merge_rule);
  if (const json* sim = top.get("sim", false))
    parse_numbers(*sim, "/sim", file,
                  {{"duration_s", &s.sim.duration_s}, {"after_merge_s", &s.sim.after_merge_s},
                   {"standstill_stop_s", &s.sim.standstill_stop_s}});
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
