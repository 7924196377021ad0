// The views: interactive figures, the bird's-eye view, playback, metrics, presentation mode.
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <limits>

#include "analysis/figure_data_builder.hpp"
#include "merge/sim/simulator.hpp"
#include "render/plot_canvas.hpp"
#include "ui_internal.hpp"

namespace merge::gui::ui {

namespace fs = std::filesystem;

double interp(const std::vector<double>& ts, const std::vector<double>& ys, double t) {
  if (ts.empty() || ys.size() != ts.size()) return render::kNaN;
  if (t <= ts.front()) return ys.front();
  if (t >= ts.back()) return ys.back();
  const auto it = std::upper_bound(ts.begin(), ts.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - ts.begin());
  const double w = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
  return ys[i - 1] + w * (ys[i] - ys[i - 1]);
}

void record_rect(AppState& app, const std::string& name, ImVec2 min, ImVec2 max) {
  app.items[name] = {min, max, app.frame, ImGui::GetWindowDrawList()->GetClipRectMin(),
                     ImGui::GetWindowDrawList()->GetClipRectMax()};
}

int vehicle_index(const scenario::Scenario& s, const std::string& id) {
  for (std::size_t i = 0; i < s.vehicles.size(); ++i)
    if (s.vehicles[i].id == id) return static_cast<int>(i);
  return -1;
}

namespace {
using render::FigureKind;

bool time_axis(FigureKind k) {
  return k == FigureKind::kPositionTime || k == FigureKind::kVelocityTime ||
         k == FigureKind::kAccelJerk || k == FigureKind::kCalcTime;
}

struct Units {
  const char *x, *y;
};
Units units(FigureKind k, std::size_t panel) {
  switch (k) {
    case FigureKind::kPositionTime: return {"s", "m"};
    case FigureKind::kVelocityTime: return {"s", "m/s"};
    case FigureKind::kVelocityPosition: return {"m", "m/s"};
    case FigureKind::kAccelJerk: return panel == 0 ? Units{"s", "m/s\xc2\xb2"} : Units{"s", "m/s\xc2\xb3"};
    case FigureKind::kValueMap: return {"s", "m"};
    case FigureKind::kCalcTime: return {"s", "ms"};
  }
  return {"", ""};
}
}  // namespace

render::PlotStyle plot_style(const AppState& app, bool large) {
  render::PlotStyle st = app.theme();
  st.fonts = large ? app.fonts.plot_large : app.fonts.plot;
  st.scale = st.fonts.label_px / 20.0f;
  const SpeedUnit u = speed_unit(app);  // speed axes in the UI's unit
  st.speed_scale = u.factor;
  st.speed_unit = u.name;
  return st;
}

const PlanOutcome* shown(const AppState& app) {
  if (app.live && !app.live->figures.egos.empty()) return &*app.live;
  if (!app.result || app.result->figures.egos.empty()) return nullptr;
  return &*app.result;
}

const render::FigureData* figures(const AppState& app) {
  const PlanOutcome* o = shown(app);
  return o != nullptr ? &o->figures : nullptr;
}

std::string stale_badge(const AppState& app) {
  const PlanOutcome* o = shown(app);
  if (o == nullptr) return "";
  if (o->preview) return "first plan; simulating...";
  if (o->partial) return "simulating...";
  if (app.cancelled) return "cancelled: last complete result";
  if (o->generation != app.generation) return o->ok ? "re-planning..." : "stale: see the status bar";
  return o->ok ? "" : "stale: see the status bar";
}

double play_end(const AppState& app) {
  const auto* d = figures(app);
  double end = 0;
  if (d != nullptr)
    for (const auto& e : d->egos)
      if (!e.t_s.empty()) end = std::max(end, e.t_s.back());
  return end;
}

void spinner(float r, std::uint32_t colour) {
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float h = ImGui::GetTextLineHeight();
  ImGui::Dummy(ImVec2(2 * r + 2, h));
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 c(p.x + r + 1, p.y + h * 0.5f);
  const float t = static_cast<float>(ImGui::GetTime()) * 6.0f;
  dl->PathClear();
  for (int i = 0; i <= 16; ++i) {
    const float a = t + static_cast<float>(i) / 16.0f * 4.5f;
    dl->PathLineTo(ImVec2(c.x + std::cos(a) * r, c.y + std::sin(a) * r));
  }
  dl->PathStroke(colour, 0, 2.5f);
}

// ---- Figures -----------------------------------------------------------------------------------

namespace {

// A box drawn in a view [px].
struct Box {
  ImVec2 min, max;
  bool overlaps(const Box& o) const {
    return min.x < o.max.x && o.min.x < max.x && min.y < o.max.y && o.min.y < max.y;
  }
};

// "re-planning...", "simulating...": a view whose result is not the current edit's complete one.
// The badge's box ends at `top_right`; returns the box.
Box draw_badge_text(ImDrawList* dl, ImVec2 top_right, const std::string& msg) {
  const ImVec2 ts = ImGui::CalcTextSize(msg.c_str());
  const ImVec2 a(top_right.x - ts.x - 10, top_right.y);
  const ImVec2 b(top_right.x, a.y + ts.y + 6);
  dl->AddRectFilled(a, b, IM_COL32(255, 240, 200, 230), 3);
  // render's draw_text, so that an SVG of the figure has the badge's text too
  render::draw_text(dl, ImGui::GetFont(), ImGui::GetFontSize(), ImVec2(a.x + 5, a.y + 3),
                    IM_COL32(120, 60, 0, 255), msg);
  return {a, b};
}

// A figure's badge: inside its (first) plot area, at the top right, clear of the title and the
// legend.
void draw_badge(const AppState& app, ImDrawList* dl, const render::FigureLayout& layout, ImVec2 p1) {
  const std::string msg = stale_badge(app);
  if (msg.empty()) return;
  const ImVec2 corner = layout.panels.empty() ? ImVec2(p1.x - 4, 4)
                                              : ImVec2(layout.panels[0].max.x - 4,
                                                       layout.panels[0].min.y + 4);
  draw_badge_text(dl, corner, msg);
}

// The playback time as a vertical line in every panel.
void draw_time_line(const AppState& app, FigureKind k, ImDrawList* dl,
                    const render::FigureLayout& layout, const render::PlotStyle& st) {
  if (!time_axis(k)) return;
  for (const auto& m : layout.panels) {
    const float x = m.to_pixel(app.play.t_s, 0).x;
    if (x >= m.min.x && x <= m.max.x)
      dl->AddLine(ImVec2(x, m.min.y), ImVec2(x, m.max.y),
                  render::with_alpha(st.palette.bluish_green, 200), 2.0f * st.scale);
  }
}

// The value map's V under the cursor at (t since the plan, l): the best over acceleration, speed
// and the cells the pixel covers, l -/+ half_px_m (a cell can be smaller than a pixel: the
// readout is what the pixel shows).
std::string value_under(const render::ValueMap& m, double t_s, double l_m, double half_px_m) {
  const render::HeatGrid g = render::value_grid(m, 1 << 24);  // one row a cell: exact values
  const int i = static_cast<int>(std::floor((t_s - g.x0) / g.dx));
  const int j_lo = static_cast<int>(std::floor((l_m - half_px_m - g.y0) / g.dy));
  const int j_hi = static_cast<int>(std::floor((l_m + half_px_m - g.y0) / g.dy));
  if (i < 0 || j_hi < 0 || i >= g.nx || j_lo >= g.ny) return "outside the plan";
  double v = render::kNaN;
  for (int j = std::max(0, j_lo); j <= std::min(g.ny - 1, j_hi); ++j) {
    const double c = g.value[static_cast<std::size_t>(j) * static_cast<std::size_t>(g.nx) +
                             static_cast<std::size_t>(i)];
    if (std::isfinite(c) && !(c <= v)) v = c;
  }
  return std::isfinite(v) ? fmt("V = %.4g (best over a, v)", v) : "not reachable";
}

// The values under the cursor (x, y of the panel; each ego at that time, or the limit there),
// speeds in the UI's unit su.
std::string hover_text(FigureKind k, std::size_t panel, const render::FigureData& d, double x,
                       double y, double y_per_px, const SpeedUnit& su) {
  const Units u = units(k, panel);
  const bool speed_y = std::string(u.y) == "m/s";
  std::string tip = fmt("x = %.2f ", x) + u.x + (speed_y ? fmt(",  y = %.2f ", y * su.factor) + su.name
                                                         : fmt(",  y = %.2f ", y) + u.y);
  if (time_axis(k) && k != FigureKind::kCalcTime) {
    for (const auto& e : d.egos) {
      tip += "\n" + e.planner + fmt(" at t = %.2f s: ", x);
      tip += fmt("l = %.1f m, ", interp(e.t_s, e.l_m, x));
      const double v = interp(e.t_s, e.v_mps, x);
      tip += fmt("v = %.1f ", v * su.factor) + su.name +
             fmt(", a = %.2f m/s\xc2\xb2", interp(e.t_s, e.a_mps2, x));
    }
  } else if (k == FigureKind::kVelocityPosition) {
    tip += fmt("\nv_max(l) = %.1f ", render::speed_limit_at(d.speed_limit, x) * su.factor) + su.name;
  } else if (k == FigureKind::kValueMap && d.has_value_map) {
    tip += "\n" + value_under(d.value_map, x, y, 0.5 * y_per_px);
  }
  return tip + "\nwheel: zoom, drag: pan, double-click: reset";
}

// Hover readout, wheel zoom around the cursor (shift: x only, ctrl: y only), double-click reset.
// Returns the readout shown.
std::string hover_and_zoom(FigureKind k, const render::FigureData& d, const render::AxisMap& m,
                           std::size_t panel, render::FigureView& view, const SpeedUnit& su) {
  const ImGuiIO& io = ImGui::GetIO();
  const double x = m.x_of(io.MousePos.x), y = m.y_of(io.MousePos.y);
  const double y_per_px = m.y.span() / std::max(1.0f, m.max.y - m.min.y);
  const std::string tip = hover_text(k, panel, d, x, y, y_per_px, su);
  ImGui::SetTooltip("%s", tip.c_str());
  if (io.MouseWheel != 0) {
    const double f = std::pow(0.85, static_cast<double>(io.MouseWheel));
    render::ViewLimits& v = view.panels[panel];
    if (!io.KeyCtrl) v.x = render::Range{x - (x - m.x.lo) * f, x + (m.x.hi - x) * f};
    if (!io.KeyShift) v.y = render::Range{y - (y - m.y.lo) * f, y + (m.y.hi - y) * f};
  }
  if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) view.panels.assign(view.panels.size(), {});
  return tip;
}

// Drag to pan; stacked panels share the time axis.
void pan(const render::AxisMap& m, std::size_t panel, render::FigureView& view) {
  const ImGuiIO& io = ImGui::GetIO();
  if ((io.MouseDelta.x == 0 && io.MouseDelta.y == 0) || !ImGui::IsMouseDragging(0, 2.0f)) return;
  const double dx = io.MouseDelta.x * m.x.span() / std::max(1.0f, m.max.x - m.min.x);
  const double dy = io.MouseDelta.y * m.y.span() / std::max(1.0f, m.max.y - m.min.y);
  render::ViewLimits& v = view.panels[panel];
  v.x = render::Range{m.x.lo - dx, m.x.hi - dx};
  v.y = render::Range{m.y.lo + dy, m.y.hi + dy};
  for (auto& o : view.panels) o.x = v.x;
}

}  // namespace

