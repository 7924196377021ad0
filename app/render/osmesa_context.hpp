#pragma once
// A headless OpenGL context (OSMesa, llvmpipe) with its own Dear ImGui context and the real ImGui
// OpenGL3 renderer. No DISPLAY, no GLFW: this is what `merge-studio render` and the tests use.
//
//   std::string err;
//   auto ctx = merge::render::OffscreenContext::create({1600, 900}, &err);
//   Image img = ctx->render([&](ImDrawList* dl, ImVec2 size) { ... draw ... });
//   write_png(img, "out.png", &err);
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
};

class OffscreenContext {
 public:
  /// Creates the OSMesa context, loads GL through OSMesaGetProcAddress, creates an ImGui context,
  /// loads the fonts (DejaVu Sans if present, ImGui's default font otherwise) and initialises the
  /// OpenGL3 backend. Returns nullptr and sets *error on failure.
  static std::unique_ptr<OffscreenContext> create(const OffscreenOptions& options,
                                                  std::string* error);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  const Fonts& fonts() const { return fonts_; }
  /// True when DejaVu Sans was found (otherwise ImGui's built-in font is used, scaled).
  bool has_dejavu() const { return has_dejavu_; }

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
  Fonts fonts_;
  bool has_dejavu_ = false;
};

/// The DejaVu Sans file used for text, or "" if it is not installed.
std::string find_font_file(bool bold);

}  // namespace merge::render
