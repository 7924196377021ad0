// The Traffic panel: the scenario's "traffic" block (docs/sumo.md): the engine, the main road's
// flows, arrivals, seed, warm-up, the flow vehicles' speeds and car-following model, cooperative
// yielding. Widgets edit the draft like every panel; the validation refuses bad values.
#include <imgui.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "merge/sumo/world.hpp"
#include "ui_internal.hpp"

namespace merge::gui::ui {

namespace {

constexpr std::int64_t kMaxSeed = 2147483647;  // 2^31 - 1, SUMO's largest seed
constexpr double kMaxLaneFlowVph = 3600;

/// A greyed, wrapped explanation.
void note(const char* text) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("%s", text);
  ImGui::PopStyleColor();
}

/// A pair of radio buttons for a two-valued setting; each is tracked as "<name>: <label>".
template <class E>
bool radio_pair(AppState& app, const char* name, E* v, E a, const char* la, E b, const char* lb) {
  bool ch = false;
  ImGui::TextUnformatted(name);
  ImGui::SameLine();
  ImGui::PushID(name);
  if (ImGui::RadioButton(la, *v == a) && *v != a) {
    *v = a;
    ch = true;
  }
  track(app, std::string(name) + ": " + la);
  ImGui::SameLine();
  if (ImGui::RadioButton(lb, *v == b) && *v != b) {
    *v = b;
    ch = true;
  }
  track(app, std::string(name) + ": " + lb);
  ImGui::PopID();
  return ch;
}

void engine_choice(AppState& app, scenario::TrafficSpec& t) {
  radio_pair(app, "Engine", &t.engine, scenario::TrafficEngine::kInternal, "internal",
             scenario::TrafficEngine::kSumo, "SUMO");
  if (t.engine == scenario::TrafficEngine::kInternal)
    note("The listed vehicles only, at their behaviours' speeds.");
  else
    note("SUMO drives reactive flows on every main lane.");
  if (!sumo::built_with_sumo()) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(190, 30, 30, 255));
    ImGui::TextWrapped(
        "This build has no SUMO: a scenario with engine SUMO cannot run here (install the "
        "Debian packages sumo and sumo-tools and build again).");
    ImGui::PopStyleColor();
  }
}

/// Main lanes, the total flow (split equally) and one flow a lane, the target lane first.
void flows(AppState& app, scenario::TrafficSpec& t) {
  int lanes = t.main_lanes;
  if (int_field(app, "Main lanes", &lanes, 1, 8) && lanes != t.main_lanes) {
    const double each = t.main_lanes > 0 ? t.total_flow_vph() / t.main_lanes : 0.0;
    t.main_lanes = lanes;
    t.lane_flows_vph.resize(static_cast<std::size_t>(lanes), each);
  }
  double total = t.total_flow_vph();
  const double n = static_cast<double>(std::max<std::size_t>(1, t.lane_flows_vph.size()));
  if (num(app, "Total flow [veh/h]", &total, 0, kMaxLaneFlowVph * n, "%.0f")) {
    std::fill(t.lane_flows_vph.begin(), t.lane_flows_vph.end(), total / n);
    app.edited_pointer = "/traffic/lane_flows_vph";  // a lane's error is the total's
  }
  ImGui::TextDisabled("   split equally; or one flow a lane:");
  for (std::size_t i = 0; i < t.lane_flows_vph.size(); ++i) {
    const std::string label = i == 0 ? std::string("Lane 1 (target) [veh/h]")
                                     : "Lane " + std::to_string(i + 1) + " [veh/h]";
    if (num(app, label.c_str(), &t.lane_flows_vph[i], 0, kMaxLaneFlowVph, "%.0f"))
      app.edited_pointer.clear();
  }
  radio_pair(app, "Arrivals", &t.arrivals, scenario::Arrivals::kRegular, "regular",
             scenario::Arrivals::kRandom, "random");
}

