// Direct manipulation in the position-time and velocity figures: a press on a listed vehicle's
// line selects it (in the editor and every figure); a drag beyond a few pixels changes its initial
// position (position-time, 0.5 m steps) or speed (velocity, whole steps of the UI's unit: the
// initial speed, or, where a scripted change governs the line, that change's target speed) by the
// mouse's vertical motion in the axis's units (one undo step for the drag). A press elsewhere
// pans the figure as before.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "ui_internal.hpp"

namespace merge::gui::ui {

namespace {

constexpr float kGrabPx = 6.0f;

const std::vector<double>& track_of(const render::VehicleTrack& v, TrackQuantity q) {
  return q == TrackQuantity::kPosition ? v.l_m : v.v_mps;
}

// The track's value at t, linear between samples; NaN outside it or where the vehicle is absent.
double value_at(const render::VehicleTrack& v, TrackQuantity q, double t_s) {
  if (v.t_s.size() < 2 || t_s < v.t_s.front() || t_s > v.t_s.back()) return render::kNaN;
  return interp(v.t_s, track_of(v, q), t_s);
}

// The listed vehicle whose line passes within kGrabPx of the pixel m: the nearest, on a tie the
// one drawn on top (listed last); "" none.
std::string vehicle_under(const AppState& app, const render::FigureData& d, const render::AxisMap& map,
                          TrackQuantity q, ImVec2 m) {
  const double t = map.x_of(m.x);
  std::string best;
  float best_px = kGrabPx * app.ui_scale;
  for (const auto& v : d.vehicles) {
    if (v.run > 0 || vehicle_index(app.draft, v.id) < 0) continue;  // another run's traffic
    const double y = value_at(v, q, t);
    if (!std::isfinite(y)) continue;
    const float dy = std::abs(map.to_pixel(t, y).y - m.y);
    if (dy <= best_px) {
      best_px = dy;
      best = v.id;
    }
  }
  return best;
}

// The scripted change whose target speed the vehicle holds or approaches at t_s (the last one
// started by then), or -1 before any (the initial speed).
int governing_change(const scenario::Vehicle& veh, double t_s) {
  if (veh.behaviour.kind != scenario::BehaviourKind::kScripted) return -1;
  int last = -1;
  for (std::size_t i = 0; i < veh.behaviour.changes.size(); ++i)
    if (veh.behaviour.changes[i].t_s <= t_s) last = static_cast<int>(i);
  return last;
}

// The press: the vehicle under it is selected, the axes hold still while it is dragged (new
// plans would refit them).
void press(AppState& app, const render::FigureData& d, const render::AxisMap& map,
           render::FigureView& view, TrackQuantity q, ImVec2 m) {
  VehicleDrag& g = app.figure_drag;
  g = VehicleDrag{vehicle_under(app, d, map, q, m), m, 0, false, -1, map};
  const int k = vehicle_index(app.draft, g.id);
  if (k < 0) return;
  const scenario::Vehicle& veh = app.draft.vehicles[static_cast<std::size_t>(k)];
  app.selected_vehicle = k;
  app.scroll_to_selected = true;
  g.value0 = q == TrackQuantity::kPosition ? veh.l_m : veh.v_mps;
  if (q == TrackQuantity::kSpeed) {  // the speed that governs the line at the pressed time
    g.speed_change = governing_change(veh, map.x_of(m.x));
    if (g.speed_change >= 0) g.value0 = veh.behaviour.changes[static_cast<std::size_t>(g.speed_change)].v_mps;
  }
  app.figure_view_before = view;
  view.panels.assign(1, render::ViewLimits{map.x, map.y});
}

// The dragged value: 0.5 m steps, or whole steps of the UI's speed unit (never below 0), into
// the initial speed or the target speed of the scripted change `change`.
void apply_drag(AppState& app, scenario::Vehicle& veh, TrackQuantity q, int change, double value) {
  if (q == TrackQuantity::kPosition) {
    veh.l_m = std::round(value * 2) / 2;
    app.edit_note = "Moved " + veh.id;
    return;
  }
  const double f = speed_unit(app).factor;
  const double v = std::max(0.0, std::round(value * f) / f);
  auto& changes = veh.behaviour.changes;
  if (change >= 0 && change < static_cast<int>(changes.size())) {
    changes[static_cast<std::size_t>(change)].v_mps = v;
    app.edit_note = "Speed of " + veh.id + " from t = " + fmt("%.1f s", changes[static_cast<std::size_t>(change)].t_s);
  } else {
    veh.v_mps = v;
    app.edit_note = "Speed of " + veh.id;
  }
}

}  // namespace

bool edit_vehicle_figure(AppState& app, const render::FigureData& d, const render::AxisMap& map,
                         render::FigureView& view, bool pressed, bool active, TrackQuantity q) {
  VehicleDrag& g = app.figure_drag;
  const ImVec2 m = ImGui::GetIO().MousePos;
  if (pressed && map.inside(m)) press(app, d, map, view, q, m);
  if (!active && !g.id.empty()) {  // released: the view the user had
    view = app.figure_view_before;
    g.id.clear();
  }
  const int k = vehicle_index(app.draft, g.id);
  if (k < 0 || !ImGui::IsMouseDown(ImGuiMouseButton_Left)) return false;
  if (std::abs(m.y - g.press.y) > kDragSlopPx * app.ui_scale) g.moving = true;
  if (g.moving)
    apply_drag(app, app.draft.vehicles[static_cast<std::size_t>(k)], q, g.speed_change,
               g.value0 + g.map.y_of(m.y) - g.map.y_of(g.press.y));
  return true;
}

}  // namespace merge::gui::ui