void draw_placeholder(ImDrawList* dl, ImVec2 p0, ImVec2 p1, const char* msg) {
  dl->AddRectFilled(p0, p1, IM_COL32(255, 255, 255, 255));
  const ImVec2 ts = ImGui::CalcTextSize(msg);
  // render's draw_text, so that an SVG of the figure has the text too
  render::draw_text(dl, ImGui::GetFont(), ImGui::GetFontSize(),
                    ImVec2((p0.x + p1.x - ts.x) / 2, (p0.y + p1.y - ts.y) / 2),
                    IM_COL32(90, 90, 90, 255), msg);
}

void draw_figure_overlays(const AppState& app, FigureKind k, ImDrawList* dl,
                          const render::FigureLayout& layout, const render::PlotStyle& st,
                          ImVec2 /*p0*/, ImVec2 p1, bool current) {
  draw_time_line(app, k, dl, layout, st);
  if (current) draw_badge(app, dl, layout, p1);  // the badge is about the current result
}

namespace {

// One figure: data d drawn at the limits `drawn` (the user's view, or limits two panes share),
// hover, zoom and pan written to the view app.views[id]; `pane` names the drawn item (scripts,
// app.plots). `editable`: a press on a vehicle's line edits the document (the editor's own
// position-time and velocity figures).
void figure_pane(AppState& app, FigureKind k, const std::string& id, const std::string& pane,
                 ImVec2 size, bool large, const render::FigureData* d,
                 const render::FigureView& drawn, bool editable) {
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton(pane.c_str(), size);
  track(app, pane);
  const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
  const bool pressed = ImGui::IsItemClicked(ImGuiMouseButton_Left);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  if (d == nullptr || !render::figure_available(k, *d)) {
    const bool computing = d != nullptr && editable && k == FigureKind::kValueMap &&
                           shown(app) != nullptr && shown(app)->value_map_pending;
    draw_placeholder(dl, p0, p1, d == nullptr ? "No plan yet: see the status bar"
                                 : computing  ? "Computing the value map..."
                                              : "Not available for this run");
    return;
  }
  const render::PlotStyle st = plot_style(app, large);
  const render::FigureLayout layout = render::plot_figure(k, dl, p0, p1, *d, st, drawn);
  if (layout.panels.empty()) return;
  app.plots[pane] = layout.panels[0];
  for (std::size_t i = 1; i < layout.panels.size(); ++i)
    app.plots[pane + "/" + std::to_string(i)] = layout.panels[i];
  draw_figure_overlays(app, k, dl, layout, st, p0, p1, editable);
  // Which panel the mouse is over; while the figure is held, the panel pressed, wherever the
  // mouse has gone since (or the figure, when the banner above it grows).
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  std::size_t pi = layout.panels.size();
  for (std::size_t i = 0; i < layout.panels.size(); ++i)
    if (layout.panels[i].inside(mouse)) pi = i;
  if (pressed) app.figure_pressed_panel = pi;
  else if (active) pi = app.figure_pressed_panel;
  render::FigureView& view = app.views[id];
  if (view.panels.size() < layout.panels.size()) view.panels.resize(layout.panels.size());
  if (pi >= layout.panels.size()) return;
  if (hovered && layout.panels[pi].inside(mouse))
    app.hover_text = hover_and_zoom(k, *d, layout.panels[pi], pi, view, speed_unit(app));
  // In the editor's position-time and velocity figures a press on a vehicle's line edits it.
  bool moves = false;
  if (editable && !large && (k == FigureKind::kPositionTime || k == FigureKind::kVelocityTime))
    moves = edit_vehicle_figure(app, *d, layout.panels[pi], view, pressed, active,
                                k == FigureKind::kPositionTime ? TrackQuantity::kPosition
                                                               : TrackQuantity::kSpeed);
  if (active && !moves) pan(layout.panels[pi], pi, view);
}

// The figure data of both panes in one, to fit axes that show both: the current data with A's
// egos and vehicles added.
render::FigureData both_results(const render::FigureData& now, const render::FigureData& a) {
  render::FigureData u = now;
  u.egos.insert(u.egos.end(), a.egos.begin(), a.egos.end());
  u.vehicles.insert(u.vehicles.end(), a.vehicles.begin(), a.vehicles.end());
  return u;
}

// The figure laid out unseen (a scratch draw list): its panels' limits and pixels.
render::FigureLayout layout_unseen(const AppState& app, FigureKind k, const render::FigureData& d,
                                   ImVec2 size, const render::FigureView& view) {
  ImDrawList scratch(ImGui::GetDrawListSharedData());
  scratch._ResetForNewFrame();
  scratch.PushClipRectFullScreen();
  scratch.PushTextureID(ImGui::GetIO().Fonts->TexID);
  return render::plot_figure(k, &scratch, ImVec2(0, 0), size, d, plot_style(app, false), view);
}

// The limits both panes draw at: the user's view where set, else what fits both results.
render::FigureView shared_limits(const AppState& app, FigureKind k, const render::FigureData& now,
                                 const render::FigureData& a, ImVec2 size,
                                 const render::FigureView& view) {
  const render::FigureLayout fit = layout_unseen(app, k, both_results(now, a), size, view);
  render::FigureView limits = view;
  limits.panels.resize(fit.panels.size());
  for (std::size_t i = 0; i < fit.panels.size(); ++i)
    limits.panels[i] = {fit.panels[i].x, fit.panels[i].y};
  return limits;
}

// [px] the size of a figure's panels together: the widest, from the top of the first to the
// bottom of the last.
ImVec2 panels_size(const render::FigureLayout& l) {
  if (l.panels.empty()) return ImVec2(0, 0);
  float w = 0;
  for (const auto& m : l.panels) w = std::max(w, m.max.x - m.min.x);
  return ImVec2(w, l.panels.back().max.y - l.panels.front().min.y);
}

// The title line of A's pane (`pinned`) or of the current one.
std::string pane_title(const AppState& app, bool pinned) {
  if (pinned) return "A: " + app.pin.source;
  return "Current: " + (app.doc.path.empty() ? std::string("untitled")
                                             : fs::path(app.doc.path).filename().string());
}

}  // namespace

