// Direct manipulation in the position-time figure: a press on a listed vehicle's line selects it
// (in the editor and every figure); a drag beyond a few pixels moves its initial position by the
// mouse's vertical motion in the axis's metres (0.5 m steps; one undo step for the drag). A press
// elsewhere pans the figure as before.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "ui_internal.hpp"

namespace merge::gui::ui {

namespace {

constexpr float kSlopPx = 5.0f, kGrabPx = 6.0f;

// l(t) of a track, linear between samples; NaN outside it or where the vehicle is absent.
double position_at(const render::VehicleTrack& v, double t_s) {
  if (v.t_s.size() < 2 || t_s < v.t_s.front() || t_s > v.t_s.back()) return render::kNaN;
  const auto it = std::upper_bound(v.t_s.begin(), v.t_s.end(), t_s);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(it - v.t_s.begin()), v.t_s.size() - 1);
  const double w = (t_s - v.t_s[i - 1]) / std::max(1e-12, v.t_s[i] - v.t_s[i - 1]);
  return v.l_m[i - 1] + w * (v.l_m[i] - v.l_m[i - 1]);
}

int vehicle_index(const scenario::Scenario& s, const std::string& id) {
  for (std::size_t i = 0; i < s.vehicles.size(); ++i)
    if (s.vehicles[i].id == id) return static_cast<int>(i);
  return -1;
}

// The listed vehicle whose line passes within kGrabPx of the pixel m, nearest first; "" none.
std::string vehicle_under(const AppState& app, const render::FigureData& d, const render::AxisMap& map,
                          ImVec2 m) {
  const double t = map.x_of(m.x);
  std::string best;
  float best_px = kGrabPx * app.ui_scale;
  for (const auto& v : d.vehicles) {
    if (v.run > 0 || vehicle_index(app.draft, v.id) < 0) continue;  // another run's traffic
    const double l = position_at(v, t);
    if (!std::isfinite(l)) continue;
    const float dy = std::abs(map.to_pixel(t, l).y - m.y);
    if (dy <= best_px) {
      best_px = dy;
      best = v.id;
    }
  }
  return best;
}

}  // namespace

bool edit_position_figure(AppState& app, const render::FigureData& d, const render::AxisMap& map,
                          render::FigureView& view, bool pressed, bool active) {
  VehicleDrag& g = app.figure_drag;
  const ImVec2 m = ImGui::GetIO().MousePos;
  if (pressed && map.inside(m)) {
    g = VehicleDrag{vehicle_under(app, d, map, m), m, 0, false, {}};
    const int k = vehicle_index(app.draft, g.id);
    if (k >= 0) {
      app.selected_vehicle = k;
      app.scroll_to_selected = true;
      g.l0_m = app.draft.vehicles[static_cast<std::size_t>(k)].l_m;
      // The axes hold still while the vehicle is dragged (new plans would refit them).
      g.view_before = view;
      view.panels.assign(1, render::ViewLimits{map.x, map.y});
    }
  }
  if (!active && !g.id.empty()) {  // released: the view the user had
    view = g.view_before;
    g.id.clear();
  }
  const int k = vehicle_index(app.draft, g.id);
  if (k < 0 || !ImGui::IsMouseDown(ImGuiMouseButton_Left)) return false;
  if (std::abs(m.y - g.press.y) > kSlopPx * app.ui_scale) g.moving = true;
  if (g.moving) {
    const double l = g.l0_m + map.y_of(m.y) - map.y_of(g.press.y);
    app.draft.vehicles[static_cast<std::size_t>(k)].l_m = std::round(l * 2) / 2;
    app.edit_note = "Moved " + g.id;
  }
  return true;
}

}  // namespace merge::gui::ui