/// The seed (typed, or the next one) and the warm-up.
void seed_and_time(AppState& app, scenario::TrafficSpec& t) {
  const float w = ImGui::GetContentRegionAvail().x;
  const ImVec2 start = ImGui::GetCursorScreenPos();
  ImGui::SetNextItemWidth(w * 0.40f);
  typed_integer(app, "##seed", &t.seed);
  track(app, "Seed");
  ImGui::SameLine();
  if (button(app, "Next seed")) t.seed = t.seed >= kMaxSeed || t.seed < 0 ? 0 : t.seed + 1;
  ImGui::SameLine();
  ImGui::TextUnformatted("Seed");
  mark_error(app, "Seed", start);
  num(app, "Warm-up [s]", &t.warmup_s, 0, 600, "%.0f");
  num(app, "SUMO step [s]", &t.step_s, 0.01, 1, "%.2f");
}

/// Mean and deviation of the desired speeds; the bounds follow as mean -/+ 3 dev (docs/sumo.md).
void speeds(AppState& app, scenario::TrafficSpec& t) {
  auto& sp = t.speed;
  const bool a = speed(app, "Mean speed", &sp.mean_mps, 50);
  const bool b = speed(app, "Speed dev.", &sp.dev_mps, 10);  // in the UI's speed unit too
  if (a || b) {
    sp.min_mps = std::max(0.0, sp.mean_mps - 3.0 * sp.dev_mps);
    sp.max_mps = sp.mean_mps + 3.0 * sp.dev_mps;
  }
  const SpeedUnit u = speed_unit(app);
  ImGui::TextDisabled("   cut to [%.1f, %.1f] %s", sp.min_mps * u.factor, sp.max_mps * u.factor, u.name);
}

void car_following(AppState& app, scenario::TrafficSpec& t) {
  auto& c = t.car_following;
  radio_pair(app, "Model", &c.model, scenario::CarFollowModel::kIdm, "IDM",
             scenario::CarFollowModel::kKrauss, "Krauss");
  num(app, "Accel. [m/s\xc2\xb2]##cf", &c.accel_mps2, 0.1, 6, "%.2f");
  num(app, "Decel. [m/s\xc2\xb2]##cf", &c.decel_mps2, 0.1, 9, "%.2f");
  num(app, "Emergency decel. [m/s\xc2\xb2]", &c.emergency_decel_mps2, 0.1, 12, "%.1f");
  num(app, "Headway tau [s]", &c.tau_s, 0.1, 5, "%.2f");
  num(app, "Min. gap [m]##cf", &c.min_gap_m, 0, 10, "%.1f");
  num(app, "Length [m]##cf", &c.length_m, 2, 20, "%.1f");
  if (c.model == scenario::CarFollowModel::kIdm)
    num(app, "Exponent delta##cf", &c.delta, 0.5, 10, "%.1f");
  else
    num(app, "Imperfection sigma", &c.sigma, 0, 1, "%.2f");
}

void cooperation(AppState& app, scenario::TrafficSpec& t) {
  auto& c = t.cooperation;
  ImGui::Checkbox("Cooperative yielding", &c.enabled);
  track(app, "Cooperative yielding");
  note("The ego's follower opens a gap while the ego is on the ramp.");
  ImGui::BeginDisabled(!c.enabled);
  num(app, "Yield time gap [s]", &c.time_gap_s, 0.1, 5, "%.2f");
  num(app, "Yield space gap [m]", &c.space_gap_m, 0, 30, "%.1f");
  num(app, "Yield max decel. [m/s\xc2\xb2]", &c.max_decel_mps2, 0.1, 9, "%.2f");
  ImGui::EndDisabled();
}

}  // namespace

void panel_traffic(AppState& app) {
  scenario::TrafficSpec& t = app.draft.traffic;
  engine_choice(app, t);
  ImGui::Separator();
  if (t.engine == scenario::TrafficEngine::kInternal)
    note("The settings below are used with engine SUMO (and validated always).");
  if (ImGui::CollapsingHeader("Flows", ImGuiTreeNodeFlags_DefaultOpen)) {
    flows(app, t);
    seed_and_time(app, t);
  }
  if (ImGui::CollapsingHeader("Desired speeds", ImGuiTreeNodeFlags_DefaultOpen)) speeds(app, t);
  if (ImGui::CollapsingHeader("Car following", ImGuiTreeNodeFlags_DefaultOpen))
    car_following(app, t);
  if (ImGui::CollapsingHeader("Cooperation", ImGuiTreeNodeFlags_DefaultOpen))
    cooperation(app, t);
}

}  // namespace merge::gui::ui
