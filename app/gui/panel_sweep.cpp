// The Sweep tab: one numeric field over a range, the DMDP closed loop on every value in the
// background (sweep.hpp), a chosen metric plotted against the value as the points finish; a click
// on a point opens that variant (the field set to its value, one undo step).
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

#include "merge/scenario/scenario_io.hpp"
#include "render/plot_canvas.hpp"
#include "typed_number.hpp"
#include "ui_internal.hpp"

namespace merge::gui::ui {

namespace {

struct SweepMetric {
  const char* name;
  double (*of)(const SweepPoint&);
};
constexpr SweepMetric kMetrics[] = {
    {"merge time [s]", [](const SweepPoint& p) { return p.merge_time_s; }},
    {"min gap [m]", [](const SweepPoint& p) { return p.min_gap_m; }},
    {"RMS jerk [m/s\xc2\xb3]", [](const SweepPoint& p) { return p.rms_jerk_mps3; }},
    {"min TTC after the merge [s]", [](const SweepPoint& p) { return p.min_ttc_s; }},
    {"merged (1) or not (0)", [](const SweepPoint& p) { return p.merged ? 1.0 : 0.0; }},
};

// The unit of a field of the format, from its name's suffix (the sweep runs in those units).
std::string unit_of(const std::string& pointer) {
  static constexpr std::pair<const char*, const char*> kUnits[] = {
      {"_mps3", " [m/s\xc2\xb3]"}, {"_mps2", " [m/s\xc2\xb2]"}, {"_mps", " [m/s]"},
      {"_mib", " [MiB]"},          {"_m", " [m]"},                {"_s", " [s]"}};
  for (const auto& [suffix, unit] : kUnits) {
    const std::string s(suffix);
    if (pointer.size() > s.size() && pointer.compare(pointer.size() - s.size(), s.size(), s) == 0)
      return unit;
  }
  return "";
}

// How a field is shown: speeds (m/s in the file) in the UI's speed unit, the rest in the file's.
struct ShownUnit {
  double factor;     // shown = file value * factor
  std::string unit;  // " [km/h]", for axis labels and headings
  // A file value as a quantity in text: "36 km/h".
  std::string quantity(double file_value) const {
    const std::string plain = unit_of_label(unit);
    return fmt("%.4g", file_value * factor) + (plain.empty() ? "" : " " + plain);
  }
};
ShownUnit shown_unit(const AppState& app, const std::string& pointer) {
  const std::string u = unit_of(pointer);
  if (u != " [m/s]") return {1.0, u};
  const SpeedUnit su = speed_unit(app);
  return {su.factor, std::string(" [") + su.name + "]"};
}

// The field to sweep, from a list of every numeric field; choosing one proposes its value
// -/+ 50 % as the range, within what the scenario accepts (proposed_range).
void field_choice(AppState& app, const std::vector<FieldChoice>& fields) {
  SweepSpec& sp = app.sweep_spec;
  ImGui::TextUnformatted(sp.pointer.empty() ? "Field: choose one below" : ("Field: " + sp.label).c_str());
  const ImVec2 size(-1, ImGui::GetTextLineHeightWithSpacing() * 6.5f);
  if (!ImGui::BeginListBox("##sweep_fields", size)) return;
  for (const FieldChoice& f : fields) {
    const bool chosen = ImGui::Selectable(f.where.c_str(), f.pointer == sp.pointer);
    track(app, "sweep field:" + f.pointer);
    if (!chosen) continue;
    sp.pointer = f.pointer;
    sp.label = f.where;
    const SweepRange r = rounded_inward(proposed_range(app.doc.scenario, sp.pointer),
                                        shown_unit(app, sp.pointer).factor);
    sp.from = r.from;
    sp.to = r.to;
  }
  ImGui::EndListBox();
}

void range_and_run(AppState& app) {
  SweepSpec& sp = app.sweep_spec;
  const float w = ImGui::GetContentRegionAvail().x * 0.28f;
  const ShownUnit u = shown_unit(app, sp.pointer);  // typed in the unit shown, kept in the file's
  double from = sp.from * u.factor, to = sp.to * u.factor;
  const std::string unit = unit_of_label(u.unit);
  // "[from] to [to] Range [unit]", the label on the right as everywhere in the editor
  ImGui::SetNextItemWidth(w);
  if (typed_number(app, "##sweep from", &from, "%.3f", unit.c_str(), "Sweep from"))
    sp.from = from / u.factor;
  track(app, "Sweep from");
  ImGui::SameLine();
  ImGui::TextUnformatted("to");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(w);
  if (typed_number(app, "##sweep to", &to, "%.3f", unit.c_str(), "Sweep to"))
    sp.to = to / u.factor;
  track(app, "Sweep to");
  ImGui::SameLine();
  ImGui::Text("Range%s", u.unit.c_str());
  int_field(app, "Values", &sp.count, 2, kMaxSweepPoints);
  const bool running = app.sweep && !app.sweep->done();
  ImGui::BeginDisabled(sp.pointer.empty() && !running);
  if (running ? button(app, "Cancel sweep") : button(app, "Run sweep")) {
    if (running) {
      app.sweep->cancel();
    } else {
      sp.speeds_in_kmh = app.speeds_in_kmh;  // the refused values' messages in the UI's unit
      app.sweep = std::make_unique<SweepJob>(app.doc.scenario, sp);
      app.sweep_checked_generation = ~std::uint64_t{0};
    }
  }
  ImGui::EndDisabled();
  if (!app.sweep) return;
  ImGui::SameLine();
  const std::size_t n = app.sweep->points().size();
  ImGui::Text("%zu / %zu runs%s", n, sweep_values(app.sweep->spec()).size(),
              app.sweep->cancelled() ? " (cancelled)" : running ? "..." : " done");
}

// The document's own point, when it is the scenario swept or one of its variants and its result
// is complete: the swept field's value and the metrics of its DMDP run.
std::optional<SweepPoint> current_point(const AppState& app) {
  if (app.sweep_stale || !app.sweep_doc_value || !app.result || app.result->generation != app.generation ||
      !app.result->ok || !app.result->dmdp_metrics)
    return std::nullopt;
  return sweep_point_of(*app.sweep_doc_value, *app.result->dmdp_metrics);
}

// The points as a line (DMDP; unsafe ones marked), the document's own point as a diamond on a
// dashed line, and the click that opens a variant.
void sweep_plot(AppState& app, const std::vector<SweepPoint>& pts, const SweepMetric& m) {
  const float w = ImGui::GetContentRegionAvail().x;
  const ImVec2 p0 = ImGui::GetCursorScreenPos(), size(w, std::max(200.0f, w * 0.7f));
  ImGui::InvisibleButton("sweep_plot", size);
  track(app, "sweep_plot");
  const bool clicked = ImGui::IsItemClicked(ImGuiMouseButton_Left);
  render::PlotStyle st = plot_style(app, false);
  render::PlotCanvas c(ImGui::GetWindowDrawList(), p0, ImVec2(p0.x + size.x, p0.y + size.y), st);
  const std::string& label = app.sweep->spec().label;  // labels with a unit keep theirs
  const ShownUnit u = shown_unit(app, app.sweep->spec().pointer);
  c.set_x_label(label + (label.find('[') == std::string::npos ? u.unit : ""));
  c.set_y_label(std::string("DMDP ") + m.name);
  std::vector<double> xs, ys;
  render::DataBounds b;
  for (const auto& p : pts)
    if (p.error.empty() && std::isfinite(m.of(p))) {
      xs.push_back(p.value * u.factor);
      ys.push_back(m.of(p));
      b.add(p.value * u.factor, m.of(p));
    }
  const std::optional<SweepPoint> cur = current_point(app);
  const bool show_cur = cur && std::isfinite(m.of(*cur));
  if (show_cur) b.add(cur->value * u.factor, m.of(*cur));
  c.begin(b.fit(std::nullopt, std::nullopt, 0.05, 0.1));
  if (show_cur) c.vline(cur->value * u.factor, st.limit);
  render::SeriesStyle line = st.ego_dmdp;
  line.marker = render::Marker::kNone;  // the markers go on the data points themselves
  c.line(xs, ys, line);
  for (std::size_t i = 0; i < xs.size(); ++i)
    c.marker(xs[i], ys[i], render::Marker::kCircle, st.ego_dmdp.colour, 5.0f);
  for (const auto& p : pts)
    if (p.unsafe && std::isfinite(m.of(p)))
      c.marker(p.value * u.factor, m.of(p), st.unsafe.marker, st.unsafe.colour, st.unsafe.marker_px);
  if (show_cur) c.marker(cur->value * u.factor, m.of(*cur), render::Marker::kDiamond, app.theme().palette.black, 9.0f);
  const render::AxisMap map = c.map();
  c.end();
  app.plots["sweep"] = map;
  for (std::size_t i = 0; i < pts.size(); ++i) {  // each point, for scripts: "sweep point:I"
    if (!std::isfinite(m.of(pts[i]))) continue;
    const ImVec2 q = map.to_pixel(pts[i].value * u.factor, m.of(pts[i]));
    app.items["sweep point:" + std::to_string(i)] = {ImVec2(q.x - 2, q.y - 2), ImVec2(q.x + 2, q.y + 2),
                                                    app.frame};
  }
  if (show_cur) {
    const ImVec2 q = map.to_pixel(cur->value * u.factor, m.of(*cur));
    app.items["sweep current"] = {ImVec2(q.x - 2, q.y - 2), ImVec2(q.x + 2, q.y + 2), app.frame};
    ImGui::Text("Diamond: this scenario, %s = %s", app.sweep->spec().label.c_str(),
                u.quantity(cur->value).c_str());
    track(app, "sweep current note");
  }
  if (!clicked) return;
  for (const auto& p : pts) {  // the variant nearest the click, within 12 px
    const ImVec2 q = map.to_pixel(p.value * u.factor, m.of(p));
    const ImVec2 mp = ImGui::GetIO().MousePos;
    if (!std::isfinite(m.of(p)) || std::hypot(q.x - mp.x, q.y - mp.y) > 12 * app.ui_scale) continue;
    // The variant plotted: of the scenario swept, even if the document has changed since.
    const scenario::Scenario v = sweep_variant(app.sweep->base(), app.sweep->spec().pointer, p.value);
    apply_edit(app, [&](scenario::Scenario& s) { s = v; });
    app.status = "Opened the variant " + app.sweep->spec().label + " = " + u.quantity(p.value) +
                 (app.sweep_stale ? " of the scenario as it was swept" : "");
    break;
  }
}

// Says so when the document has changed since the sweep in more than the swept field (an edit,
// another file): the plot, and the variant a click opens, are of the scenario as it was swept.
// Checked once a document generation, with the document's value of the field (its own point).
void stale_sweep_note(AppState& app) {
  if (app.sweep_checked_generation != app.generation) {
    app.sweep_checked_generation = app.generation;
    app.sweep_stale = !is_variant_of(app.doc.scenario, app.sweep->base(), app.sweep->spec().pointer);
    const nlohmann::json j = scenario::scenario_to_json(app.doc.scenario);
    const nlohmann::json::json_pointer p(app.sweep->spec().pointer);
    app.sweep_doc_value.reset();
    if (j.contains(p) && j[p].is_number()) app.sweep_doc_value = j[p].get<double>();
  }
  if (!app.sweep_stale) return;
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.70f, 0.25f, 0.0f, 1.0f));
  ImGui::TextWrapped("The scenario has changed since this sweep: the plot, and the variant a click "
                     "opens, are of the scenario as it was swept. Run the sweep again for this one.");
  ImGui::PopStyleColor();
  track(app, "sweep stale note");
}

}  // namespace

void panel_sweep(AppState& app) {
  ImGui::TextWrapped("Sweep one field: the DMDP closed loop runs on every value in the background; "
                     "click a point to open that variant.");
  field_choice(app, numeric_fields(app.doc.scenario));
  range_and_run(app);
  ImGui::SetNextItemWidth(-1);
  const char* names[std::size(kMetrics)];
  for (std::size_t i = 0; i < std::size(kMetrics); ++i) names[i] = kMetrics[i].name;
  ImGui::Combo("##sweep_metric", &app.sweep_metric, names, static_cast<int>(std::size(kMetrics)));
  track(app, "Sweep metric");
  if (!app.sweep) return;
  stale_sweep_note(app);
  const std::vector<SweepPoint> pts = app.sweep->points();
  sweep_plot(app, pts, kMetrics[static_cast<std::size_t>(std::clamp(app.sweep_metric, 0, 4))]);
  const ShownUnit u = shown_unit(app, app.sweep->spec().pointer);
  for (const auto& p : pts)
    if (!p.error.empty())
      ImGui::TextWrapped("%s: %s", u.quantity(p.value).c_str(), p.error.c_str());
}

}  // namespace merge::gui::ui
