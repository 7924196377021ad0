// The editor panels: scenario (road, ego, vehicles), speed limit, planner settings.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "render/plot_canvas.hpp"
#include "ui_internal.hpp"

namespace merge::gui::ui {

namespace {
constexpr int kMaxHorizonUi = 1000;  // [steps] the horizon field's range
}  // namespace

// ---- Scenario ----------------------------------------------------------------------------------

namespace {

// The list of target-lane vehicles; a click selects one.
void vehicle_list(AppState& app) {
  const scenario::Scenario& s = app.draft;
  ImGui::BeginChild("##vehicle_list", ImVec2(0, ImGui::GetTextLineHeightWithSpacing() * 4.3f),
                    true);
  for (int i = 0; i < static_cast<int>(s.vehicles.size()); ++i) {
    const auto& v = s.vehicles[static_cast<std::size_t>(i)];
    const std::string text = v.id + (v.label.empty() ? "" : "  (" + v.label + ")") + "   " +
                             fmt("%.1f m", v.l_m) + ", " + fmt(speed_unit(app).slider_format, v.v_mps * speed_unit(app).factor) +
                             "##veh" + std::to_string(i);
    const bool at_fault = app.field_error.vehicle == i;
    if (at_fault) ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(200, 30, 30, 255));
    if (ImGui::Selectable(text.c_str(), app.selected_vehicle == i)) app.selected_vehicle = i;
    if (at_fault) ImGui::PopStyleColor();
    track(app, "vehicle:" + v.id);
    if (app.selected_vehicle == i && app.scroll_to_selected) {
      ImGui::SetScrollHereY(0.5f);  // a new or duplicated vehicle is shown where it was added
      app.scroll_to_selected = false;
    }
  }
  ImGui::EndChild();
  track(app, "vehicle_list");
}

// A new vehicle behind the rearmost one (a copy of the selected vehicle's settings, if any).
scenario::Vehicle new_vehicle(const scenario::Scenario& s, int sel) {
  const int n = static_cast<int>(s.vehicles.size());
  scenario::Vehicle v;
  if (sel >= 0 && sel < n) v = s.vehicles[static_cast<std::size_t>(sel)];
  else v.zones.offsets = {-35, -15, 15, 35};
  v.behaviour = {};
  v.label.clear();
  v.id = fresh_vehicle_id(s);
  double lo = 0;
  for (const auto& o : s.vehicles) lo = std::min(lo, o.l_m);
  v.l_m = n == 0 ? s.ego.l_m + 50 : lo - 80;
  v.v_mps = n > 0 ? v.v_mps : 22.22;
  return v;
}

// Add vehicle / Duplicate / Remove.
void vehicle_buttons(AppState& app) {
  scenario::Scenario& s = app.draft;
  int& sel = app.selected_vehicle;
  const int n = static_cast<int>(s.vehicles.size());
  if (button(app, "Add vehicle")) {
    s.vehicles.push_back(new_vehicle(s, sel));
    sel = n;
    app.scroll_to_selected = true;
    app.edit_note = "Added vehicle " + s.vehicles.back().id;
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(sel < 0 || sel >= n);
  if (button(app, "Duplicate") && sel >= 0 && sel < n) {
    scenario::Vehicle v = s.vehicles[static_cast<std::size_t>(sel)];
    v.id = fresh_vehicle_id(s);
    v.l_m -= 40;
    s.vehicles.insert(s.vehicles.begin() + sel + 1, v);
    app.edit_note = "Duplicated " + s.vehicles[static_cast<std::size_t>(sel)].id + " as " + v.id;
    sel = sel + 1;
    app.scroll_to_selected = true;
  }
  ImGui::SameLine();
  if (button(app, "Remove") && sel >= 0 && sel < n) {
    app.edit_note = "Removed vehicle " + s.vehicles[static_cast<std::size_t>(sel)].id;
    s.vehicles.erase(s.vehicles.begin() + sel);
    sel = std::min(sel, static_cast<int>(s.vehicles.size()) - 1);
  }
  ImGui::EndDisabled();
}

void zones_editor(AppState& app, scenario::Vehicle& v) {
  int zk = v.zones.kind == scenario::ZoneKind::kOffsets ? 0 : 1;
  if (choice(app, "Zones", &zk, {"offsets (m)", "headway (gap + time gap)"}))
    v.zones.kind = zk == 0 ? scenario::ZoneKind::kOffsets : scenario::ZoneKind::kHeadway;
  if (v.zones.kind == scenario::ZoneKind::kOffsets) {
    auto& o = v.zones.offsets;
    num(app, "Caution rear [m]", &o.cr_m, -200, 0, "%.1f");
    num(app, "Prohibited rear [m]", &o.pr_m, -200, 0, "%.1f");
    num(app, "Prohibited front [m]", &o.pf_m, 0, 200, "%.1f");
    num(app, "Caution front [m]", &o.cf_m, 0, 200, "%.1f");
  } else {
    num(app, "Prohib. gap [m]", &v.zones.prohibited.standstill_m, 0, 100, "%.1f");
    num(app, "Prohib. time gap [s]", &v.zones.prohibited.time_gap_s, 0, 5, "%.2f");
    num(app, "Caution gap [m]", &v.zones.caution.standstill_m, 0, 100, "%.1f");
    num(app, "Caution time gap [s]", &v.zones.caution.time_gap_s, 0, 5, "%.2f");
  }
}

void behaviour_editor(AppState& app, scenario::Vehicle& v) {
  int bk = v.behaviour.kind == scenario::BehaviourKind::kConstantSpeed ? 0 : 1;
  if (choice(app, "Behaviour", &bk, {"constant speed", "scripted speed changes"})) {
    v.behaviour.kind =
        bk == 0 ? scenario::BehaviourKind::kConstantSpeed : scenario::BehaviourKind::kScripted;
    if (bk == 0) v.behaviour.changes.clear();
    if (bk == 1 && v.behaviour.changes.empty())
      v.behaviour.changes.push_back({1.0, v.v_mps + 4.0, 1.5});
  }
  if (v.behaviour.kind != scenario::BehaviourKind::kScripted) return;
  auto& ch = v.behaviour.changes;
  int remove = -1;
  for (std::size_t i = 0; i < ch.size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    app.field_scope.change = static_cast<int>(i);
    ImGui::Text("Change %zu", i + 1);
    ImGui::SameLine();
    if (ImGui::SmallButton("remove")) remove = static_cast<int>(i);
    num(app, "from t [s]", &ch[i].t_s, 0, 60, "%.1f");
    speed(app, "to speed", &ch[i].v_mps, 50);
    num(app, "with |a| [m/s\xc2\xb2]", &ch[i].a_mps2, 0.05, 5, "%.2f");
    app.field_scope.change = -1;
    ImGui::PopID();
  }
  if (remove >= 0) ch.erase(ch.begin() + remove);
  if (button(app, "Add speed change")) {
    const double t = ch.empty() ? 1.0 : ch.back().t_s + 2.0;
    ch.push_back({t, v.v_mps, 1.0});
  }
}

// The selected vehicle's fields.
void vehicle_editor(AppState& app, scenario::Vehicle& v) {
  ImGui::Separator();
  const float half = ImGui::GetContentRegionAvail().x * 0.5f - 4;
  ImGui::SetNextItemWidth(half * 0.6f);
  text_field(app, "Vehicle ID", "ID", &v.id);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(half * 0.9f);
  text_field(app, "Vehicle label", "Label", &v.label);
  num(app, "Position [m]", &v.l_m, -500, 1000, "%.1f");
  speed(app, "Speed", &v.v_mps, 50);
  num(app, "Length [m]", &v.length_m, 1, 30, "%.1f");
  zones_editor(app, v);
  behaviour_editor(app, v);
}

}  // namespace

void panel_scenario(AppState& app) {
  scenario::Scenario& s = app.draft;
  ImGui::SetNextItemWidth(-1);
  text_field(app, "Name", "##name", &s.name, "name");
  ImGui::SetNextItemWidth(-1);
  text_field(app, "Description", "##description", &s.description, "description");

  if (ImGui::CollapsingHeader("Road", ImGuiTreeNodeFlags_DefaultOpen)) {
    num(app, "Merge start [m]", &s.road.merge_start_m, 0, 2000, "%.1f");
    num(app, "Merge-by [m]", &s.road.merge_by_m, 0, 2000, "%.1f");
    num(app, "Lane end [m]", &s.road.lane_end_m, 0, 2000, "%.1f");
    speed(app, "Target-lane limit", &s.road.target_lane_speed_limit_mps, 50);
  }
  if (ImGui::CollapsingHeader("Ego", ImGuiTreeNodeFlags_DefaultOpen)) {
    num(app, "Ego position [m]", &s.ego.l_m, -500, 1000, "%.1f");
    speed(app, "Ego speed", &s.ego.v_mps, 50);
    num(app, "Ego accel. [m/s\xc2\xb2]", &s.ego.a_mps2, -5, 5, "%.2f");
    num(app, "Ego length [m]", &s.ego.length_m, 1, 30, "%.1f");
  }
  if (ImGui::CollapsingHeader("Target-lane vehicles", ImGuiTreeNodeFlags_DefaultOpen)) {
    vehicle_list(app);
    vehicle_buttons(app);
    const int sel = app.selected_vehicle;
    if (sel >= 0 && sel < static_cast<int>(s.vehicles.size())) {
      ImGui::PushID(sel);
      app.field_scope.vehicle = sel;
      vehicle_editor(app, s.vehicles[static_cast<std::size_t>(sel)]);
      app.field_scope = {};
      ImGui::PopID();
    }
  }
  if (ImGui::CollapsingHeader("Simulation")) {
    num(app, "Duration [s]", &s.sim.duration_s, 1, 120, "%.1f");
    num(app, "After merge [s]", &s.sim.after_merge_s, 0, 30, "%.1f");
    num(app, "Standstill stop [s]", &s.sim.standstill_stop_s, 0, 30, "%.1f");
  }
}

// ---- Speed limit -------------------------------------------------------------------------------

namespace {

// The canvas: the limit as a line with its prohibited area above, the merge start and the lane
// end, the points (the selected one larger). Returns the data -> pixel mapping (l [m], v in the UI's speed unit).
render::AxisMap draw_speed_limit_canvas(AppState& app, ImVec2 p0, ImVec2 size) {
  const scenario::Scenario& s = app.draft;
  const auto& pts = s.speed_limit.points;
  const double vu = speed_unit(app).factor;
  render::PlotStyle st = plot_style(app, false);
  render::PlotCanvas c(ImGui::GetWindowDrawList(), p0, ImVec2(p0.x + size.x, p0.y + size.y), st);
  c.set_x_label("position l [m]");
  c.set_y_label(std::string("v_max [") + speed_unit(app).name + "]");
  const double xlo = std::min(s.ego.l_m, pts.empty() ? 0.0 : pts.front().l_m) - 20;
  const double xhi = std::max(s.road.lane_end_m, pts.empty() ? 0.0 : pts.back().l_m) + 50;
  double yhi = 40;
  for (const auto& p : pts) yhi = std::max(yhi, p.v_mps * 1.15);
  // No legend (the hint text above explains the shading): no legend column either.
  c.begin(render::Range{xlo, xhi}, render::Range{0, yhi * vu});
  const render::AxisMap map = c.map();
  if (!pts.empty()) {
    std::vector<double> xs{xlo}, ys{pts.front().v_mps * vu};
    for (const auto& p : pts) {
      xs.push_back(p.l_m);
      ys.push_back(p.v_mps * vu);
    }
    xs.push_back(xhi);
    ys.push_back(pts.back().v_mps * vu);
    c.fill_above(xs, ys, yhi * vu, st.prohibited_fill);
    render::SeriesStyle line = st.ego_dmdp;
    line.marker = render::Marker::kNone;
    c.line(xs, ys, line);
  }
  render::SeriesStyle road = st.merge_point;
  road.width_px = 1.5f;
  c.vline(s.road.merge_start_m, road);
  c.vline(s.road.lane_end_m, road);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const bool sel = static_cast<int>(i) == app.selected_point;
    c.marker(pts[i].l_m, pts[i].v_mps * vu, render::Marker::kCircle,
             sel ? app.theme().palette.vermillion : app.theme().palette.blue, sel ? 8.0f : 6.0f);
  }
  c.end();
  return map;
}

// The index of the point within max_px of the pixel m, nearest first; -1 none.
int nearest_point(const std::vector<dmdp::SpeedLimitPoint>& pts, const render::AxisMap& map,
                  double vu, ImVec2 m, float max_px) {
  int best = -1;
  float bd = max_px * max_px;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const ImVec2 q = map.to_pixel(pts[i].l_m, pts[i].v_mps * vu);
    const float d = (q.x - m.x) * (q.x - m.x) + (q.y - m.y) * (q.y - m.y);
    if (d <= bd) {
      bd = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// Adds a point at the pixel m (double-click on empty canvas), unless one is that close in l.
void add_point_at(AppState& app, const render::AxisMap& map, ImVec2 m) {
  auto& pts = app.draft.speed_limit.points;
  const double vu = speed_unit(app).factor;
  const double l = std::round(map.x_of(m.x));
  const double v = std::clamp(map.y_of(m.y) / vu, 0.0, app.draft.planner.lattice.v_cap_mps);
  auto it = std::lower_bound(pts.begin(), pts.end(), l,
                             [](const dmdp::SpeedLimitPoint& p, double x) { return p.l_m < x; });
  if (it == pts.end() || std::abs(it->l_m - l) > 0.25) {
    it = pts.insert(it, dmdp::SpeedLimitPoint{l, std::round(v * 100) / 100});
    app.selected_point = static_cast<int>(it - pts.begin());
  }
}

// Moves the dragged point by the mouse's motion since the press (so that a point grabbed off its
// centre does not jump to the cursor): l in 0.5 m steps between its neighbours, v in 0.5 km/h (0.1 m/s)
// steps within [0, v_cap].
void drag_point_to(AppState& app, const render::AxisMap& map, ImVec2 m) {
  auto& pts = app.draft.speed_limit.points;
  const double vu = speed_unit(app).factor;
  // steps a m/s: 0.5 km/h, 0.1 m/s
  const double snap = app.speeds_in_kmh ? 2.0 * kKmhPerMps : 10.0;
  const std::size_t k = static_cast<std::size_t>(app.drag_point);
  const SpeedLimitDrag& d = app.limit_drag;
  // In data units: the canvas refits its axes as the point moves, the press's pixel would drift.
  const double l = d.l0_m + map.x_of(m.x) - d.press_l_m;
  const double v = d.v0_mps + map.y_of(m.y) / vu - d.press_v_mps;
  const double lo = k > 0 ? pts[k - 1].l_m + 0.5 : -1e9;
  const double hi = k + 1 < pts.size() ? pts[k + 1].l_m - 0.5 : 1e9;
  pts[k].l_m = std::clamp(std::round(l * 2) / 2, lo, hi);
  pts[k].v_mps = std::clamp(std::round(v * snap) / snap, 0.0,
                            app.draft.planner.lattice.v_cap_mps);
}

// The mouse and the Delete key on the canvas (the item just drawn): add, select, drag, remove.
void edit_speed_limit_canvas(AppState& app, const render::AxisMap& map, bool hovered,
                             bool active) {
  auto& pts = app.draft.speed_limit.points;
  const ImVec2 m = ImGui::GetIO().MousePos;
  if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left) &&
      nearest_point(pts, map, speed_unit(app).factor, m, 10) < 0 && map.inside(m)) {
    add_point_at(app, map, m);
    app.drag_point = -1;
  } else if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
    app.drag_point = nearest_point(pts, map, speed_unit(app).factor, m, 12);
    if (app.drag_point >= 0) {  // a click selects; only a drag beyond a few pixels moves it
      app.selected_point = app.drag_point;
      const auto& p = pts[static_cast<std::size_t>(app.drag_point)];
      app.limit_drag = {m, p.l_m, p.v_mps, false, map.x_of(m.x), map.y_of(m.y) / speed_unit(app).factor};
    }
  } else if (ImGui::IsItemClicked(ImGuiMouseButton_Right)) {
    const int k = nearest_point(pts, map, speed_unit(app).factor, m, 12);
    if (k >= 0 && pts.size() > 1) {
      pts.erase(pts.begin() + k);
      app.selected_point = -1;
    }
  }
  if (active && app.drag_point >= 0 && app.drag_point < static_cast<int>(pts.size()) &&
      ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    const float dx = m.x - app.limit_drag.press.x, dy = m.y - app.limit_drag.press.y;
    const float slop = kDragSlopPx * app.ui_scale;
    if (dx * dx + dy * dy > slop * slop) app.limit_drag.moving = true;
    if (app.limit_drag.moving) drag_point_to(app, map, m);
  }
  if (!active) app.drag_point = -1;
  if (hovered && map.inside(m)) {
    const double l = map.x_of(m.x);
    const double lim = pts.empty() ? 0 : app.draft.speed_limit.at(l);
    ImGui::SetTooltip("l = %.1f m\nv_max(l) = %.1f km/h (%.2f m/s)\ncursor v = %.2f %s", l,
                      lim * kKmhPerMps, lim, map.y_of(m.y), speed_unit(app).name);
  }
  if (app.selected_point >= 0 && ImGui::IsKeyPressed(261 /* Delete */) &&
      !ImGui::IsAnyItemActive() && pts.size() > 1 &&
      app.selected_point < static_cast<int>(pts.size())) {
    pts.erase(pts.begin() + app.selected_point);
    app.selected_point = -1;
  }
}

