#pragma once
// From FigureData to PNG files: one OffscreenContext, one frame set per figure.
#include <filesystem>
#include <string>
#include <vector>

#include "render/figure_data.hpp"
#include "render/figures.hpp"
#include "render/image.hpp"
#include "render/osmesa_context.hpp"

namespace merge::render {

/// The plot style for a context: its fonts, sizes scaled like its fonts.
PlotStyle make_style(const OffscreenContext& ctx);

/// Renders one figure over the whole image. `layout` (optional) receives the axis mapping.
Image render_figure(OffscreenContext& ctx, FigureKind kind, const FigureData& data,
                    FigureLayout* layout = nullptr, const FigureView& view = {});

struct RenderedFigure {
  FigureKind kind;
  std::string file;     // file name inside the output folder
  double render_ms = 0; // [ms] draw + GL render + read-back (the PNG is encoded in parallel)
};

/// Renders the available figures of `kinds` (all when empty) to DIR/<scenario>_<figure>.png.
/// Figures the data cannot show (no value map, no plan times) are skipped. Returns false and sets
/// *error on the first failure.
bool render_to_files(OffscreenContext& ctx, const FigureData& data,
                     const std::vector<FigureKind>& kinds, const std::string& dir,
                     std::vector<RenderedFigure>* out, std::string* error);

/// Writes `text` to `path` through a temporary file in the same folder and a rename: the file is
/// whole or untouched. Returns false and sets *error on failure.
bool write_text_atomically(const std::filesystem::path& path, const std::string& text, std::string* error);

/// Writes the available figures of `kinds` (all when empty) as SVG, DIR/<scenario>_<figure>.svg,
/// at the context's size (figure_svg.hpp). Returns false and sets *error on the first failure.
bool render_svg_files(OffscreenContext& ctx, const FigureData& data,
                      const std::vector<FigureKind>& kinds, const std::string& dir, std::string* error);

/// One scenario's section of the report.
struct ReportSection {
  const FigureData* data = nullptr;
  std::vector<RenderedFigure> figures;
  double simulate_ms = 0;  // [ms] simulations and value-map plan
  double render_ms = 0;    // [ms] all its figures
};

/// Writes DIR/report.md: per scenario its description, the metric table and the figures.
bool write_report(const std::string& dir, const std::vector<ReportSection>& sections,
                  const std::string& command_line, std::string* error);

/// The Markdown metric table of one scenario.
std::string metrics_markdown(const MetricTable& t);

}  // namespace merge::render
