#pragma once
// Figures as SVG: the shapes a figure draws (the draw list's untextured triangles, without
// anti-aliasing fringes) as filled paths, one per run of one colour under one clip rectangle,
// and its text as <text> elements in the plot font's family (DejaVu Sans). The same drawing code
// as the PNGs, so an SVG shows what the PNG shows at the same size.
//
//   std::string svg = figure_svg(FigureKind::kPositionTime, data, style, view, ImVec2(1200, 800));
#include <imgui.h>

#include <cstdint>
#include <string>
#include <vector>

#include "render/figures.hpp"

namespace merge::render {

/// One text drawn by draw_text / draw_text_vertical while a TextRecorder is active.
struct SvgText {
  std::string text;
  ImVec2 pos{0, 0};          // [px] top left of the line (horizontal), or its centre (vertical)
  float px = 0;              // [px] font size
  float ascent_px = 0;       // [px] baseline below the top of the line
  std::uint32_t colour = 0;  // ImGui's ABGR
  bool bold = false;
  bool vertical = false;     // rotated 90 degrees counter-clockwise about pos
  ImVec2 clip_min{0, 0}, clip_max{0, 0};
};

/// While it lives, every text drawn (on this thread) is also appended to *out; `bold_font` is
/// the font whose text is bold (the title's).
class TextRecorder {
 public:
  TextRecorder(std::vector<SvgText>* out, const ImFont* bold_font);
  ~TextRecorder();
  TextRecorder(const TextRecorder&) = delete;
  TextRecorder& operator=(const TextRecorder&) = delete;
};

/// Called by draw_text: records the text if a TextRecorder is active.
void record_text(const ImDrawList& dl, const ImFont* font, float px, ImVec2 pos, std::uint32_t colour,
                 const std::string& text, bool vertical);

/// The SVG document of a draw list (its untextured triangles; textured ones, the glyphs, are
/// left to `texts`) of size `size` px. `white_uv` is the font atlas's white pixel, the UV of
/// every untextured vertex.
std::string svg_document(const ImDrawList& dl, const std::vector<SvgText>& texts, ImVec2 size,
                         ImVec2 white_uv);

/// A drawing recorded for SVG: what is drawn into draw_list() (no anti-aliasing fringes, the font
/// atlas bound) and every text drawn meanwhile on this thread, made a document by document().
/// For drawings of more than one figure, or a figure with overlays:
///
///   SvgDrawing svg(ImVec2(1200, 800), style.fonts.title);
///   plot_figure(k, svg.draw_list(), ImVec2(0, 0), ImVec2(1200, 800), data, style, view);
///   std::string doc = svg.document();
class SvgDrawing {
 public:
  SvgDrawing(ImVec2 size_px, const ImFont* bold_font);
  SvgDrawing(const SvgDrawing&) = delete;
  SvgDrawing& operator=(const SvgDrawing&) = delete;
  ImDrawList* draw_list() { return &dl_; }
  /// The SVG document of what was drawn so far.
  std::string document() const;

 private:
  ImDrawList dl_;
  std::vector<SvgText> texts_;
  TextRecorder recorder_;
  ImVec2 size_px_;
};

/// Figure k of `d` drawn at `size` px as an SVG document (needs a current ImGui context whose
/// fonts are those of `style`).
std::string figure_svg(FigureKind k, const FigureData& d, const PlotStyle& style,
                       const FigureView& view, ImVec2 size);

}  // namespace merge::render
