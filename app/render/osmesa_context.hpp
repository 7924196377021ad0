#pragma once
// A headless OpenGL context (OSMesa, llvmpipe) with its own Dear ImGui context and the real ImGui
// OpenGL3 renderer. No DISPLAY, no GLFW: this is what `merge-studio render` and the tests use.
//
//   std::string err;
//   auto ctx = merge::render::OffscreenContext::create({1600, 900}, &err);
//   Image img = ctx->render([&](ImDrawList* dl, ImVec2 size) { ... draw ... });
//   write_png(img, "out.png", &err);
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "render/image.hpp"
#include "render/plot_style.hpp"

struct ImDrawList;
struct ImGuiContext;

namespace merge::render {

struct OffscreenOptions {
  int width = 1600, height = 900;  // [px]
  /// Font sizes are the defaults of FontSizes scaled by this; 0 = scale with the image,
  /// min(width/1600, height/900) clamped to [0.6, 2.5].
  float font_scale = 0.0f;
  /// The assets folder (theme.json, fonts.json); "" = assets::find_assets_dir().
  std::filesystem::path assets_dir;
};

class OffscreenContext {
 public:
  /// Creates the OSMesa context, loads GL through OSMesaGetProcAddress, creates an ImGui context,
  /// reads the theme and the fonts of the assets folder (the fonts of assets/fonts.json when
  /// installed, ImGui's built-in font otherwise) and initialises the OpenGL3 backend. Returns
  /// nullptr and sets *error on failure (no assets folder, a malformed theme, no GL context).
  static std::unique_ptr<OffscreenContext> create(const OffscreenOptions& options,
                                                  std::string* error);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  const Fonts& fonts() const { return style_.fonts; }
  /// The theme with this context's fonts, sizes scaled like its fonts.
  const PlotStyle& style() const { return style_; }
  /// True when a font of assets/fonts.json was found (otherwise ImGui's built-in font is used).
  bool has_text_font() const { return has_text_font_; }

  using DrawFn = std::function<void(ImDrawList* draw_list, float width, float height)>;
  /// Renders `frames` (>= 1) identical ImGui frames on a white background, calling `draw` with
  /// the background draw list of each, and reads back the last one. The context has already
  /// rendered two warm-up frames when create() returns (shaders, font texture), so one frame is
  /// enough; tests check that 1 and 3 frames give the same pixels.
  Image render(const DrawFn& draw, int frames = 1);

 private:
  OffscreenContext() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0, height_ = 0;
  PlotStyle style_;
  bool has_text_font_ = false;
};

}  // namespace merge::render
