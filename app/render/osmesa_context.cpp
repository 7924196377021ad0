#include "render/osmesa_context.hpp"

#include <GL/osmesa.h>
#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/gl_loader.hpp"
#include "render/plot_assets.hpp"
#include "render/plot_fonts.hpp"

namespace merge::render {

namespace {
GlProc osmesa_get_proc(const char* name) {
  // OSMESAproc and GlProc are both void(*)(); the cast only names the same type differently.
  return reinterpret_cast<GlProc>(OSMesaGetProcAddress(name));
}
}  // namespace

struct OffscreenContext::Impl {
  OSMesaContext osmesa = nullptr;
  std::vector<unsigned char> buffer;  // OSMesa's colour buffer (RGBA8)
  ImGuiContext* imgui = nullptr;
  bool backend = false;

  ~Impl() {
    if (imgui != nullptr) {
      ImGui::SetCurrentContext(imgui);
      if (backend) ImGui_ImplOpenGL3_Shutdown();
      ImGui::DestroyContext(imgui);
    }
    if (osmesa != nullptr) OSMesaDestroyContext(osmesa);
  }
};

namespace {
// The theme and the fonts of the assets folder into *style (fonts scaled by `scale`).
bool load_assets(const OffscreenOptions& options, float scale, PlotStyle* style,
                 bool* has_text_font, std::string* error) {
  PlotAssets loaded;
  if (!load_plot_assets(options.assets_dir, &loaded, error)) return false;
  *style = loaded.theme;
  const assets::FontFiles& files = loaded.fonts;
  Fonts& fonts = style->fonts;
  fonts.tick_px = std::round(fonts.tick_px * scale);
  fonts.label_px = std::round(fonts.label_px * scale);
  fonts.title_px = std::round(fonts.title_px * scale);
  ImFontAtlas& atlas = *ImGui::GetIO().Fonts;
  *has_text_font = add_plot_fonts(atlas, files, &fonts);
  if (!*has_text_font) {
    atlas.Clear();
    add_builtin_plot_fonts(atlas, fonts.label_px, &fonts);
  }
  style->scale = fonts.label_px / 20.0f;
  return true;
}
}  // namespace

std::unique_ptr<OffscreenContext> OffscreenContext::create(const OffscreenOptions& options,
                                                           std::string* error) {
  auto fail = [&](const std::string& m) -> std::unique_ptr<OffscreenContext> {
    if (error != nullptr) *error = m;
    return nullptr;
  };
  if (options.width < 16 || options.height < 16 || options.width > 8192 ||
      options.height > 8192)
    return fail("image size " + std::to_string(options.width) + "x" +
                std::to_string(options.height) + " is outside 16x16 .. 8192x8192");

  std::unique_ptr<OffscreenContext> self(new OffscreenContext());
  self->impl_ = std::make_unique<Impl>();
  Impl& impl = *self->impl_;
  self->width_ = options.width;
  self->height_ = options.height;

  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl.osmesa = OSMesaCreateContextAttribs(attribs, nullptr);
  if (impl.osmesa == nullptr) return fail("OSMesaCreateContextAttribs failed (GL 3.3 core)");
  impl.buffer.assign(static_cast<std::size_t>(options.width) *
                         static_cast<std::size_t>(options.height) * 4,
                     0);
  if (OSMesaMakeCurrent(impl.osmesa, impl.buffer.data(), GL_UNSIGNED_BYTE, options.width,
                        options.height) == 0)
    return fail("OSMesaMakeCurrent failed");
  if (!load_gl(&osmesa_get_proc))
    return fail("cannot load OpenGL 3 functions through OSMesaGetProcAddress");

  IMGUI_CHECKVERSION();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  impl.imgui = ImGui::CreateContext();
  ImGui::SetCurrentContext(impl.imgui);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  io.DisplaySize = ImVec2(static_cast<float>(options.width), static_cast<float>(options.height));

  float scale = options.font_scale;
  if (scale <= 0.0f)
    scale = std::clamp(std::min(static_cast<float>(options.width) / 1600.0f,
                                static_cast<float>(options.height) / 900.0f),
                       0.6f, 2.5f);
  std::string assets_error;
  if (!load_assets(options, scale, &self->style_, &self->has_text_font_, &assets_error)) {
    if (previous != nullptr) ImGui::SetCurrentContext(previous);
    return fail(assets_error);
  }

  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
    if (previous != nullptr) ImGui::SetCurrentContext(previous);
    return fail("ImGui_ImplOpenGL3_Init failed");
  }
  impl.backend = true;
  if (previous != nullptr) ImGui::SetCurrentContext(previous);
  // Two empty frames: the backend creates its shaders and the font texture on the first one,
  // so that every later capture comes after at least two frames of this context.
  self->render(nullptr, 2);
  return self;
}

OffscreenContext::~OffscreenContext() {
  if (impl_ && impl_->osmesa != nullptr)
    OSMesaMakeCurrent(impl_->osmesa, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_);
}

Image OffscreenContext::render(const DrawFn& draw, int frames) {
  Impl& impl = *impl_;
  OSMesaMakeCurrent(impl.osmesa, impl.buffer.data(), GL_UNSIGNED_BYTE, width_, height_);
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(impl.imgui);
  ImGuiIO& io = ImGui::GetIO();
  const float w = static_cast<float>(width_), h = static_cast<float>(height_);
  frames = std::max(frames, 1);
  for (int f = 0; f < frames; ++f) {
    io.DisplaySize = ImVec2(w, h);
    io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
    io.DeltaTime = 1.0f / 60.0f;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    if (draw) draw(dl, w, h);
    ImGui::Render();
    gl_viewport(0, 0, width_, height_);
    gl_clear_color(1.0f, 1.0f, 1.0f, 1.0f);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
  Image image = gl_read_image(width_, height_);
  if (previous != nullptr && previous != impl.imgui) ImGui::SetCurrentContext(previous);
  return image;
}

}  // namespace merge::render