SideBySide side_by_side_layout(const AppState& app, FigureKind k, const std::string& id,
                               ImVec2 avail) {
  SideBySide l;
  l.title_a = pane_title(app, true);
  l.title_now = pane_title(app, false);
  const auto v = app.views.find(id);
  l.limits = v != app.views.end() ? v->second : render::FigureView{};
  l.gap_px = 8.0f * app.ui_scale;
  l.title_px = ImGui::GetTextLineHeightWithSpacing();
  const ImVec2 size(std::max(1.0f, (avail.x - l.gap_px) / 2), std::max(1.0f, avail.y - l.title_px));
  l.size_a = l.size_now = size;
  const render::FigureData* now = figures(app);
  const render::FigureData& a = app.pin.a;
  if (now != nullptr && render::figure_available(k, *now) && render::figure_available(k, a)) {
    l.limits = shared_limits(app, k, *now, a, size, l.limits);
    const ImVec2 pa = panels_size(layout_unseen(app, k, a, size, l.limits));
    const ImVec2 pn = panels_size(layout_unseen(app, k, *now, size, l.limits));
    const ImVec2 common(std::min(pa.x, pn.x), std::min(pa.y, pn.y));
    l.size_a = ImVec2(size.x - (pa.x - common.x), size.y - (pa.y - common.y));
    l.size_now = ImVec2(size.x - (pn.x - common.x), size.y - (pn.y - common.y));
  }
  // after A's pane or its title, whichever is wider
  l.x_now_px = std::max(l.size_a.x, ImGui::CalcTextSize(l.title_a.c_str()).x) + l.gap_px;
  return l;
}

namespace {

// Side by side: A (pinned) on the left, the current result on the right, on the same axes and
// plot areas of the same size (the pane whose legend takes less room is made smaller by as
// much); one view (zoom and pan in either pane move both).
void side_by_side_figure(AppState& app, FigureKind k, const std::string& id, ImVec2 avail) {
  const SideBySide l = side_by_side_layout(app, k, id, avail);
  const ImVec2 top = ImGui::GetCursorScreenPos();
  ImGui::BeginGroup();
  ImGui::TextUnformatted(l.title_a.c_str());
  figure_pane(app, k, id, id + ":A", l.size_a, false, &app.pin.a, l.limits, false);
  ImGui::EndGroup();
  ImGui::SetCursorScreenPos(ImVec2(top.x + l.x_now_px, top.y));
  ImGui::BeginGroup();
  ImGui::TextUnformatted(l.title_now.c_str());
  figure_pane(app, k, id, id, l.size_now, false, figures(app), l.limits, true);
  ImGui::EndGroup();
  auto& both = app.items[id + ":panes"];  // what Export PNG writes
  both.min = top;
  both.max = ImVec2(top.x + avail.x, top.y + avail.y);
  both.frame = app.frame;
}

}  // namespace

void interactive_figure(AppState& app, FigureKind k, const std::string& id, ImVec2 size,
                        bool large) {
  figure_pane(app, k, id, id, size, large, display_figures(app), app.views[id], true);
}

