// The table of the scenario's JSON pointers and the labels of their widgets.
#include "field_labels.hpp"

#include <cstdio>
#include <cstdlib>
#include <vector>

#include <nlohmann/json.hpp>

#include "merge/scenario/scenario_io.hpp"

namespace merge::gui {

namespace {

struct FieldRow {
  const char* pattern;  // a pointer, '#' standing for any index
  const char* label;    // the widget's label as drawn; '#' the index, '@' the index + 1
  const char* tab;
};

// Every widget of the editor that edits a field of the format.
constexpr FieldRow kFields[] = {
    {"/name", "Name", "Scenario"},
    {"/description", "Description", "Scenario"},
    {"/road/merge_start_m", "Merge start [m]", "Scenario"},
    {"/road/merge_by_m", "Merge-by [m]", "Scenario"},
    {"/road/lane_end_m", "Lane end [m]", "Scenario"},
    {"/road/target_lane_speed_limit_mps", "Target-lane limit", "Scenario"},
    {"/ego/l_m", "Ego position [m]", "Scenario"},
    {"/ego/v_mps", "Ego speed", "Scenario"},
    {"/ego/a_mps2", "Ego accel. [m/s\xc2\xb2]", "Scenario"},
    {"/ego/length_m", "Ego length [m]", "Scenario"},
    {"/vehicles/#/id", "Vehicle ID", "Scenario"},
    {"/vehicles/#/label", "Vehicle label", "Scenario"},
    {"/vehicles/#/l_m", "Position [m]", "Scenario"},
    {"/vehicles/#/v_mps", "Speed", "Scenario"},
    {"/vehicles/#/length_m", "Length [m]", "Scenario"},
    {"/vehicles/#/zones/cr_m", "Caution rear [m]", "Scenario"},
    {"/vehicles/#/zones/pr_m", "Prohibited rear [m]", "Scenario"},
    {"/vehicles/#/zones/pf_m", "Prohibited front [m]", "Scenario"},
    {"/vehicles/#/zones/cf_m", "Caution front [m]", "Scenario"},
    {"/vehicles/#/zones/prohibited/standstill_m", "Prohib. gap [m]", "Scenario"},
    {"/vehicles/#/zones/prohibited/time_gap_s", "Prohib. time gap [s]", "Scenario"},
    {"/vehicles/#/zones/caution/standstill_m", "Caution gap [m]", "Scenario"},
    {"/vehicles/#/zones/caution/time_gap_s", "Caution time gap [s]", "Scenario"},
    {"/vehicles/#/behaviour/changes/#/t_s", "from t [s]", "Scenario"},
    {"/vehicles/#/behaviour/changes/#/v_mps", "to speed", "Scenario"},
    {"/vehicles/#/behaviour/changes/#/a_mps2", "with |a| [m/s\xc2\xb2]", "Scenario"},
    {"/sim/duration_s", "Duration [s]", "Scenario"},
    {"/sim/after_merge_s", "After merge [s]", "Scenario"},
    {"/sim/standstill_stop_s", "Standstill stop [s]", "Scenario"},
    {"/speed_limit/#/l_m", "point # l", "Speed limit"},
    {"/speed_limit/#/v_mps", "point # v", "Speed limit"},
    {"/planner/lattice/dt_s", "Time step dt [s]", "Planner"},
    {"/planner/lattice/dj_mps3", "Jerk step dj [m/s\xc2\xb3]", "Planner"},
    {"/planner/lattice/j_max_mps3", "Max |jerk| [m/s\xc2\xb3]", "Planner"},
    {"/planner/lattice/a_max_mps2", "Max |accel| [m/s\xc2\xb2]", "Planner"},
    {"/planner/lattice/v_cap_mps", "Speed cap", "Planner"},
    {"/planner/lattice/horizon_steps", "Horizon [steps]", "Planner"},
    {"/planner/lattice/horizon_s", "Horizon [steps]", "Planner"},
    {"/planner/lattice/gamma", "Decay gamma", "Planner"},
    {"/planner/lattice/thinning", "Thinning factor", "Planner"},
    {"/planner/lattice/thinning/factor", "Thinning factor", "Planner"},
    {"/planner/lattice/thinning/cell_m", "Cell size [m]", "Planner"},
    {"/planner/lattice/threads", "Threads", "Planner"},
    {"/planner/lattice/memory_budget_mib", "Memory budget [MiB]", "Planner"},
    {"/planner/control_period_s", "Control period [s]", "Planner"},
    {"/planner/model", "Model", "Planner"},
    {"/planner/prediction", "Prediction", "Planner"},
    {"/planner/prediction/type", "Prediction", "Planner"},
    {"/planner/prediction/accel_mps2", "Pred. max accel [m/s\xc2\xb2]", "Planner"},
    {"/planner/prediction/decel_mps2", "Pred. max brake [m/s\xc2\xb2]", "Planner"},
    {"/idm/time_gap_s", "Time gap T [s]", "Planner"},
    {"/idm/max_accel_mps2", "Max accel a [m/s\xc2\xb2]", "Planner"},
    {"/idm/comfort_decel_mps2", "Comfort decel b [m/s\xc2\xb2]", "Planner"},
    {"/idm/delta", "Exponent delta", "Planner"},
    {"/idm/min_gap_m", "Jam distance s0 [m]", "Planner"},
    {"/idm/max_decel_mps2", "Max decel [m/s\xc2\xb2]", "Planner"},
    {"/traffic/main_lanes", "Main lanes", "Traffic"},
    {"/traffic/lane_flows_vph", "Total flow [veh/h]", "Traffic"},
    {"/traffic/lane_flows_vph/0", "Lane 1 (target) [veh/h]", "Traffic"},
    {"/traffic/lane_flows_vph/#", "Lane @ [veh/h]", "Traffic"},
    {"/traffic/seed", "Seed", "Traffic"},
    {"/traffic/warmup_s", "Warm-up [s]", "Traffic"},
    {"/traffic/step_s", "SUMO step [s]", "Traffic"},
    {"/traffic/speed/mean_mps", "Mean speed", "Traffic"},
    {"/traffic/speed/dev_mps", "Speed dev.", "Traffic"},
    {"/traffic/speed/min_mps", "Speed dev.", "Traffic"},  // mean - 3 dev
    {"/traffic/speed/max_mps", "Speed dev.", "Traffic"},  // mean + 3 dev
    {"/traffic/car_following/accel_mps2", "Accel. [m/s\xc2\xb2]", "Traffic"},
    {"/traffic/car_following/decel_mps2", "Decel. [m/s\xc2\xb2]", "Traffic"},
    {"/traffic/car_following/emergency_decel_mps2", "Emergency decel. [m/s\xc2\xb2]", "Traffic"},
    {"/traffic/car_following/tau_s", "Headway tau [s]", "Traffic"},
    {"/traffic/car_following/min_gap_m", "Min. gap [m]", "Traffic"},
    {"/traffic/car_following/length_m", "Length [m]", "Traffic"},
    {"/traffic/car_following/delta", "Exponent delta", "Traffic"},
    {"/traffic/car_following/sigma", "Imperfection sigma", "Traffic"},
    {"/traffic/cooperative/time_gap_s", "Yield time gap [s]", "Traffic"},
    {"/traffic/cooperative/space_gap_m", "Yield space gap [m]", "Traffic"},
    {"/traffic/cooperative/max_decel_mps2", "Yield max decel. [m/s\xc2\xb2]", "Traffic"},
};

bool is_index(const std::string& seg) {
  return !seg.empty() && seg.find_first_not_of("0123456789") == std::string::npos;
}

std::vector<std::string> segments(const std::string& pointer) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < pointer.size()) {
    const std::size_t j = pointer.find('/', i + 1);
    out.push_back(pointer.substr(i + 1, j == std::string::npos ? std::string::npos : j - i - 1));
    i = j == std::string::npos ? pointer.size() : j;
  }
  return out;
}

