// Export of the figure on screen: its data as CSV and the figure as SVG (the same drawing, view
// and size, as vectors; without the editor's playback line and badge) at once, and its pixels as
// PNG once the frame is rendered (what the user sees: the zoom and pan, the playback line, the
// stale badge).
#include <filesystem>
#include <fstream>

#include "render/figure_csv.hpp"
#include "render/figure_svg.hpp"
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
  const auto it = app.items.find(item);
  if (it == app.items.end()) return;
  const ImVec2 size(it->second.max.x - it->second.min.x, it->second.max.y - it->second.min.y);
  const std::string svg = render::figure_svg(k, *display_figures(app), ui::plot_style(app, false),
                                             app.views[item], size);  // what the figure draws
  if (!write_atomic(stem + ".svg", svg, &err)) {
    app.status = "Export failed: " + err;
    return;
  }
  const auto png = app.items.find(png_item);
  const AppState::Rect& shot = png != app.items.end() ? png->second : it->second;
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