void view_figures(AppState& app) {
  static const char* kTabs[] = {"Position-time", "Velocity",   "Speed limit v(l)",
                                "Accel & jerk",  "Value map",  "Calc time"};
  if (ImGui::BeginTabBar("##figures")) {
    for (int i = 0; i < 7; ++i) {
      const char* name = i < 6 ? kTabs[i] : "Metrics";
      const bool open = ImGui::BeginTabItem(name);
      track(app, std::string("tab:") + name);
      if (!open) continue;
      app.figure_tab = i;
      if (i == kValueMapTab) want_value_map(app);
      if (i == 6) {
        view_metrics(app);
      } else {
        const std::string id = std::string("figure:") + render::figure_name(render::kAllFigures[i]);
        {  // the editor's selected vehicle is emphasised in every figure
          const auto& vs = app.doc.scenario.vehicles;
          const int sel = app.selected_vehicle;
          const std::string id_sel =
              sel >= 0 && sel < static_cast<int>(vs.size()) ? vs[static_cast<std::size_t>(sel)].id : "";
          if (app.result) app.result->figures.highlight_vehicle_id = id_sel;
          if (app.live) app.live->figures.highlight_vehicle_id = id_sel;
        }
        if (button(app, "Reset view")) app.views[id] = {};
        ImGui::SameLine();
        const bool panes = app.pin.active && app.pin.side_by_side;
        if (button(app, "Export PNG, SVG + CSV"))
          export_figure(app, render::kAllFigures[i], id, panes ? id + ":panes" : id);
        ImGui::SameLine();
        if (app.pin.active ? button(app, "Unpin A") : button(app, "Pin as A"))
          app.pin.active ? unpin(app) : pin_result(app);
        if (app.pin.active) {
          ImGui::SameLine();
          ImGui::Checkbox("Side by side", &app.pin.side_by_side);
          track(app, "Side by side");
        }
        ImGui::SameLine();
        ImGui::TextDisabled("hover: values   wheel: zoom (shift: x, ctrl: y)   drag: pan");
        const ImVec2 avail = ImGui::GetContentRegionAvail();
        if (app.pin.active && app.pin.side_by_side)
          side_by_side_figure(app, render::kAllFigures[i], id, avail);
        else
          interactive_figure(app, render::kAllFigures[i], id, avail, false);
      }
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
}

void view_metrics(AppState& app) {
  const render::FigureData* d = figures(app);
  if (d == nullptr) {
    ImGui::TextUnformatted("No plan yet.");
    return;
  }
  const render::MetricTable t =
      app.pin.active ? compared_metrics(d->metrics, app.pin.a.metrics) : d->metrics;
  ImGui::TextWrapped("%s", d->description.c_str());
  if (app.pin.active) ImGui::Text("A: %s (%s)", app.pin.source.c_str(), app.pin.a.scenario.c_str());
  // The metrics' names in full; the values' columns share the rest in proportion to their widest
  // entries (so that all fit wherever they can).
  std::vector<float> widest_px(1 + t.columns.size(), 1.0f);
  auto widen = [&](std::size_t c, const std::string& text) {
    if (c < widest_px.size())
      widest_px[c] = std::max(widest_px[c], ImGui::CalcTextSize(text.c_str()).x);
  };
  widen(0, "metric");
  for (std::size_t c = 0; c < t.columns.size(); ++c) widen(c + 1, t.columns[c]);
  for (const auto& r : t.rows) {
    widen(0, r.name);
    for (std::size_t c = 0; c < r.values.size(); ++c) widen(c + 1, r.values[c]);
  }
  app.metric_names_clipped = 0;
  if (ImGui::BeginTable("##metrics", 1 + static_cast<int>(t.columns.size()),
                        ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg)) {
    ImGui::TableSetupColumn("metric", ImGuiTableColumnFlags_WidthFixed, widest_px[0]);
    for (std::size_t c = 0; c < t.columns.size(); ++c)
      ImGui::TableSetupColumn(t.columns[c].c_str(), ImGuiTableColumnFlags_WidthStretch,
                              widest_px[c + 1]);
    ImGui::TableHeadersRow();
    for (const auto& r : t.rows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      const bool clipped = ImGui::CalcTextSize(r.name.c_str()).x > ImGui::GetContentRegionAvail().x + 0.5f;
      app.metric_names_clipped += clipped;
      ImGui::TextUnformatted(r.name.c_str());
      for (const auto& v : r.values) {
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(v.c_str());
      }
    }
    ImGui::EndTable();
  }
  ImGui::Text("Computed in %.0f ms (both simulations and the value map).", shown(app)->compute_ms);
}

// ---- Bird's-eye view ---------------------------------------------------------------------------

namespace {

// The ramp's distance from the carriageway far before the merge start [lanes].
constexpr float kRampGapLanes = 1.6f;

// Where things are in the bird's-eye view: l [m] -> x [px], the lanes' y, fonts and scale.
struct RoadFrame {
  ImDrawList* dl;
  ImVec2 a, b;      // the view's corners [px]
  float sc;         // scale of lines and offsets
  bool large;       // presentation mode's view
  ImFont* font;
  float fpx;        // font size [px]
  double x0_m;      // position at the left edge
  double span_m;    // positions shown
  double ppm;       // pixels per metre
  float lane;       // lane width [px]
  float y_top;      // target lane [y_top, y_top + lane]
  float y_ramp;     // ramp lane below it
  double merge_start_m, lane_end_m;

  float X(double l) const { return a.x + static_cast<float>((l - x0_m) * ppm); }
  float sign_r() const { return std::max(11.0f * sc, fpx); }  // a speed-limit sign [px]
  float ruler_y() const { return b.y - fpx - 10 * sc; }              // the ruler's ticks [px]
  // The ramp approaches the carriageway before the merge start.
  float ramp_gap(double l) const {
    if (l >= merge_start_m) return 0.0f;
    const double f = std::min(1.0, (merge_start_m - l) / 120.0);
    return static_cast<float>(f * f * (3 - 2 * f)) * lane * kRampGapLanes;
  }
};

// The view's corners, scale and font; the road is placed by place_road.
RoadFrame frame_of_view(const AppState& app, ImDrawList* dl, ImVec2 a, ImVec2 b, bool large) {
  RoadFrame f{};
  f.dl = dl;
  f.a = a;
  f.b = b;
  f.sc = large ? 1.7f * app.ui_scale : app.ui_scale;
  f.large = large;
  f.font = large ? app.fonts.plot_large.tick : app.fonts.plot.tick;
  f.fpx = large ? app.fonts.plot_large.tick_px : app.fonts.plot.tick_px;
  return f;
}

// The road in the view around the ego, below `overlay_bottom` [px] (the readout and legend,
// and the vehicles' labels above the target lane) where the view is tall enough.
void place_road(const AppState& app, RoadFrame& f, const scenario::Road& road, double l_ego_m,
                float overlay_bottom) {
  f.span_m = app.birdseye_span_m;
  f.x0_m = l_ego_m - f.span_m * 0.45;
  const float W = f.b.x - f.a.x, H = f.b.y - f.a.y;
  f.ppm = W / f.span_m;
  // Lanes to scale where the view allows, else about 22 px. The target lane's top sits in the
  // middle, or lower where the vehicles' labels (in the upper lane) would not clear the overlays
  // above; but high enough that the ramp at its lowest (kRampGapLanes below the carriageway,
  // before the merge start), a speed-limit sign under it and the ruler fit below. Where both cannot
  // hold, the lanes get thinner (down to 10 px).
  const float below_h = std::max(3.0f * f.fpx, 2 * f.sign_r() + 6 * f.sc + (f.b.y - f.ruler_y()));
  const float fit = (f.b.y - overlay_bottom - below_h - 0.5f * f.fpx) / (2.5f + kRampGapLanes);
  f.lane = std::max(static_cast<float>(3.5 * f.ppm), std::min(22.0f * f.sc, H * 0.16f));
  f.lane = std::max(10.0f * f.sc, std::min(f.lane, fit));
  const float below_overlays = overlay_bottom + 0.5f * f.lane + 0.5f * f.fpx;
  const float lowest = f.b.y - (2 + kRampGapLanes) * f.lane - below_h;
  f.y_top = std::min(std::max(f.a.y + H * 0.5f - f.lane, below_overlays), lowest);
  f.y_ramp = f.y_top + f.lane;
  f.merge_start_m = road.merge_start_m;
  f.lane_end_m = road.lane_end_m;
}

// Half the drawn width of a vehicle [px]: to scale (a car is about 0.4 times as wide as long)
// where the lane allows, never taller than 60 % of the lane nor thinner than a few pixels, so that
// boxes stay landscape when the view is zoomed out.
float car_half_px(const RoadFrame& f, double length_m) {
  const float to_scale = static_cast<float>(length_m * f.ppm) * 0.2f;
  return std::clamp(to_scale, 3.0f * f.sc, f.lane * 0.3f);
}

// The left end [px] of a vehicle whose front is at l_m: to scale, or, where the view is zoomed
// out so far that it would be shorter than twice its drawn width, that long (from its front).
float car_rear_px(const RoadFrame& f, double l_m, double length_m, float half_px) {
  return std::min(f.X(l_m - length_m), f.X(l_m) - 4.4f * half_px);
}

ImVec2 text_size(const RoadFrame& f, const char* text, float wrap_px = 0) {
  return f.font != nullptr ? f.font->CalcTextSizeA(f.fpx, 1e9f, wrap_px, text) : ImVec2(0, 0);
}

constexpr std::uint32_t kAsphalt = IM_COL32(95, 95, 100, 255);
constexpr std::uint32_t kMarking = IM_COL32(250, 250, 250, 255);

// The carriageway (target lane and the lane above it) and the ramp with its taper.
void draw_road(const RoadFrame& f, const scenario::Road& road) {
  ImDrawList* dl = f.dl;
  const float lane = f.lane;
  dl->AddRectFilled(ImVec2(f.a.x, f.y_top - lane), ImVec2(f.b.x, f.y_top + lane), kAsphalt);
  for (double l = std::floor(f.x0_m / 12) * 12; l < f.x0_m + f.span_m; l += 12)
    dl->AddLine(ImVec2(f.X(l), f.y_top), ImVec2(f.X(l + 6), f.y_top), kMarking, 1.5f * f.sc);
  dl->AddLine(ImVec2(f.a.x, f.y_top - lane + 2), ImVec2(f.b.x, f.y_top - lane + 2), kMarking,
              1.5f * f.sc);
  const double l_end = road.lane_end_m;
  const double step = std::max(1.0, f.span_m / 200.0);
  for (double l = f.x0_m - step; l < std::min(f.x0_m + f.span_m, l_end); l += step) {
    const double l2 = std::min(l + step, l_end);
    const float g1 = f.ramp_gap(l), g2 = f.ramp_gap(l2);
    dl->AddQuadFilled(ImVec2(f.X(l), f.y_ramp + g1), ImVec2(f.X(l2), f.y_ramp + g2),
                      ImVec2(f.X(l2), f.y_ramp + g2 + lane), ImVec2(f.X(l), f.y_ramp + g1 + lane),
                      kAsphalt);
    if (l < road.merge_start_m)  // barrier between ramp and carriageway
      dl->AddLine(ImVec2(f.X(l), f.y_ramp + g1), ImVec2(f.X(l2), f.y_ramp + g2), kMarking,
                  2.0f * f.sc);
  }
  dl->AddTriangleFilled(ImVec2(f.X(l_end), f.y_ramp), ImVec2(f.X(l_end), f.y_ramp + lane),
                        ImVec2(f.X(l_end) + lane * 2.5f, f.y_ramp), kAsphalt);
  // Dashed line along the merge section.
  for (double l = road.merge_start_m; l < l_end; l += 6)
    if (l + 3 > f.x0_m && l < f.x0_m + f.span_m)
      dl->AddLine(ImVec2(f.X(l), f.y_ramp), ImVec2(f.X(std::min(l + 3, l_end)), f.y_ramp),
                  kMarking, 1.5f * f.sc);
}

// A label's width in the view's font [px].
float label_w(const RoadFrame& f, const char* text) {
  return f.font->CalcTextSizeA(f.fpx, FLT_MAX, 0.0f, text).x;
}

// The labels of the road's markers: each right of its line, or left of it, so that none is cut
// by the view's edges or covers another (merge start and merge-by can be close) or a planner's
// label; where that leaves no place in the row under the ramp, in a second row below it (above
// the ruler), its line drawn down to it; a label that fits nowhere is left out, its line drawn
// alone. Recorded as "birdseye:marker_label:<name>".
struct MarkerLabel {
  float x, w;  // [px] its line; its text's width
  const char* name;
  std::uint32_t colour;
  float left = 0;   // [px] where the text starts, once placed
  int row = 0;      // 0 under the ramp, 1 below that
  bool shown = false;
};

// The box of a marker's label whose text starts at `left` [px], in `row`.
Box marker_label_box(const RoadFrame& f, const MarkerLabel& m, float left, int row) {
  const float y = f.y_ramp + f.lane + 4 * f.sc + static_cast<float>(row) * (f.fpx + 2 * f.sc);
  return {ImVec2(left, y), ImVec2(left + m.w, y + f.fpx)};
}

// One way to place the labels (bit i of each mask for labels[i], sorted by x).
struct LabelChoice {
  unsigned shown, left, lower;  // drawn; left of its line; in the second row
};

// True if the labels of `c` lie inside the view (above the ruler), apart in each row and off
// the `taken` boxes; sets their `left` and `row`.
bool labels_fit(const RoadFrame& f, std::vector<MarkerLabel>& labels, const LabelChoice& c,
                const std::vector<Box>& taken) {
  const float gap = 3 * f.sc;
  auto shown = [&](std::size_t i) { return ((c.shown >> i) & 1u) != 0; };
  float end[2] = {f.a.x, f.a.x};  // per row, the right end of the labels placed so far
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!shown(i)) continue;
    MarkerLabel& m = labels[i];
    m.row = static_cast<int>((c.lower >> i) & 1u);
    m.left = (c.left >> i) & 1u ? m.x - gap - m.w : m.x + gap;
    if (m.left < end[m.row] || m.left + m.w > f.b.x) return false;
    if (m.row == 0)  // every marker's line reaches into the first row
      for (const MarkerLabel& o : labels)
        if (&o != &m && o.x >= m.left - gap && o.x <= m.left + m.w + gap) return false;
    const Box b = marker_label_box(f, m, m.left, m.row);
    if (b.max.y > f.ruler_y() - 2 * f.sc) return false;
    for (const Box& t : taken)
      if (b.overlaps(t)) return false;
    end[m.row] = m.left + m.w + gap;
  }
  // A second-row label's line, drawn down past the first row, crosses no first-row label.
  for (std::size_t j = 0; j < labels.size(); ++j) {
    const MarkerLabel& lo = labels[j];
    if (!shown(j) || lo.row == 0) continue;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const MarkerLabel& hi = labels[i];
      if (shown(i) && hi.row == 0 && lo.x >= hi.left - gap && lo.x <= hi.left + hi.w + gap) return false;
    }
  }
  return true;
}

