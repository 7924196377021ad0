// The views: interactive figures, the bird's-eye view, playback, metrics, presentation mode.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "render/plot_canvas.hpp"
#include "ui_internal.hpp"

namespace merge::gui::ui {

namespace {
using render::FigureKind;
constexpr double kKmh = 3.6;

/// Linear interpolation of ys(t) on a sorted time axis (clamped at the ends).
double interp(const std::vector<double>& ts, const std::vector<double>& ys, double t) {
  if (ts.empty() || ys.size() != ts.size()) return render::kNaN;
  if (t <= ts.front()) return ys.front();
  if (t >= ts.back()) return ys.back();
  const auto it = std::upper_bound(ts.begin(), ts.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - ts.begin());
  const double w = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
  return ys[i - 1] + w * (ys[i] - ys[i - 1]);
}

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
  return st;
}

const render::FigureData* figures(const AppState& app) {
  if (!app.result || app.result->figures.egos.empty()) return nullptr;
  return &app.result->figures;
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

void interactive_figure(AppState& app, FigureKind k, const std::string& id, ImVec2 size,
                        bool large) {
  const render::FigureData* d = figures(app);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton(id.c_str(), size);
  track(app, id);
  const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  if (d == nullptr || !render::figure_available(k, *d)) {
    dl->AddRectFilled(p0, p1, IM_COL32(255, 255, 255, 255));
    const char* msg = d == nullptr ? "No plan yet" : "Not available for this run";
    const ImVec2 ts = ImGui::CalcTextSize(msg);
    dl->AddText(ImVec2(p0.x + (size.x - ts.x) / 2, p0.y + (size.y - ts.y) / 2),
                IM_COL32(90, 90, 90, 255), msg);
    return;
  }
  const render::PlotStyle st = plot_style(app, large);
  render::FigureView& view = app.views[id];
  dl->AddRectFilled(p0, p1, st.background);
  const render::FigureLayout layout = render::plot_figure(k, dl, p0, p1, *d, st, view);
  if (layout.panels.empty()) return;
  app.plots[id] = layout.panels[0];
  for (std::size_t i = 1; i < layout.panels.size(); ++i)
    app.plots[id + "/" + std::to_string(i)] = layout.panels[i];
  // The playback time as a vertical line.
  if (time_axis(k)) {
    for (const auto& m : layout.panels) {
      const float x = m.to_pixel(app.play.t_s, 0).x;
      if (x >= m.min.x && x <= m.max.x)
        dl->AddLine(ImVec2(x, m.min.y), ImVec2(x, m.max.y), render::with_alpha(st.palette.bluish_green, 200),
                    2.0f * st.scale);
    }
  }
  if (!app.result->ok || app.result->generation != app.generation) {
    const char* msg = app.result->ok ? "re-planning..." : "stale: see the status bar";
    const ImVec2 ts = ImGui::CalcTextSize(msg);
    const ImVec2 a(p1.x - ts.x - 14, p0.y + 4);
    dl->AddRectFilled(a, ImVec2(p1.x - 4, a.y + ts.y + 6), IM_COL32(255, 240, 200, 230), 3);
    dl->AddText(ImVec2(a.x + 5, a.y + 3), IM_COL32(120, 60, 0, 255), msg);
  }
  // Which panel the mouse is over.
  const ImGuiIO& io = ImGui::GetIO();
  std::size_t pi = layout.panels.size();
  for (std::size_t i = 0; i < layout.panels.size(); ++i)
    if (layout.panels[i].inside(io.MousePos)) pi = i;
  if (view.panels.size() < layout.panels.size()) view.panels.resize(layout.panels.size());
  if (hovered && pi < layout.panels.size()) {
    const render::AxisMap& m = layout.panels[pi];
    const double x = m.x_of(io.MousePos.x), y = m.y_of(io.MousePos.y);
    const Units u = units(k, pi);
    std::string tip = fmt("x = %.2f ", x) + u.x + fmt(",  y = %.2f ", y) + u.y;
    if (std::string(u.y) == "m/s") tip += fmt(" (%.1f km/h)", y * kKmh);
    if (time_axis(k) && k != FigureKind::kCalcTime) {
      for (const auto& e : d->egos) {
        tip += "\n" + e.planner + fmt(" at t = %.2f s: ", x);
        tip += fmt("l = %.1f m, ", interp(e.t_s, e.l_m, x));
        const double v = interp(e.t_s, e.v_mps, x);
        tip += fmt("v = %.1f km/h, ", v * kKmh) + fmt("a = %.2f m/s\xc2\xb2", interp(e.t_s, e.a_mps2, x));
      }
    } else if (k == FigureKind::kVelocityPosition) {
      tip += fmt("\nv_max(l) = %.1f km/h", render::speed_limit_at(d->speed_limit, x) * kKmh);
    }
    tip += "\nwheel: zoom, drag: pan, double-click: reset";
    ImGui::SetTooltip("%s", tip.c_str());
    // Zoom around the cursor (shift: x only, ctrl: y only).
    if (io.MouseWheel != 0) {
      const double f = std::pow(0.85, static_cast<double>(io.MouseWheel));
      render::ViewLimits& v = view.panels[pi];
      if (!io.KeyCtrl) v.x = render::Range{x - (x - m.x.lo) * f, x + (m.x.hi - x) * f};
      if (!io.KeyShift) v.y = render::Range{y - (y - m.y.lo) * f, y + (m.y.hi - y) * f};
    }
    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) view.panels.assign(view.panels.size(), {});
  }
  if (active && pi < layout.panels.size() &&
      (io.MouseDelta.x != 0 || io.MouseDelta.y != 0) && ImGui::IsMouseDragging(0, 2.0f)) {
    const render::AxisMap& m = layout.panels[pi];
    const double dx = io.MouseDelta.x * m.x.span() / std::max(1.0f, m.max.x - m.min.x);
    const double dy = io.MouseDelta.y * m.y.span() / std::max(1.0f, m.max.y - m.min.y);
    render::ViewLimits& v = view.panels[pi];
    v.x = render::Range{m.x.lo - dx, m.x.hi - dx};
    v.y = render::Range{m.y.lo + dy, m.y.hi + dy};
    // Stacked panels share the time axis.
    for (auto& o : view.panels) o.x = v.x;
  }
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
      if (i == 6) {
        view_metrics(app);
      } else {
        const std::string id = std::string("figure:") + render::figure_name(render::kAllFigures[i]);
        if (button(app, "Reset view")) app.views[id] = {};
        ImGui::SameLine();
        ImGui::TextDisabled("hover: values   wheel: zoom (shift: x, ctrl: y)   drag: pan");
        const ImVec2 avail = ImGui::GetContentRegionAvail();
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
  const auto& t = d->metrics;
  ImGui::Text("%s", d->description.c_str());
  if (ImGui::BeginTable("##metrics", 1 + static_cast<int>(t.columns.size()),
                        ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg)) {
    ImGui::TableSetupColumn("metric");
    for (const auto& c : t.columns) ImGui::TableSetupColumn(c.c_str());
    ImGui::TableHeadersRow();
    for (const auto& r : t.rows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(r.name.c_str());
      for (const auto& v : r.values) {
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(v.c_str());
      }
    }
    ImGui::EndTable();
  }
  ImGui::Text("Computed in %.0f ms (both simulations and the value map).", app.result->compute_ms);
}

// ---- Bird's-eye view ---------------------------------------------------------------------------

void draw_birdseye(AppState& app, ImDrawList* dl, ImVec2 a, ImVec2 b, bool large) {
  const float sc = large ? 1.7f * app.ui_scale : app.ui_scale;
  ImFont* font = large ? app.fonts.plot_large.tick : app.fonts.plot.tick;
  const float fpx = large ? app.fonts.plot_large.tick_px : app.fonts.plot.tick_px;
  dl->AddRectFilled(a, b, IM_COL32(196, 214, 178, 255));  // grass
  const render::FigureData* d = figures(app);
  if (d == nullptr) {
    dl->AddText(font, fpx, ImVec2(a.x + 10, a.y + 10), IM_COL32(0, 0, 0, 255), "No plan yet");
    return;
  }
  const scenario::Scenario& s = app.result->scenario;
  const double t = app.play.t_s;
  const auto& ego0 = d->egos.front();
  const double l_ego = interp(ego0.t_s, ego0.l_m, t);
  const double span = app.birdseye_span_m;
  const double x0 = l_ego - span * 0.45;
  const float W = b.x - a.x, H = b.y - a.y;
  const double ppm = W / span;
  auto X = [&](double l) { return a.x + static_cast<float>((l - x0) * ppm); };
  const float lane = std::max(static_cast<float>(3.5 * ppm), std::min(22.0f * sc, H * 0.16f));
  const float y_top = a.y + H * 0.5f - lane;  // target lane [y_top, y_top + lane]
  const float y_ramp = y_top + lane;           // ramp lane below it
  auto ramp_gap = [&](double l) -> float {     // the ramp approaches before the merge start
    if (l >= s.road.merge_start_m) return 0.0f;
    const double f = std::min(1.0, (s.road.merge_start_m - l) / 120.0);
    return static_cast<float>(f * f * (3 - 2 * f)) * lane * 1.6f;
  };
  const std::uint32_t asphalt = IM_COL32(95, 95, 100, 255), mark = IM_COL32(250, 250, 250, 255);
  dl->PushClipRect(a, b, true);
  const ImDrawListFlags saved_flags = dl->Flags;
  dl->Flags &= ~ImDrawListFlags_AntiAliasedFill;  // no seams between the road's quads
  // Target lane (and the main carriageway's second lane above it).
  dl->AddRectFilled(ImVec2(a.x, y_top - lane), ImVec2(b.x, y_top + lane), asphalt);
  for (double l = std::floor(x0 / 12) * 12; l < x0 + span; l += 12)
    dl->AddLine(ImVec2(X(l), y_top), ImVec2(X(l + 6), y_top), mark, 1.5f * sc);
  dl->AddLine(ImVec2(a.x, y_top - lane + 2), ImVec2(b.x, y_top - lane + 2), mark, 1.5f * sc);
  // The ramp, to its end, with a taper.
  const double l_end = s.road.lane_end_m;
  const double step = std::max(1.0, span / 200.0);
  for (double l = x0 - step; l < std::min(x0 + span, l_end); l += step) {
    const double l2 = std::min(l + step, l_end);
    const float g1 = ramp_gap(l), g2 = ramp_gap(l2);
    dl->AddQuadFilled(ImVec2(X(l), y_ramp + g1), ImVec2(X(l2), y_ramp + g2),
                      ImVec2(X(l2), y_ramp + g2 + lane), ImVec2(X(l), y_ramp + g1 + lane), asphalt);
    if (l < s.road.merge_start_m)  // barrier between ramp and carriageway
      dl->AddLine(ImVec2(X(l), y_ramp + g1), ImVec2(X(l2), y_ramp + g2), mark, 2.0f * sc);
  }
  const float taper = lane * 2.5f;
  dl->AddTriangleFilled(ImVec2(X(l_end), y_ramp), ImVec2(X(l_end), y_ramp + lane),
                        ImVec2(X(l_end) + taper, y_ramp), asphalt);
  // Dashed line along the merge section.
  for (double l = s.road.merge_start_m; l < l_end; l += 6)
    if (l + 3 > x0 && l < x0 + span)
      dl->AddLine(ImVec2(X(l), y_ramp), ImVec2(X(std::min(l + 3, l_end)), y_ramp), mark, 1.5f * sc);
  // Road markers.
  auto marker = [&](double l, const char* name, std::uint32_t c) {
    const float x = X(l);
    dl->AddLine(ImVec2(x, y_ramp + lane + 2), ImVec2(x, y_ramp + lane + 14 * sc), c, 2.0f * sc);
    dl->AddText(font, fpx, ImVec2(x + 3, y_ramp + lane + 4 * sc), c, name);
  };
  marker(s.road.merge_start_m, "merge start", IM_COL32(0, 90, 60, 255));
  marker(s.road.merge_by_m, "merge-by", IM_COL32(0, 90, 60, 255));
  marker(l_end, "lane end", IM_COL32(150, 20, 20, 255));
  // A distance ruler.
  {
    const float ry = b.y - fpx - 10 * sc;
    double tick = 50;
    if (span > 800) tick = 100;
    if (span < 150) tick = 20;
    for (double l = std::ceil(x0 / tick) * tick; l < x0 + span; l += tick) {
      dl->AddLine(ImVec2(X(l), ry), ImVec2(X(l), ry + 6 * sc), IM_COL32(40, 40, 40, 255), 1.5f);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.0f m", l);
      dl->AddText(font, fpx, ImVec2(X(l) + 2, ry + 4 * sc), IM_COL32(40, 40, 40, 255), buf);
    }
  }
  // Vehicles with their zones (bounds of the ego's front position, drawn in the ramp lane).
  for (std::size_t i = 0; i < d->vehicles.size() && i < s.vehicles.size(); ++i) {
    const auto& v = d->vehicles[i];
    if (v.t_s.empty()) continue;
    const double l = interp(v.t_s, v.l_m, t);
    const double cr = interp(v.t_s, v.cr_m, t), pr = interp(v.t_s, v.pr_m, t);
    const double pf = interp(v.t_s, v.pf_m, t), cf = interp(v.t_s, v.cf_m, t);
    const float zy0 = y_top + lane * 0.84f, zy1 = y_top + lane * 1.0f;
    if (cr < l_end) {
      dl->AddRectFilled(ImVec2(X(cr), zy0), ImVec2(X(std::min(cf, l_end)), zy1),
                        render::with_alpha(app.theme().palette.yellow, 170));
      dl->AddRectFilled(ImVec2(X(pr), zy0), ImVec2(X(std::min(pf, l_end)), zy1),
                        render::with_alpha(app.theme().palette.reddish_purple, 210));
    }
    const double len = s.vehicles[i].length_m;
    const ImVec2 p(X(l - len), y_top + lane * 0.15f), q(X(l), y_top + lane * 0.75f);
    dl->AddRectFilled(p, q, IM_COL32(235, 235, 235, 255), 2);
    dl->AddRect(p, q, IM_COL32(20, 20, 20, 255), 2, 0, 1.5f);
    dl->AddText(font, fpx, ImVec2(p.x, y_top - lane * 0.5f - fpx * 0.5f), IM_COL32(255, 255, 255, 255),
                s.vehicles[i].id.c_str());
  }
  // The egos: DMDP filled, IDM outlined.
  for (std::size_t e = 0; e < d->egos.size(); ++e) {
    const auto& eg = d->egos[e];
    if (eg.t_s.empty()) continue;
    const double l = interp(eg.t_s, eg.l_m, t);
    const bool merged = eg.merged && t >= eg.merge_t_s;
    const float y = merged ? y_top : y_ramp + ramp_gap(l);
    const std::uint32_t c = e == 0 ? app.theme().palette.blue : app.theme().palette.vermillion;
    const float inset = e == 0 ? 0.15f : 0.22f;
    const ImVec2 p(X(l - s.ego.length_m), y + lane * inset), q(X(l), y + lane * (1 - inset));
    if (e == 0) dl->AddRectFilled(p, q, c, 2);
    dl->AddRect(p, q, c, 2, 0, e == 0 ? 1.0f : 3.0f * sc);
    // An unsafe step at this time (within half a control period): a red frame and a label.
    const double half_T = 0.5 * s.planner.control_period_s;
    for (const double tu : eg.unsafe_t_s)
      if (std::abs(tu - t) <= half_T + 1e-9) {
        const ImVec2 grow(4 * sc, 4 * sc);
        dl->AddRect(ImVec2(p.x - grow.x, p.y - grow.y), ImVec2(q.x + grow.x, q.y + grow.y),
                    IM_COL32(215, 0, 0, 255), 3, 0, 3.0f * sc);
        dl->AddText(font, fpx, ImVec2(p.x, q.y + grow.y), IM_COL32(215, 0, 0, 255), "UNSAFE");
        break;
      }
    const std::uint32_t tc = e == 0 ? IM_COL32(170, 215, 255, 255) : IM_COL32(255, 190, 140, 255);
    dl->AddText(font, fpx, ImVec2(q.x + 4, e == 0 ? p.y - fpx * 0.9f : q.y - fpx * 0.1f), tc,
                eg.planner.c_str());
  }
  dl->Flags = saved_flags;
  dl->PopClipRect();
  // Readout.
  std::string text = fmt("t = %.1f s", t);
  for (const auto& eg : d->egos)
    text += "\n" + eg.planner + fmt(": l = %.1f m", interp(eg.t_s, eg.l_m, t)) +
            fmt(", v = %.1f km/h", interp(eg.t_s, eg.v_mps, t) * kKmh) +
            (eg.merged && t >= eg.merge_t_s ? ", merged" : "") +
            (eg.safety_note.empty() ? "" : "\n  UNSAFE: " + eg.safety_note);
  const ImVec2 ts = font != nullptr ? font->CalcTextSizeA(fpx, 1e9f, 0, text.c_str()) : ImVec2(0, 0);
  dl->AddRectFilled(ImVec2(a.x + 6, a.y + 6), ImVec2(a.x + 14 + ts.x, a.y + 12 + ts.y),
                    IM_COL32(255, 255, 255, 220), 3);
  dl->AddText(font, fpx, ImVec2(a.x + 10, a.y + 9), IM_COL32(20, 20, 20, 255), text.c_str());
  // Legend.
  const char* legend = "zones (ego front bounds):  caution  prohibited";
  const ImVec2 ls = font != nullptr ? font->CalcTextSizeA(fpx, 1e9f, 0, legend) : ImVec2(0, 0);
  const ImVec2 la(b.x - ls.x - 16, b.y - 2 * fpx - 26 * sc);
  dl->AddRectFilled(ImVec2(la.x - 4, la.y - 3), ImVec2(b.x - 6, la.y + ls.y + 3),
                    IM_COL32(255, 255, 255, 220), 3);
  dl->AddText(font, fpx, la, IM_COL32(20, 20, 20, 255), legend);
}

void view_birdseye(AppState& app, ImVec2 size, bool large) {
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("birdseye", size);
  track(app, "birdseye");
  if (ImGui::IsItemHovered() && ImGui::GetIO().MouseWheel != 0)
    app.birdseye_span_m = std::clamp(
        app.birdseye_span_m * std::pow(0.85, static_cast<double>(ImGui::GetIO().MouseWheel)), 60.0,
        3000.0);
  draw_birdseye(app, ImGui::GetWindowDrawList(), p0, ImVec2(p0.x + size.x, p0.y + size.y), large);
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
  const double end = play_end(app);
  const double T = app.result ? app.result->scenario.planner.control_period_s : 0.1;
  if (button(app, app.play.playing ? "Pause" : "Play", ImVec2(70 * app.ui_scale, 0))) {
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
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 330 * app.ui_scale);
  double t = app.play.t_s;
  const double lo = 0, hi = std::max(end, 0.1);
  if (ImGui::SliderScalar("##time", ImGuiDataType_Double, &t, &lo, &hi, "t = %.2f s"))
    app.play.t_s = t;
  track(app, "Time");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90 * app.ui_scale);
  static const double kSpeeds[] = {0.25, 0.5, 1, 2, 4, 8};
  static const char* kNames[] = {"0.25x", "0.5x", "1x", "2x", "4x", "8x"};
  int cur = 2;
  for (int i = 0; i < 6; ++i)
    if (std::abs(kSpeeds[i] - app.play.speed) < 1e-9) cur = i;
  if (ImGui::Combo("speed", &cur, kNames, 6)) app.play.speed = kSpeeds[cur];
  track(app, "Playback speed");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110 * app.ui_scale);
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