// One row of the points table; returns true when its delete button was pressed.
bool speed_limit_row(AppState& app, std::size_t i) {
  auto& pts = app.draft.speed_limit.points;
  const std::string name = "point " + std::to_string(i);
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::SetNextItemWidth(-1);
  double l = pts[i].l_m;
  const ImVec2 l_cell = ImGui::GetCursorScreenPos();
  if (typed_number(app, "##l", &l, "%.1f", "m", (name + " l").c_str())) pts[i].l_m = l;
  track(app, name + " l");
  mark_error(app, name + " l", l_cell);
  if (ImGui::IsItemActivated()) app.selected_point = static_cast<int>(i);
  ImGui::TableNextColumn();
  ImGui::SetNextItemWidth(-1);
  double shown = pts[i].v_mps * speed_unit(app).factor;
  const ImVec2 v_cell = ImGui::GetCursorScreenPos();
  if (typed_number(app, "##v", &shown, app.speeds_in_kmh ? "%.1f" : "%.2f", speed_unit(app).name,
                   (name + " v").c_str()))
    pts[i].v_mps = std::max(0.0, shown / speed_unit(app).factor);
  track(app, name + " v");
  mark_error(app, name + " v", v_cell);
  ImGui::TableNextColumn();
  ImGui::Text("%.2f", pts[i].v_mps);
  ImGui::TableNextColumn();
  ImGui::BeginDisabled(pts.size() <= 1);
  const bool remove = ImGui::SmallButton("delete");
  track(app, name + " delete");
  ImGui::EndDisabled();
  return remove;
}