// Every way to place n labels, in the order of preference: the most shown, then the fewest in
// the second row, then the fewest left of their lines.
std::vector<LabelChoice> label_choices(std::size_t n) {
  const unsigned all = (1u << n) - 1;
  std::vector<LabelChoice> choices;
  for (unsigned shown = 0; shown <= all; ++shown)
    for (unsigned lower = 0; lower <= all; ++lower)
      for (unsigned left = 0; left <= all; ++left)
        if ((left & ~shown) == 0 && (lower & ~shown) == 0) choices.push_back({shown, left, lower});
  std::stable_sort(choices.begin(), choices.end(), [](const LabelChoice& a, const LabelChoice& b) {
    const int sa = __builtin_popcount(a.shown), sb = __builtin_popcount(b.shown);
    if (sa != sb) return sa > sb;
    const int la = __builtin_popcount(a.lower), lb = __builtin_popcount(b.lower);
    if (la != lb) return la < lb;
    return __builtin_popcount(a.left) < __builtin_popcount(b.left);
  });
  return choices;
}

// The most labels that fit (label_choices' order, made once for up to the three markers).
void place_marker_labels(const RoadFrame& f, std::vector<MarkerLabel>& labels, const std::vector<Box>& taken) {
  std::sort(labels.begin(), labels.end(), [](const MarkerLabel& a, const MarkerLabel& b) { return a.x < b.x; });
  static const std::vector<LabelChoice> kChoices[4] = {label_choices(0), label_choices(1),
                                                        label_choices(2), label_choices(3)};
  IM_ASSERT(labels.size() < std::size(kChoices));
  for (const LabelChoice& c : kChoices[labels.size()]) {
    if (!labels_fit(f, labels, c, taken)) continue;
    for (std::size_t i = 0; i < labels.size(); ++i) labels[i].shown = ((c.shown >> i) & 1u) != 0;
    return;
  }
}

// Merge start, merge-by and lane end below the ramp (their lines; the labels follow the egos',
// draw_marker_labels); a distance ruler at the bottom. Their bands are recorded as
// "birdseye:markers" and "birdseye:ruler".
std::vector<MarkerLabel> draw_markers_and_ruler(AppState& app, const RoadFrame& f, const scenario::Road& road) {
  const float y = f.y_ramp + f.lane;
  std::vector<MarkerLabel> labels;
  auto marker = [&](double l, const char* name, std::uint32_t c) {
    const float x = f.X(l);
    f.dl->AddLine(ImVec2(x, y + 2), ImVec2(x, y + 14 * f.sc), c, 2.0f * f.sc);
    if (x >= f.a.x && x <= f.b.x) labels.push_back({x, label_w(f, name), name, c});
  };
  marker(road.merge_start_m, "merge start", IM_COL32(0, 90, 60, 255));
  marker(road.merge_by_m, "merge-by", IM_COL32(0, 90, 60, 255));
  marker(road.lane_end_m, "lane end", IM_COL32(150, 20, 20, 255));
  record_rect(app, "birdseye:markers", ImVec2(f.a.x, f.y_ramp + f.lane + 2),
              ImVec2(f.b.x, f.y_ramp + f.lane + std::max(14 * f.sc, 4 * f.sc + f.fpx)));
  const float ry = f.ruler_y();
  record_rect(app, "birdseye:ruler", ImVec2(f.a.x, ry), ImVec2(f.b.x, ry + 4 * f.sc + f.fpx));
  const double tick = f.span_m > 800 ? 100 : (f.span_m < 150 ? 20 : 50);
  for (double l = std::ceil(f.x0_m / tick) * tick; l < f.x0_m + f.span_m; l += tick) {
    f.dl->AddLine(ImVec2(f.X(l), ry), ImVec2(f.X(l), ry + 6 * f.sc), IM_COL32(40, 40, 40, 255),
                  1.5f);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f m", l == 0.0 ? 0.0 : l);  // not "-0 m"
    if (f.X(l) + 2 + label_w(f, buf) > f.b.x) continue;  // the tick alone where its label is cut
    f.dl->AddText(f.font, f.fpx, ImVec2(f.X(l) + 2, ry + 4 * f.sc), IM_COL32(40, 40, 40, 255), buf);
  }
  return labels;
}

// The markers' labels that fit (place_marker_labels), off the egos' labels `taken`; returns
// their boxes. A second row widens the recorded "birdseye:markers" band down to it.
std::vector<Box> draw_marker_labels(AppState& app, const RoadFrame& f, std::vector<MarkerLabel> labels,
                                    const std::vector<Box>& taken) {
  place_marker_labels(f, labels, taken);
  std::vector<Box> boxes;
  for (const MarkerLabel& m : labels) {
    if (!m.shown) continue;
    const Box b = marker_label_box(f, m, m.left, m.row);
    if (m.row > 0) {
      const float tick_end = f.y_ramp + f.lane + 14 * f.sc;  // its line, drawn on to the label
      f.dl->AddLine(ImVec2(m.x, tick_end), ImVec2(m.x, b.max.y), m.colour, 2.0f * f.sc);
      auto band = app.items.find("birdseye:markers");
      if (band != app.items.end()) band->second.max.y = std::max(band->second.max.y, b.max.y);
    }
    f.dl->AddText(f.font, f.fpx, b.min, m.colour, m.name);
    record_rect(app, std::string("birdseye:marker_label:") + m.name, b.min, b.max);
    boxes.push_back(b);
  }
  return boxes;
}