// The indices of `pointer` matched by the row's '#', or false when it does not match.
bool match(const FieldRow& row, const std::vector<std::string>& seg, std::vector<int>* idx) {
  const std::vector<std::string> pat = segments(row.pattern);
  if (pat.size() != seg.size()) return false;
  idx->clear();
  for (std::size_t k = 0; k < pat.size(); ++k) {
    if (pat[k] == "#" && is_index(seg[k])) idx->push_back(std::atoi(seg[k].c_str()));
    else if (pat[k] != seg[k]) return false;
  }
  return true;
}

std::string with_index(std::string label, const std::vector<int>& idx) {
  const auto p = label.find_first_of("#@");
  if (p != std::string::npos && !idx.empty())
    label.replace(p, 1, std::to_string(idx[0] + (label[p] == '@' ? 1 : 0)));
  return label;
}

std::string speed_text(double v_mps, bool kmh) {
  char b[48];
  std::snprintf(b, sizeof b, kmh ? "%.4g km/h" : "%.4g m/s", kmh ? v_mps * 3.6 : v_mps);
  return b;
}

// "Vehicle v2 > Change 1 > " for the list entries of the pointer.
std::string place(const scenario::Scenario& s, const FieldError& f) {
  std::string p;
  if (f.vehicle >= 0) {
    const bool known = f.vehicle < static_cast<int>(s.vehicles.size());
    p = "Vehicle " + (known ? s.vehicles[static_cast<std::size_t>(f.vehicle)].id
                            : std::to_string(f.vehicle + 1)) + " > ";
  }
  if (f.change >= 0) p += "Change " + std::to_string(f.change + 1) + " > ";
  return p;
}

}  // namespace

