// Direct manipulation in the bird's-eye view: a click on a vehicle selects it (in the editor and
// in every figure), a drag beyond a few pixels moves it (its position in the scenario, by the
// mouse's motion, in 0.5 m steps; the whole drag is one undo step), Ctrl+wheel over it changes
// its speed by 1 km/h a notch.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "ui_internal.hpp"

namespace merge::gui::ui {

namespace {

// The listed vehicle under the pixel m (its box grown by a few px), or "".
std::string car_at(const AppState& app, ImVec2 m) {
  const float g = 4.0f * app.ui_scale;
  for (const auto& c : app.birdseye.cars)
    if (m.x >= c.min.x - g && m.x <= c.max.x + g && m.y >= c.min.y - g && m.y <= c.max.y + g &&
        vehicle_index(app.draft, c.id) >= 0)
      return c.id;
  return "";
}

void press(AppState& app, ImVec2 m) {
  BirdseyeState& b = app.birdseye;
  b.drag = VehicleDrag{};
  b.drag.id = car_at(app, m);
  b.drag.press = m;
  const int k = vehicle_index(app.draft, b.drag.id);
  if (k < 0) return;
  app.selected_vehicle = k;
  app.scroll_to_selected = true;
  b.drag.value0 = app.draft.vehicles[static_cast<std::size_t>(k)].l_m;
}

void drag(AppState& app, ImVec2 m) {
  BirdseyeState& b = app.birdseye;
  VehicleDrag& g = b.drag;
  const int k = vehicle_index(app.draft, g.id);
  if (k < 0) return;
  const float dx = m.x - g.press.x, dy = m.y - g.press.y;
  if (dx * dx + dy * dy > kDragSlopPx * kDragSlopPx * app.ui_scale * app.ui_scale) g.moving = true;
  if (!g.moving) return;
  const double l = g.value0 + static_cast<double>(dx) / std::max(1e-9, b.px_per_m);
  app.draft.vehicles[static_cast<std::size_t>(k)].l_m = std::round(l * 2) / 2;
  app.edit_note = "Moved " + g.id;
}

// While dragging, an outline shows the vehicle where the edited scenario puts it (the figures
// follow with the next plan). The box drawn is of the scenario the view shows, which is the
// edited one once a plan of the dragged value has arrived: the outline is offset by the
// difference of the two positions, not by the mouse's motion.
void draw_dragged(AppState& app) {
  const BirdseyeState& b = app.birdseye;
  const int k = vehicle_index(app.draft, b.drag.id);
  if (k < 0 || !b.drag.moving) return;
  for (const auto& c : b.cars) {
    if (c.id != b.drag.id || !std::isfinite(c.l0_m)) continue;
    const double l = app.draft.vehicles[static_cast<std::size_t>(k)].l_m;
    const auto dx = static_cast<float>((l - c.l0_m) * b.px_per_m);
    const ImVec2 p(c.min.x + dx, c.min.y), q(c.max.x + dx, c.max.y);
    ImGui::GetWindowDrawList()->AddRect(p, q, app.theme().palette.black, 2, 0, 2.5f * app.ui_scale);
    record_rect(app, "drag:" + c.id, p, q);
  }
}

}  // namespace

void edit_birdseye(AppState& app, bool hovered, bool active) {
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) press(app, io.MousePos);
  if (active && ImGui::IsMouseDown(ImGuiMouseButton_Left)) drag(app, io.MousePos);
  if (!active) app.birdseye.drag.id.clear();
  draw_dragged(app);
  if (hovered && io.KeyCtrl && io.MouseWheel != 0) {  // the speed of the vehicle under the mouse
    const int k = vehicle_index(app.draft, car_at(app, io.MousePos));
    if (k < 0) return;
    double& v = app.draft.vehicles[static_cast<std::size_t>(k)].v_mps;
    // A notch is one unit of the UI's speed unit, added to the speed as it is (80.4 km/h becomes
    // 81.4, not 81), kept to 1e-9 of the unit so that notches up and down come back to it.
    const double f = speed_unit(app).factor;
    v = std::max(0.0, std::round((v * f + io.MouseWheel) * 1e9) / 1e9 / f);
    app.selected_vehicle = k;
    app.edit_note = "Speed of " + app.draft.vehicles[static_cast<std::size_t>(k)].id;
  }
}

}  // namespace merge::gui::ui