// The other vehicles at time t with their zones (bounds of the ego's front position, drawn at
// the bottom of the target lane).
void draw_vehicles(AppState& app, const RoadFrame& f, const render::FigureData& d,
                   const scenario::Scenario& shown, double t) {
  for (std::size_t i = 0; i < d.vehicles.size(); ++i) {
    const auto& v = d.vehicles[i];
    if (v.t_s.empty()) continue;
    const double l = interp(v.t_s, v.l_m, t);
    if (v.run > 0) {  // another run's reactive traffic: outlined in that ego's colour, no zones
      if (!std::isfinite(l)) continue;
      f.dl->AddRect(ImVec2(f.X(l - v.length_m), f.y_top + f.lane * 0.30f),
                    ImVec2(f.X(l), f.y_top + f.lane * 0.60f),
                    render::with_alpha(app.theme().palette.vermillion, 150), 1, 0, 1.2f * f.sc);
      continue;
    }
    const double cr = interp(v.t_s, v.cr_m, t), pr = interp(v.t_s, v.pr_m, t);
    const double pf = interp(v.t_s, v.pf_m, t), cf = interp(v.t_s, v.cf_m, t);
    const float zy0 = f.y_top + f.lane * 0.84f, zy1 = f.y_top + f.lane * 1.0f;
    if (cr < f.lane_end_m) {
      f.dl->AddRectFilled(ImVec2(f.X(cr), zy0), ImVec2(f.X(std::min(cf, f.lane_end_m)), zy1),
                          render::with_alpha(app.theme().palette.yellow, 170));
      f.dl->AddRectFilled(ImVec2(f.X(pr), zy0), ImVec2(f.X(std::min(pf, f.lane_end_m)), zy1),
                          render::with_alpha(app.theme().palette.reddish_purple, 210));
    }
    if (!std::isfinite(l)) continue;  // not on the road at t (another engine's vehicle)
    const float cy = f.y_top + f.lane * 0.45f, half = car_half_px(f, v.length_m);
    const ImVec2 p(car_rear_px(f, l, v.length_m, half), cy - half);
    const ImVec2 q(f.X(l), cy + half);
    const bool selected = v.id == d.highlight_vehicle_id;
    f.dl->AddRectFilled(p, q, IM_COL32(235, 235, 235, 255), 2);
    f.dl->AddRect(p, q, IM_COL32(20, 20, 20, 255), 2, 0, (selected ? 4.0f : 1.5f) * f.sc);
    const int k = vehicle_index(shown, v.id);
    const double l0 = k >= 0 ? shown.vehicles[static_cast<std::size_t>(k)].l_m
                             : std::numeric_limits<double>::quiet_NaN();
    app.birdseye.cars.push_back({v.id, p, q, l0});  // for selecting and dragging (birdseye_edit.cpp)
    record_rect(app, "car:" + v.id, p, q);
    const ImVec2 at(p.x, f.y_top - f.lane * 0.5f - f.fpx * 0.5f);
    f.dl->AddText(f.font, f.fpx, at, IM_COL32(255, 255, 255, 255), v.id.c_str());
    const ImVec2 ts = text_size(f, v.id.c_str());
    record_rect(app, "birdseye:label:" + v.id, at, ImVec2(at.x + ts.x, at.y + ts.y));
  }
}

// The egos at time t (DMDP filled, IDM outlined; a red frame at an unsafe step) and their
// planners' labels; returns the labels' boxes.
std::vector<Box> draw_egos(AppState& app, const RoadFrame& f, const scenario::Scenario& s,
                           const render::FigureData& d, double t) {
  std::vector<Box> labels;
  for (std::size_t e = 0; e < d.egos.size(); ++e) {
    const auto& eg = d.egos[e];
    if (eg.t_s.empty()) continue;
    const double l = interp(eg.t_s, eg.l_m, t);
    const bool merged = eg.merged && t >= eg.merge_t_s;
    const float y = merged ? f.y_top : f.y_ramp + f.ramp_gap(l);
    const std::uint32_t c = e == 0 ? app.theme().palette.blue : app.theme().palette.vermillion;
    const float cy = y + f.lane * 0.5f;
    const float half = car_half_px(f, s.ego.length_m) * (e == 0 ? 1.0f : 0.8f);
    const ImVec2 p(car_rear_px(f, l, s.ego.length_m, half), cy - half), q(f.X(l), cy + half);
    if (e == 0) f.dl->AddRectFilled(p, q, c, 2);
    f.dl->AddRect(p, q, c, 2, 0, e == 0 ? 1.0f : 3.0f * f.sc);
    // An unsafe step at this time (within half a control period): a red frame and a label.
    const double half_T = 0.5 * s.planner.control_period_s;
    for (const double tu : eg.unsafe_t_s)
      if (std::abs(tu - t) <= half_T + 1e-9) {
        const ImVec2 grow(4 * f.sc, 4 * f.sc);
        f.dl->AddRect(ImVec2(p.x - grow.x, p.y - grow.y), ImVec2(q.x + grow.x, q.y + grow.y),
                      IM_COL32(215, 0, 0, 255), 3, 0, 3.0f * f.sc);
        f.dl->AddText(f.font, f.fpx, ImVec2(p.x, q.y + grow.y), IM_COL32(215, 0, 0, 255), "UNSAFE");
        break;
      }
    // The planner's name in its colour on a white label, readable on asphalt and grass: above
    // the DMDP ego, below the IDM one, never into the ruler (a short view) nor over the label
    // before it (then beside it).
    const ImVec2 ts = text_size(f, eg.planner.c_str());
    const float below = std::min(q.y - f.fpx * 0.1f, f.ruler_y() - ts.y - 2 * f.sc);
    ImVec2 at(q.x + 4, e == 0 ? p.y - f.fpx * 0.9f : below);
    auto box_at = [&](ImVec2 a) { return Box{ImVec2(a.x - 2, a.y), ImVec2(a.x + ts.x + 2, a.y + ts.y)}; };
    if (!labels.empty() && box_at(at).overlaps(labels.back())) at.x = labels.back().max.x + 4 * f.sc;
    const Box box = box_at(at);
    record_rect(app, "birdseye:ego_label:" + std::to_string(e), box.min, box.max);
    labels.push_back(box);
    f.dl->AddRectFilled(box.min, box.max, IM_COL32(255, 255, 255, 230), 2);
    f.dl->AddText(f.font, f.fpx, at, c, eg.planner.c_str());
  }
  return labels;
}

// The overlays of the view: the readout (time, each ego's position and speed) at the top left and
// the legend of the zone colours at the top right, or under the readout when the view is too
// narrow for both. Laid out before the road, which goes below them.
struct Overlays {
  std::string readout;
  float wrap_px = 0;  // the readout's lines wrap at this width
  ImVec2 readout_min, readout_max;
  const char* legend_title = nullptr;  // kLegendTitle or kLegendTitleShort
  ImVec2 legend_at;  // the legend's first text
  ImVec2 legend_min, legend_max;
  float bottom() const { return std::max(readout_max.y, legend_max.y); }
};

// The legend's title, and the short one where the view is too narrow for it.
constexpr const char* kLegendTitle = "zones (ego front bounds):";
constexpr const char* kLegendTitleShort = "zones:";
const char* const kLegendNames[] = {"caution", "prohibited"};

float legend_swatch_px(const RoadFrame& f) { return f.fpx * 1.2f; }
float legend_gap_px(const RoadFrame& f) { return 6 * f.sc; }