std::string shown_reason(const FieldError& f, bool speeds_in_kmh) {
  if (!f.bound) return f.reason;
  return "must be <= " + f.bound_where + " = " + speed_text(f.bound->limit_mps, speeds_in_kmh) +
         ", got " + speed_text(f.bound->got_mps, speeds_in_kmh);
}

std::string on_screen_error(const FieldError& f, bool speeds_in_kmh) {
  std::string text = f.where + ": " + shown_reason(f, speeds_in_kmh);
  if (f.where != f.pointer && !f.pointer.empty()) text += " (" + f.pointer + ")";
  return text;
}

FieldError field_of_pointer(const scenario::Scenario& s, const std::string& pointer,
                            const std::string& reason) {
  FieldError f;
  f.pointer = pointer;
  f.reason = reason;
  f.where = pointer;
  const std::vector<std::string> seg = segments(pointer);
  std::vector<int> idx;
  for (const FieldRow& row : kFields) {
    if (!match(row, seg, &idx)) continue;
    const bool vehicle = seg.size() > 1 && seg[0] == "vehicles";
    f.vehicle = vehicle ? idx[0] : -1;
    f.change = vehicle && idx.size() > 1 ? idx[1] : -1;
    f.label = vehicle ? row.label : with_index(row.label, idx);
    f.tab = row.tab;
    f.where = place(s, f) + (std::string(row.tab) == "Speed limit"
                                 ? "Speed limit table, " + f.label
                                 : f.label);
    f.scroll_to = true;
    break;
  }
  return f;
}

FieldError field_of_error(const scenario::Scenario& s, const scenario::ScenarioError& e,
                          const std::string& edited) {
  FieldError f = field_of_pointer(s, e.pointer(), e.reason());
  if (!edited.empty() && e.pointer().rfind(edited + "/", 0) == 0 && !f.label.empty()) {
    FieldError whole = field_of_pointer(s, edited, f.label + " " + e.reason());
    whole.pointer = e.pointer();  // the precise field stays in brackets
    f = whole;
  }
  if (e.bound()) {
    const FieldError b = field_of_pointer(s, e.bound()->pointer, "");
    f.bound = e.bound();
    f.bound_where = !e.bound()->limit_name.empty() ? e.bound()->limit_name
                    : b.tab.empty()                 ? b.where
                                                    : b.where + " (" + b.tab + " tab)";
  }
  return f;
}

namespace {

// The row's pointer with each '#' replaced by every index the scenario has there.
void expand(const nlohmann::json& j, const std::string& done, const std::string& rest,
            std::vector<std::string>* out) {
  const auto hash = rest.find('#');
  if (hash == std::string::npos) {
    out->push_back(done + rest);
    return;
  }
  const std::string head = done + rest.substr(0, hash);  // ".../vehicles/"
  const nlohmann::json::json_pointer array(head.substr(0, head.size() - 1));
  if (!j.contains(array) || !j[array].is_array()) return;
  for (std::size_t i = 0; i < j[array].size(); ++i)
    expand(j, head + std::to_string(i), rest.substr(hash + 1), out);
}

}  // namespace

std::vector<FieldChoice> numeric_fields(const scenario::Scenario& s) {
  const nlohmann::json j = scenario::scenario_to_json(s);
  std::vector<FieldChoice> out;
  for (const FieldRow& row : kFields) {
    if (std::string(row.tab) == "Traffic") continue;  // SUMO's settings: not swept
    std::vector<std::string> pointers;
    expand(j, "", row.pattern, &pointers);
    for (const std::string& p : pointers) {
      const nlohmann::json::json_pointer jp(p);
      if (!j.contains(jp) || !j[jp].is_number()) continue;  // text, or not this kind of zones
      out.push_back({p, field_of_pointer(s, p, "").where});
    }
  }
  return out;
}

}  // namespace merge::gui
