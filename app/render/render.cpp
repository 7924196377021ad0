#include "render/render.hpp"

#include <chrono>
#include <filesystem>
#include <future>
#include <memory>

#include "render/figure_svg.hpp"

namespace merge::render {

PlotStyle make_style(const OffscreenContext& ctx) { return ctx.style(); }

Image render_figure(OffscreenContext& ctx, FigureKind kind, const FigureData& data,
                    FigureLayout* layout, const FigureView& view) {
  const PlotStyle style = make_style(ctx);
  return ctx.render([&](ImDrawList* dl, float w, float h) {
    FigureLayout l = plot_figure(kind, dl, ImVec2(0, 0), ImVec2(w, h), data, style, view);
    if (layout != nullptr) *layout = std::move(l);
  });
}

namespace {
// <scenario>_<figure><extension>, "figure_..." for data without a scenario name.
std::string figure_file_name(const FigureData& data, FigureKind k, const char* extension) {
  return (data.scenario.empty() ? std::string("figure") : data.scenario) + "_" + figure_name(k) + extension;
}

// `kinds`, or every figure when it is empty.
std::vector<FigureKind> kinds_or_all(const std::vector<FigureKind>& kinds) {
  if (!kinds.empty()) return kinds;
  return {std::begin(kAllFigures), std::end(kAllFigures)};
}
}  // namespace

bool render_to_files(OffscreenContext& ctx, const FigureData& data,
                     const std::vector<FigureKind>& kinds, const std::string& dir,
                     std::vector<RenderedFigure>* out, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    if (error != nullptr) *error = "cannot create " + dir + ": " + ec.message();
    return false;
  }
  const std::vector<FigureKind> list = kinds_or_all(kinds);
  // GL rendering stays on this thread (the context is current here); the PNG encoding of each
  // image, which costs about as much as its rendering, runs in the background meanwhile.
  struct Pending {
    RenderedFigure figure;
    std::future<std::string> written;  // "" or the error
  };
  std::vector<Pending> pending;
  for (FigureKind k : list) {
    if (!figure_available(k, data)) continue;
    const auto t0 = std::chrono::steady_clock::now();
    auto img = std::make_shared<Image>(render_figure(ctx, k, data));
    RenderedFigure f{k, figure_file_name(data, k, ".png"), 0.0};
    f.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const std::string path = (std::filesystem::path(dir) / f.file).string();
    pending.push_back({f, std::async(std::launch::async, [img, path] {
                         std::string e;
                         return write_png(*img, path, &e) ? std::string() : e;
                       })});
  }
  bool ok = true;
  for (auto& p : pending) {
    const std::string e = p.written.get();
    if (!e.empty() && ok) {
      ok = false;
      if (error != nullptr) *error = e;
    }
    if (out != nullptr) out->push_back(p.figure);
  }
  if (!ok) return false;
  return true;
}

bool render_svg_files(OffscreenContext& ctx, const FigureData& data,
                      const std::vector<FigureKind>& kinds, const std::string& dir, std::string* error) {
  const std::vector<FigureKind> list = kinds_or_all(kinds);
  const PlotStyle style = make_style(ctx);
  for (FigureKind k : list) {
    if (!figure_available(k, data)) continue;
    std::string svg;
    ctx.render([&](ImDrawList*, float w, float h) { svg = figure_svg(k, data, style, {}, ImVec2(w, h)); });
    const auto path = std::filesystem::path(dir) / figure_file_name(data, k, ".svg");
    if (!write_text_atomically(path, svg, error)) return false;
  }
  return true;
}

}  // namespace merge::render