Overlays overlay_layout(const AppState& app, const RoadFrame& f, const render::FigureData& d,
                        double t) {
  Overlays o;
  o.legend_title = kLegendTitle;
  const SpeedUnit u = speed_unit(app);
  o.readout = fmt("t = %.1f s", t);
  // What went wrong in an unsafe run only where no outcome banner says it (presentation mode).
  for (const auto& eg : d.egos)
    o.readout += "\n" + eg.planner + fmt(": l = %.1f m", interp(eg.t_s, eg.l_m, t)) +
                 fmt(", v = %.1f ", interp(eg.t_s, eg.v_mps, t) * u.factor) + u.name +
                 (eg.merged && t >= eg.merge_t_s ? ", merged" : "") +
                 (eg.safety_note.empty() || !f.large ? "" : "\n  UNSAFE: " + eg.safety_note);
  o.wrap_px = f.b.x - f.a.x - 28;
  const ImVec2 ts = text_size(f, o.readout.c_str(), o.wrap_px);
  o.readout_min = ImVec2(f.a.x + 6, f.a.y + 6);
  o.readout_max = ImVec2(f.a.x + 14 + ts.x, f.a.y + 12 + ts.y);
  float keys = 0;
  for (const char* name : kLegendNames)
    keys += 2 * legend_gap_px(f) + legend_swatch_px(f) + text_size(f, name).x;
  float width = text_size(f, kLegendTitle).x + keys;
  if (width > f.b.x - f.a.x - 24) {
    o.legend_title = kLegendTitleShort;
    width = text_size(f, kLegendTitleShort).x + keys;
  }
  o.legend_at = ImVec2(f.b.x - width - 16, f.a.y + 9);
  if (o.legend_at.x < f.a.x + 24 + ts.x) o.legend_at = ImVec2(f.a.x + 10, f.a.y + 18 + ts.y);
  o.legend_min = ImVec2(o.legend_at.x - 4, o.legend_at.y - 3);
  o.legend_max = ImVec2(f.b.x - 6, o.legend_at.y + f.fpx + 3);
  return o;
}

// Where the bird's-eye view's badge ends (its top right corner): left of the zones legend where
// the top row has room between the readout and the legend, else in the bottom right corner, over
// the ruler's last label rather than the lanes.
ImVec2 badge_corner(const RoadFrame& f, const Overlays& o, const std::string& badge) {
  const ImVec2 ts = ImGui::CalcTextSize(badge.c_str());
  const bool legend_on_top_row = o.legend_min.y < o.readout_max.y - 1 && o.legend_min.x > o.readout_max.x;
  if (legend_on_top_row && o.legend_min.x - 16 - ts.x > o.readout_max.x + 6)
    return ImVec2(o.legend_min.x - 6, o.legend_min.y);
  return ImVec2(f.b.x - 6, f.b.y - ts.y - 10);
}

void draw_overlays(AppState& app, const RoadFrame& f, const Overlays& o) {
  f.dl->AddRectFilled(o.readout_min, o.readout_max, IM_COL32(255, 255, 255, 220), 3);
  record_rect(app, "birdseye:readout", o.readout_min, o.readout_max);
  f.dl->AddText(f.font, f.fpx, ImVec2(f.a.x + 10, f.a.y + 9), IM_COL32(20, 20, 20, 255),
                o.readout.c_str(), nullptr, o.wrap_px);
  // "zones (ego front bounds): [swatch] caution [swatch] prohibited"
  const std::uint32_t colours[] = {render::with_alpha(app.theme().palette.yellow, 170),
                                   render::with_alpha(app.theme().palette.reddish_purple, 210)};
  f.dl->AddRectFilled(o.legend_min, o.legend_max, IM_COL32(255, 255, 255, 220), 3);
  record_rect(app, "birdseye:legend", o.legend_min, o.legend_max);
  ImVec2 p = o.legend_at;
  f.dl->AddText(f.font, f.fpx, p, IM_COL32(20, 20, 20, 255), o.legend_title);
  p.x += text_size(f, o.legend_title).x;
  const float sw = legend_swatch_px(f), gap = legend_gap_px(f);
  for (std::size_t i = 0; i < 2; ++i) {
    p.x += 2 * gap;
    f.dl->AddRectFilled(ImVec2(p.x, p.y + f.fpx * 0.2f), ImVec2(p.x + sw, p.y + f.fpx * 0.9f), colours[i]);
    p.x += sw + gap * 0.5f;
    f.dl->AddText(f.font, f.fpx, p, IM_COL32(20, 20, 20, 255), kLegendNames[i]);
    p.x += text_size(f, kLegendNames[i]).x - gap * 0.5f;
  }
}

// The speed limit of the ramp: a sign (km/h) below the ramp at each point of the profile, right
// of the point's line, or left of it where it would cover one of the `labels`; a sign that would
// cover the one before it (points a few metres apart: a step in the limit) goes right of it,
// and is left out where that is beyond the view. Each recorded as "birdseye:sign:<point>".
void draw_speed_limit_signs(AppState& app, const RoadFrame& f,
                            const std::vector<dmdp::SpeedLimitPoint>& pts, const std::vector<Box>& labels) {
  const float r = f.sign_r();
  float previous_right = -FLT_MAX;  // the right edge of the last sign drawn
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const dmdp::SpeedLimitPoint& p = pts[i];
    if (p.l_m < f.x0_m || p.l_m > f.x0_m + f.span_m || p.l_m > f.lane_end_m) continue;
    // 18 px below the ramp; where the view is short, smaller, between the ramp and the ruler
    const float ramp_bottom = f.y_ramp + f.ramp_gap(p.l_m) + f.lane;
    const float room_bottom = f.ruler_y() - 2 * f.sc;
    const float rr = std::min(r, (room_bottom - ramp_bottom - 4 * f.sc) / 2);
    if (rr < 6 * f.sc) continue;  // no room: the limit shows in the figures and its tab
    ImVec2 c(f.X(p.l_m) + rr, std::min(ramp_bottom + 18 * f.sc + rr, room_bottom - rr));
    auto covers_a_label = [&](ImVec2 at) {
      const Box sign{ImVec2(at.x - rr, at.y - rr), ImVec2(at.x + rr, at.y + rr)};
      return std::any_of(labels.begin(), labels.end(), [&](const Box& l) { return sign.overlaps(l); });
    };
    const ImVec2 left(c.x - 2 * rr, c.y);
    if (covers_a_label(c) && !covers_a_label(left) && left.x - rr >= f.a.x) c = left;
    const float gap = 2 * f.sc;
    if (c.x - rr < previous_right + gap) c.x = previous_right + gap + rr;
    if (c.x + rr > f.X(f.x0_m + f.span_m)) continue;
    previous_right = c.x + rr;
    record_rect(app, "birdseye:sign:" + std::to_string(i), ImVec2(c.x - rr, c.y - rr), ImVec2(c.x + rr, c.y + rr));
    f.dl->AddCircleFilled(c, rr, IM_COL32(255, 255, 255, 255));
    f.dl->AddCircle(c, rr, IM_COL32(200, 20, 20, 255), 0, 2.5f * f.sc * rr / r);
    const std::string text = speed_sign_text(p.v_mps * kKmhPerMps);
    const char* buf = text.c_str();
    // the number inside the red ring (three digits would touch it at the ring's own scale)
    float px = f.fpx * rr / r;
    ImVec2 ts = f.font->CalcTextSizeA(px, FLT_MAX, 0.0f, buf);
    if (ts.x > 1.4f * rr) {
      px *= 1.4f * rr / ts.x;
      ts = f.font->CalcTextSizeA(px, FLT_MAX, 0.0f, buf);
    }
    f.dl->AddText(f.font, px, ImVec2(c.x - ts.x / 2, c.y - ts.y / 2), IM_COL32(20, 20, 20, 255), buf);
  }
}

// The document itself at t = 0 (the ego and the vehicles where they start), for the bird's-eye
// view while no plan exists; no figures when the scenario cannot even be sampled.
PlanOutcome document_at_t0(const AppState& app) {
  PlanOutcome o;
  o.generation = app.generation;
  o.scenario = app.doc.scenario;
  const scenario::Scenario& s = o.scenario;
  try {
    sim::Run run;
    run.scenario_name = s.name;
    sim::StepRecord r;
    r.a_mps2 = s.ego.a_mps2;
    r.v_mps = s.ego.v_mps;
    r.l_m = s.ego.l_m;
    r.v_max_mps = s.speed_limit.points.empty() ? 0.0 : s.speed_limit.at(s.ego.l_m);
    r.vehicles = sim::initial_samples(s);
    run.steps.push_back(r);
    analysis::FigureOptions fo;
    fo.value_map = false;
    o.figures = analysis::build_figure_data(s, {run}, fo);
    o.figures.egos.front().planner = "ego";
    o.figures.egos.front().safety_note.clear();
  } catch (const std::exception&) {
    o.figures = {};
  }
  return o;
}

