// Export of the figure on screen: its data as CSV and the figure as SVG (the same drawing, view
// and size as vectors, the playback line and the stale badge, both panes when side by side) at
// once, and its pixels as PNG once the frame is rendered.
#include <filesystem>
#include <fstream>

#include "render/figure_csv.hpp"
#include "render/figure_svg.hpp"
#include "render/plot_canvas.hpp"
#include "ui_internal.hpp"

namespace fs = std::filesystem;

namespace merge::gui {

namespace {

// <folder of the scenario file (or the working folder)>/<scenario name>_<figure>
std::string export_stem(const AppState& app, render::FigureKind k) {
  const fs::path dir = app.doc.path.empty() ? fs::current_path() : fs::path(app.doc.path).parent_path();
  const std::string name = app.doc.scenario.name.empty() ? "scenario" : app.doc.scenario.name;
  return (dir / (name + "_" + render::figure_name(k))).string();
}

render::Image crop(const render::Image& img, ImVec2 min, ImVec2 max) {
  const int x0 = std::clamp(static_cast<int>(min.x), 0, img.width);
  const int y0 = std::clamp(static_cast<int>(min.y), 0, img.height);
  const int x1 = std::clamp(static_cast<int>(max.x), x0, img.width);
  const int y1 = std::clamp(static_cast<int>(max.y), y0, img.height);
  render::Image out;
  out.width = x1 - x0;
  out.height = y1 - y0;
  out.rgba.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 4);
  for (int y = 0; y < out.height; ++y)
    std::copy_n(img.rgba.begin() + (static_cast<std::ptrdiff_t>(y0 + y) * img.width + x0) * 4,
                out.width * 4, out.rgba.begin() + static_cast<std::ptrdiff_t>(y) * out.width * 4);
  return out;
}

// One figure of the SVG at [p0, p0 + size], with the editor's overlays.
void svg_pane(const AppState& app, render::FigureKind k, ImDrawList* dl, ImVec2 p0, ImVec2 size,
              const render::FigureData& d, const render::FigureView& view, bool current) {
  const render::PlotStyle st = ui::plot_style(app, false);
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  if (!render::figure_available(k, d)) {
    ui::draw_placeholder(dl, p0, p1, "Not available for this run");
    return;
  }
  const render::FigureLayout layout = render::plot_figure(k, dl, p0, p1, d, st, view);
  ui::draw_figure_overlays(app, k, dl, layout, st, p0, p1, current);
}

// The SVG of the figure as the item `item` (of `size` px) shows it: overlaid, or both panes.
std::string shown_svg(AppState& app, render::FigureKind k, const std::string& item, ImVec2 size,
                      bool side_by_side) {
  const ImFont* bold = ui::plot_style(app, false).fonts.title;
  if (!side_by_side) {
    render::SvgDrawing svg(size, bold);
    svg_pane(app, k, svg.draw_list(), ImVec2(0, 0), size, *display_figures(app), app.views[item], true);
    return svg.document();
  }
  // laid out before the recording starts: the layout draws unseen text of its own
  const ui::SideBySide l = ui::side_by_side_layout(app, k, item, size);
  render::SvgDrawing svg(size, bold);
  ImDrawList* dl = svg.draw_list();
  const std::uint32_t text = ImGui::GetColorU32(ImGuiCol_Text);
  render::draw_text(dl, ImGui::GetFont(), ImGui::GetFontSize(), ImVec2(0, 0), text, l.title_a);
  svg_pane(app, k, dl, ImVec2(0, l.title_px), l.size_a, app.pin.a, l.limits, false);
  render::draw_text(dl, ImGui::GetFont(), ImGui::GetFontSize(), ImVec2(l.x_now_px, 0), text,
                    l.title_now);
  svg_pane(app, k, dl, ImVec2(l.x_now_px, l.title_px), l.size_now, *ui::figures(app), l.limits,
           true);
  return svg.document();
}

}  // namespace

void export_figure(AppState& app, render::FigureKind k, const std::string& item,
                   const std::string& png_item) {
  const render::FigureData* d = ui::figures(app);
  const std::string stem = export_stem(app, k);
  const std::string csv = d != nullptr ? render::figure_csv(k, *d) : "";
  std::string err;
  if (csv.empty() || !write_atomic(stem + ".csv", csv, &err)) {
    app.status = "Export failed: " + (csv.empty() ? std::string("no data in this figure") : err);
    return;
  }
  auto it = app.items.find(png_item);
  const bool side_by_side = png_item != item && it != app.items.end();
  if (it == app.items.end()) it = app.items.find(item);
  if (it == app.items.end()) return;
  const AppState::Rect& shot = it->second;
  const ImVec2 size(shot.max.x - shot.min.x, shot.max.y - shot.min.y);
  if (!write_atomic(stem + ".svg", shown_svg(app, k, item, size, side_by_side), &err)) {
    app.status = "Export failed: " + err;
    return;
  }
  app.figure_png = {stem + ".png", shot.min, shot.max, true};
  app.status = "Exported " + stem + ".csv and .svg";
}

void write_figure_png(AppState& app) {
  FigurePng& p = app.figure_png;
  if (!p.pending || !app.capture) return;
  p.pending = false;
  const ImVec2 s = ImGui::GetIO().DisplayFramebufferScale;  // window -> framebuffer pixels
  const ImVec2 min(p.min.x * s.x, p.min.y * s.y), max(p.max.x * s.x, p.max.y * s.y);
  std::string err;
  if (!render::write_png(crop(app.capture(), min, max), p.path, &err)) {
    app.status = "Export failed: " + err;
    return;
  }
  app.status = "Exported " + p.path + " and its .csv and .svg";
}

}  // namespace merge::gui