// The points as a table of exact values.
void speed_limit_table(AppState& app) {
  auto& pts = app.draft.speed_limit.points;
  if (!ImGui::BeginTable("##points", 4, ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg)) return;
  ImGui::TableSetupColumn("l [m]");
  ImGui::TableSetupColumn((std::string("v_max [") + speed_unit(app).name + "]").c_str());
  ImGui::TableSetupColumn("[m/s]");
  ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 60 * app.ui_scale);
  ImGui::TableHeadersRow();
  int remove = -1;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    if (speed_limit_row(app, i)) remove = static_cast<int>(i);
    ImGui::PopID();
  }
  ImGui::EndTable();
  if (remove >= 0) {
    pts.erase(pts.begin() + remove);
    app.selected_point = -1;
  }
}

}  // namespace

void panel_speed_limit(AppState& app) {
  scenario::Scenario& s = app.draft;
  auto& pts = s.speed_limit.points;
  ImGui::TextWrapped(
      "v_max(l) of the ramp. Drag a point, double-click to add one, right-click or Delete to "
      "remove the selected one. Above the line is prohibited.");
  const float w = ImGui::GetContentRegionAvail().x;
  const ImVec2 size(w, std::max(220.0f, w * 0.72f));
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("speed_limit_canvas", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  track(app, "speed_limit_canvas");
  const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
  const render::AxisMap map = draw_speed_limit_canvas(app, p0, size);
  app.plots["speed_limit"] = map;  // data units (l [m], v in the speed unit) for scripts
  edit_speed_limit_canvas(app, map, hovered, active);
  speed_limit_table(app);
  if (button(app, "Add point")) {
    const double l = pts.empty() ? 0.0 : pts.back().l_m + 50;
    pts.push_back({l, pts.empty() ? 22.22 : pts.back().v_mps});
    app.selected_point = static_cast<int>(pts.size()) - 1;
  }
  ImGui::Spacing();
  speed(app, "Target-lane limit##sl", &s.road.target_lane_speed_limit_mps, 50);
}

// ---- Planner -----------------------------------------------------------------------------------

namespace {

// The closed-loop model and how the DMDP ego predicts the others (docs/simulation.md): the paper
// model always predicts constant speed (the drop-down shows that, disabled).
void model_and_prediction(AppState& app, scenario::PlannerSettings& ps) {
  int model = ps.model == scenario::PlannerModel::kPaper ? 1 : 0;
  if (choice(app, "Model", &model, {"safe (verified motions)", "paper (as published)"}))
    ps.model = model == 1 ? scenario::PlannerModel::kPaper : scenario::PlannerModel::kSafe;
  const bool paper = ps.model == scenario::PlannerModel::kPaper;
  int kind = ps.predicts_constant_speed() ? 0 : 1;
  ImGui::BeginDisabled(paper);
  if (choice(app, "Prediction", &kind, {"constant speed", "bounded acceleration"}))
    ps.prediction.kind = kind == 1 ? scenario::PredictionKind::kBoundedAcceleration
                                   : scenario::PredictionKind::kConstantSpeed;
  ImGui::EndDisabled();
  if (ps.predicts_constant_speed()) return;
  num(app, "Pred. max accel [m/s\xc2\xb2]", &ps.prediction.accel_mps2, 0, 5, "%.2f");
  num(app, "Pred. max brake [m/s\xc2\xb2]", &ps.prediction.decel_mps2, 0, 9, "%.2f");
}

}  // namespace

void panel_planner(AppState& app) {
  scenario::Scenario& s = app.draft;
  auto& p = s.planner.lattice;
  if (ImGui::CollapsingHeader("DMDP lattice", ImGuiTreeNodeFlags_DefaultOpen)) {
    // A new dt keeps the horizon in seconds (to the nearest whole number of steps).
    const double horizon_s = p.horizon_steps * p.dt_s;
    if (num(app, "Time step dt [s]", &p.dt_s, 0.05, 2, "%.3f") && p.dt_s > 0)
      p.horizon_steps = std::clamp(static_cast<int>(std::lround(horizon_s / p.dt_s)), 1, kMaxHorizonUi);
    num(app, "Jerk step dj [m/s\xc2\xb3]", &p.dj_mps3, 0.05, 2, "%.3f");
    num(app, "Max |jerk| [m/s\xc2\xb3]", &p.j_max_mps3, 0.1, 10, "%.2f");
    num(app, "Max |accel| [m/s\xc2\xb2]", &p.a_max_mps2, 0.1, 10, "%.2f");
    speed(app, "Speed cap", &p.v_cap_mps, 60);
    int_field(app, "Horizon [steps]", &p.horizon_steps, 1, kMaxHorizonUi);
    ImGui::TextDisabled("   horizon = %.1f s", p.horizon_steps * p.dt_s);
    num(app, "Decay gamma", &p.gamma, 0.5, 0.999, "%.3f");
    int mode = p.thinning.cell_m > 0 ? 1 : 0;
    if (choice(app, "Thinning", &mode, {"factor (position quanta)", "cell size (m)"})) {
      if (mode == 1 && p.thinning.cell_m <= 0) p.thinning.cell_m = 0.5;
      if (mode == 0) p.thinning.cell_m = 0;
    }
    if (mode == 1) num(app, "Cell size [m]", &p.thinning.cell_m, 0.01, 5, "%.2f");
    else int_field(app, "Thinning factor", &p.thinning.factor, 1, 4096);
    const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    int_field(app, "Threads", &p.threads, 1, std::max(hw, 2) * 2);
    int mib = static_cast<int>(p.memory_budget_bytes >> 20);
    if (int_field(app, "Memory budget [MiB]", &mib, 16, 65536))
      p.memory_budget_bytes = static_cast<std::size_t>(mib) << 20;
    num(app, "Control period [s]", &s.planner.control_period_s, 0.02, 1, "%.2f");
  }
  if (ImGui::CollapsingHeader("DMDP closed loop", ImGuiTreeNodeFlags_DefaultOpen))
    model_and_prediction(app, s.planner);
  // The estimate of the first plan (computed in the background before the simulations).
  ImGui::Separator();
  if (app.estimate && app.estimate->has_estimate) {
    const auto& e = app.estimate->estimate;
    ImGui::Text("Estimate: %lld states, %lld rows", static_cast<long long>(e.states),
                static_cast<long long>(e.rows));
    ImGui::Text("Memory: %.1f MiB of a %.0f MiB budget", static_cast<double>(e.bytes) / 1048576.0,
                static_cast<double>(e.budget_bytes) / 1048576.0);
    if (!e.status.ok()) {
      ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(190, 30, 30, 255));
      ImGui::TextWrapped("Refused (not planned): %s", e.status.message.c_str());
      ImGui::PopStyleColor();
    }
  } else if (!app.validation_error.empty()) {
    ImGui::TextDisabled("No estimate: the scenario is invalid.");
  } else {
    spinner(7 * app.ui_scale, app.theme().palette.blue);
    ImGui::SameLine();
    ImGui::TextUnformatted("estimating states and memory...");
  }
  ImGui::Separator();
  if (ImGui::CollapsingHeader("IDM baseline", ImGuiTreeNodeFlags_DefaultOpen)) {
    auto& i = s.idm;
    num(app, "Time gap T [s]", &i.time_gap_s, 0, 5, "%.2f");
    num(app, "Max accel a [m/s\xc2\xb2]", &i.max_accel_mps2, 0.05, 5, "%.2f");
    num(app, "Comfort decel b [m/s\xc2\xb2]", &i.comfort_decel_mps2, 0.05, 9, "%.2f");
    num(app, "Exponent delta", &i.delta, 0.5, 10, "%.1f");
    num(app, "Jam distance s0 [m]", &i.min_gap_m, 0, 20, "%.1f");
    num(app, "Max decel [m/s\xc2\xb2]", &i.max_decel_mps2, 0.5, 15, "%.1f");
  }
}

}  // namespace merge::gui::ui