// What the bird's-eye view draws: the shown outcome, else the document at t = 0.
const PlanOutcome* birdseye_outcome(AppState& app) {
  if (const PlanOutcome* o = shown(app)) return o;
  if (!app.snapshot || app.snapshot->generation != app.generation)
    app.snapshot = document_at_t0(app);
  return app.snapshot->figures.egos.empty() ? nullptr : &*app.snapshot;
}

}  // namespace

// A sign's number: whole km/h, or one decimal where the limit is not whole (86.5, not "86").
std::string speed_sign_text(double v_kmh) {
  char buf[16];
  const double tenths = std::round(v_kmh * 10);
  if (std::fmod(tenths, 10.0) == 0.0) std::snprintf(buf, sizeof buf, "%.0f", tenths / 10);
  else std::snprintf(buf, sizeof buf, "%.1f", tenths / 10);
  return buf;
}

void draw_birdseye(AppState& app, ImDrawList* dl, ImVec2 a, ImVec2 b, bool large) {
  dl->AddRectFilled(a, b, IM_COL32(196, 214, 178, 255));  // grass
  const PlanOutcome* o = birdseye_outcome(app);
  if (o == nullptr) {
    ImFont* font = large ? app.fonts.plot_large.tick : app.fonts.plot.tick;
    const float fpx = large ? app.fonts.plot_large.tick_px : app.fonts.plot.tick_px;
    dl->AddText(font, fpx, ImVec2(a.x + 10, a.y + 10), IM_COL32(0, 0, 0, 255), "No plan yet");
    return;
  }
  const render::FigureData* d = &o->figures;
  const bool at_t0 = app.snapshot && o == &*app.snapshot;  // no plan yet: the document
  const double t = at_t0 ? 0.0 : app.play.t_s;
  const auto& ego0 = d->egos.front();
  const scenario::Road& road = o->scenario.road;
  RoadFrame f = frame_of_view(app, dl, a, b, large);
  const Overlays overlays = overlay_layout(app, f, *d, t);
  place_road(app, f, road, interp(ego0.t_s, ego0.l_m, t), overlays.bottom());
  app.birdseye.cars.clear();
  app.birdseye.px_per_m = f.ppm;
  dl->PushClipRect(a, b, true);
  const ImDrawListFlags saved_flags = dl->Flags;
  dl->Flags &= ~ImDrawListFlags_AntiAliasedFill;  // no seams between the road's quads
  draw_road(f, road);
  std::vector<MarkerLabel> markers = draw_markers_and_ruler(app, f, road);
  draw_vehicles(app, f, *d, o->scenario, t);
  std::vector<Box> labels = draw_egos(app, f, o->scenario, *d, t);
  const std::vector<Box> marker_labels = draw_marker_labels(app, f, std::move(markers), labels);
  labels.insert(labels.end(), marker_labels.begin(), marker_labels.end());
  draw_speed_limit_signs(app, f, d->speed_limit, labels);
  dl->Flags = saved_flags;
  dl->PopClipRect();
  draw_overlays(app, f, overlays);
  const std::string badge =
      at_t0 ? std::string("no plan: the scenario at t = 0 (see the status bar)") : stale_badge(app);
  if (badge.empty()) return;
  const Box box = draw_badge_text(dl, badge_corner(f, overlays, badge), badge);
  record_rect(app, "birdseye:badge", box.min, box.max);
}

void view_birdseye(AppState& app, ImVec2 size, bool large) {
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("birdseye", size);
  track(app, "birdseye");
  const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
  if (hovered && ImGui::GetIO().MouseWheel != 0 && !ImGui::GetIO().KeyCtrl)
    app.birdseye_span_m = std::clamp(
        app.birdseye_span_m * std::pow(0.85, static_cast<double>(ImGui::GetIO().MouseWheel)), 60.0,
        3000.0);
  draw_birdseye(app, ImGui::GetWindowDrawList(), p0, ImVec2(p0.x + size.x, p0.y + size.y), large);
  if (!large) edit_birdseye(app, hovered, active);
}

// ---- Playback ----------------------------------------------------------------------------------

void advance_playback(AppState& app) {
  const double end = play_end(app);
  if (app.exp.active) return;
  if (app.play.playing) {
    app.play.t_s += static_cast<double>(app.frame_dt) * app.play.speed;
    if (app.play.t_s >= end) {
      app.play.t_s = end;
      app.play.playing = false;
    }
  }
  app.play.t_s = std::clamp(app.play.t_s, 0.0, std::max(end, 0.0));
}

void playback_bar(AppState& app) {
  // Widths follow the font (the presentation's is larger), not only the UI scale.
  const float em = ImGui::GetFontSize() / 16.0f;
  const double end = play_end(app);
  const double T = app.result ? app.result->scenario.planner.control_period_s : 0.1;
  if (button(app, app.play.playing ? "Pause" : "Play", ImVec2(70 * em, 0))) {
    if (!app.play.playing && app.play.t_s >= end) app.play.t_s = 0;
    app.play.playing = !app.play.playing;
  }
  ImGui::SameLine();
  if (button(app, "<##back")) {
    app.play.playing = false;
    app.play.t_s = std::max(0.0, app.play.t_s - T);
  }
  ImGui::SameLine();
  if (button(app, "Step")) {
    app.play.playing = false;
    app.play.t_s = std::min(end, app.play.t_s + T);
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 340 * em);
  double t = app.play.t_s;
  const double lo = 0, hi = std::max(end, 0.1);
  if (ImGui::SliderScalar("##time", ImGuiDataType_Double, &t, &lo, &hi, "t = %.2f s"))
    app.play.t_s = t;
  track(app, "Time");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90 * em);
  static const double kSpeeds[] = {0.25, 0.5, 1, 2, 4, 8};
  static const char* kNames[] = {"0.25x", "0.5x", "1x", "2x", "4x", "8x"};
  int cur = 2;
  for (int i = 0; i < 6; ++i)
    if (std::abs(kSpeeds[i] - app.play.speed) < 1e-9) cur = i;
  if (ImGui::Combo("speed", &cur, kNames, 6)) app.play.speed = kSpeeds[cur];
  track(app, "Playback speed");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110 * em);
  double span = app.birdseye_span_m;
  const double slo = 60, shi = 3000;
  if (ImGui::SliderScalar("view", ImGuiDataType_Double, &span, &slo, &shi, "%.0f m",
                          ImGuiSliderFlags_Logarithmic))
    app.birdseye_span_m = span;
  track(app, "View length");
}

// ---- Presentation mode -------------------------------------------------------------------------

void draw_presentation(AppState& app) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(io.DisplaySize);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::Begin("##presentation", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::PushFont(app.fonts.ui_large);
  const float bar = app.exp.active ? 0.0f : ImGui::GetFrameHeightWithSpacing() + 12;
  const float W = io.DisplaySize.x, H = io.DisplaySize.y - bar;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(ImVec2(0, 0), io.DisplaySize, IM_COL32(255, 255, 255, 255));
  // Title.
  const std::string title = app.doc.scenario.name.empty() ? "Merge Studio" : app.doc.scenario.name;
  dl->AddText(app.fonts.ui_large, app.fonts.ui_large->FontSize, ImVec2(16, 8),
              IM_COL32(20, 20, 20, 255), title.c_str());
  const float top = app.fonts.ui_large->FontSize + 18;
  const float split = W * 0.46f;
  draw_birdseye(app, dl, ImVec2(8, top), ImVec2(split - 4, H - 8), true);
  ImGui::SetCursorScreenPos(ImVec2(split + 4, top));
  interactive_figure(app, FigureKind::kPositionTime, "presentation:position",
                     ImVec2(W - split - 12, H - top - 8), true);
  if (!app.exp.active) {
    ImGui::SetCursorScreenPos(ImVec2(12, H + 4));
    if (button(app, "Exit presentation")) {
      app.presentation = false;
      app.want_fullscreen = false;
    }
    ImGui::SameLine();
    playback_bar(app);
  }
  ImGui::PopFont();
  ImGui::End();
  ImGui::PopStyleVar();
}

}  // namespace merge::gui::ui
