// The editor's value widgets: a slider and a typed field for each quantity.
//
// Edit semantics, as in every editor:
//  - a slider applies while it is dragged (one undo step for the whole drag);
//  - a typed field applies its value on Enter, Tab or a click elsewhere (one undo step for the
//    committed field); while it is being typed the document keeps its value, so that Ctrl+Z is
//    the field's own (character) undo and nothing is planned from a half-typed number; Escape
//    drops the typing;
//  - the field named by a validation error is outlined in red (field_labels.hpp).
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "field_labels.hpp"
#include "typed_number.hpp"
#include "ui_internal.hpp"

namespace merge::gui::ui {

namespace {

std::string visible(const char* label) {
  std::string s(label);
  const auto p = s.find("##");
  return p == std::string::npos ? s : s.substr(0, p);
}



// The widths of a row: slider, typed field (the label takes the remaining 40 %).
struct RowWidths {
  float slider, input, spacing;
};
RowWidths row_widths() {
  const float w = ImGui::GetContentRegionAvail().x;
  const float sp = ImGui::GetStyle().ItemInnerSpacing.x;
  const float lw = w * 0.40f;
  const float sw = (w - lw) * 0.58f;
  return {sw, w - lw - sw - 2 * sp, sp};
}

// Keeps the typed text of the active field between frames; returns the value to show.
template <typename T>
T typing_value(const AppState& app, ImGuiID id, T shown) {
  return app.typing.id == id ? static_cast<T>(app.typing.value) : shown;
}

// A typed integer: true (and *v set) in the frame its field is committed with a new value.
template <typename T>
bool typed(AppState& app, const char* id, ImGuiDataType type, T* v, const char* f) {
  const ImGuiID iid = ImGui::GetID(id);
  T buf = typing_value(app, iid, *v);
  ImGui::InputScalar(id, type, &buf, nullptr, nullptr, f);
  if (ImGui::IsItemActive()) {
    app.typing.id = iid;
    app.typing.value = static_cast<double>(buf);
  } else if (app.typing.id == iid) {
    app.typing = {};
  }
  if (!ImGui::IsItemDeactivatedAfterEdit()) return false;
  if (!std::isfinite(static_cast<double>(buf)) || buf == *v) return false;
  *v = buf;
  app.own_undo_step = true;
  return true;
}

// A typed decimal number in `unit` (typed_number.hpp): true (and *v set) in the frame its field
// is committed with a new value. Text that is not such a number is refused in the status bar,
// naming the field (`name`), and the field shows the value again; committing the text shown
// unchanged changes nothing (not even by the rounding of the format).
bool typed_decimal(AppState& app, const char* id, double* v, const char* f, const std::string& unit,
                   const std::string& name) {
  const ImGuiID iid = ImGui::GetID(id);
  const std::string shown = fmt(f, *v);
  std::string buf = app.typing_text.first == iid ? app.typing_text.second : shown;
  ImGui::InputText(id, &buf, ImGuiInputTextFlags_AutoSelectAll);
  if (ImGui::IsItemActive()) app.typing_text = {iid, buf};
  else if (app.typing_text.first == iid) app.typing_text = {};
  if (!ImGui::IsItemDeactivatedAfterEdit() || buf == shown) return false;
  const TypedNumber r = read_typed_number(buf, unit);
  if (!r.ok) {
    app.status = name + ": " + r.why + "; kept " + shown;
    return false;
  }
  if (r.value == *v) return false;
  *v = r.value;
  app.own_undo_step = true;
  return true;
}

}  // namespace

void mark_error(AppState& app, const std::string& name, ImVec2 min) {
  if (!is_error_field(app, name)) return;
  const ImVec2 max(ImGui::GetItemRectMax().x, ImGui::GetItemRectMax().y);
  ImGui::GetWindowDrawList()->AddRect(ImVec2(min.x - 2, min.y - 2), ImVec2(max.x + 2, max.y + 2),
                                      IM_COL32(210, 30, 30, 255), 3.0f, 0, 2.0f * app.ui_scale);
  if (ImGui::IsMouseHoveringRect(min, max))
    ImGui::SetTooltip("%s", shown_reason(app.field_error, app.speeds_in_kmh).c_str());
  if (app.field_error.scroll_to) {
    ImGui::SetScrollHereY(0.5f);
    app.field_error.scroll_to = false;
  }
}

bool is_error_field(const AppState& app, const std::string& name) {
  const FieldError& e = app.field_error;
  return !e.label.empty() && e.label == name && e.vehicle == app.field_scope.vehicle &&
         e.change == app.field_scope.change;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  std::string out = b;
  // A value that rounds to zero is printed without its sign ("a = 0.00", not "-0.00").
  for (std::size_t i = out.find('-'); i != std::string::npos; i = out.find('-', i + 1)) {
    std::size_t e = i + 1;
    while (e < out.size() && (out[e] == '0' || out[e] == '.')) ++e;
    const bool digits_follow = e < out.size() && out[e] >= '1' && out[e] <= '9';
    if (e > i + 1 && out[i + 1] == '0' && !digits_follow) out.erase(i, 1);
  }
  return out;
}

bool num(AppState& app, const char* label, double* v, double lo, double hi, const char* f,
         double factor) {
  ImGui::PushID(label);
  const RowWidths w = row_widths();
  const ImVec2 start = ImGui::GetCursorScreenPos();
  double shown = *v * factor;
  const double slo = lo * factor, shi = hi * factor;
  ImGui::SetNextItemWidth(w.slider);
  bool ch = ImGui::SliderScalar("##s", ImGuiDataType_Double, &shown, &slo, &shi, f,
                                ImGuiSliderFlags_NoInput);
  track(app, label);
  ImGui::SameLine(0, w.spacing);
  ImGui::SetNextItemWidth(w.input);
  ch |= typed_decimal(app, "##i", &shown, f, unit_of_label(label), visible(label));
  track(app, std::string(label) + "/input");
  ImGui::SameLine(0, w.spacing);
  ImGui::TextUnformatted(visible(label).c_str());
  mark_error(app, visible(label), start);
  ImGui::PopID();
  if (ch && std::isfinite(shown)) *v = shown / factor;
  return ch;
}

bool speed(AppState& app, const char* label, double* v_mps, double hi_mps) {
  ImGui::PushID(label);
  const RowWidths w = row_widths();
  const ImVec2 start = ImGui::GetCursorScreenPos();
  const SpeedUnit u = speed_unit(app);  // one unit for the whole UI (View menu)
  double slider = *v_mps * u.factor, field = slider;
  const double lo = 0, hi = hi_mps * u.factor;
  ImGui::SetNextItemWidth(w.slider);
  const bool a = ImGui::SliderScalar("##slider", ImGuiDataType_Double, &slider, &lo, &hi,
                                     u.slider_format, ImGuiSliderFlags_NoInput);
  track(app, label);
  ImGui::SameLine(0, w.spacing);
  ImGui::SetNextItemWidth(w.input);
  const bool b = typed_decimal(app, "##field", &field, u.field_format, u.name, visible(label));
  track(app, std::string(label) + "/input");
  ImGui::SameLine(0, w.spacing);
  ImGui::TextUnformatted(visible(label).c_str());
  mark_error(app, visible(label), start);
  ImGui::PopID();
  if (a && std::isfinite(slider)) *v_mps = std::max(0.0, slider / u.factor);
  if (b && std::isfinite(field)) *v_mps = std::max(0.0, field / u.factor);
  return a || b;
}

SpeedUnit speed_unit(const AppState& app) {
  if (app.speeds_in_kmh) return {kKmhPerMps, "km/h", "%.1f km/h", "%.1f km/h"};
  return {1.0, "m/s", "%.2f m/s", "%.2f m/s"};
}

bool int_field(AppState& app, const char* label, int* v, int lo, int hi) {
  ImGui::PushID(label);
  const RowWidths w = row_widths();
  const ImVec2 start = ImGui::GetCursorScreenPos();
  ImGui::SetNextItemWidth(w.slider);
  bool ch = ImGui::SliderInt("##s", v, lo, hi, "%d", ImGuiSliderFlags_NoInput);
  track(app, label);
  ImGui::SameLine(0, w.spacing);
  ImGui::SetNextItemWidth(w.input);
  ch |= typed(app, "##i", ImGuiDataType_S32, v, "%d");
  track(app, std::string(label) + "/input");
  ImGui::SameLine(0, w.spacing);
  ImGui::TextUnformatted(visible(label).c_str());
  mark_error(app, visible(label), start);
  ImGui::PopID();
  *v = std::clamp(*v, lo, hi);
  return ch;
}

bool typed_number(AppState& app, const char* id, double* v, const char* f, const char* unit,
                  const char* name) {
  std::string shown_name = name != nullptr ? name : visible(id);
  if (name == nullptr) shown_name.erase(0, shown_name.find_first_not_of('#'));  // "##l" -> "l"
  return typed_decimal(app, id, v, f, unit, shown_name);
}

bool typed_integer(AppState& app, const char* id, std::int64_t* v) {
  return typed(app, id, ImGuiDataType_S64, v, "%lld");
}

bool text_field(AppState& app, const char* name, const char* label, std::string* text,
                const char* hint) {
  const ImGuiID iid = ImGui::GetID(label);
  std::string buf = app.typing_text.first == iid ? app.typing_text.second : *text;
  const ImVec2 start = ImGui::GetCursorScreenPos();
  if (hint != nullptr) ImGui::InputTextWithHint(label, hint, &buf);
  else ImGui::InputText(label, &buf);
  if (ImGui::IsItemActive()) app.typing_text = {iid, buf};
  else if (app.typing_text.first == iid) app.typing_text = {};
  track(app, name);
  mark_error(app, name, start);
  if (!ImGui::IsItemDeactivatedAfterEdit() || buf == *text) return false;
  *text = buf;
  app.own_undo_step = true;
  return true;
}

bool choice(AppState& app, const char* label, int* index, std::initializer_list<const char*> options) {
  const int n = static_cast<int>(options.size());
  const char* shown = *index >= 0 && *index < n ? options.begin()[*index] : "";
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.6f);
  bool changed = false;
  const bool open = ImGui::BeginCombo(label, shown);
  track(app, label);
  if (!open) return false;
  for (int i = 0; i < n; ++i) {
    const char* option = options.begin()[i];
    if (ImGui::Selectable(option, i == *index) && i != *index) {
      *index = i;
      changed = true;
    }
    track(app, std::string(label) + ":" + option);
  }
  ImGui::EndCombo();
  return changed;
}

bool button(AppState& app, const char* label, ImVec2 size) {
  const bool r = ImGui::Button(label, size);
  track(app, label);
  return r;
}

}  // namespace merge::gui::ui
