// Fonts: DejaVu Sans when installed (fonts-dejavu-core), ImGui's own font otherwise.
#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <cmath>

#include "app_state.hpp"
#include "render/osmesa_context.hpp"  // find_font_file

namespace merge::gui {

void apply_style(float scale) {
  ImGuiStyle st;
  ImGui::StyleColorsLight(&st);
  st.WindowRounding = 0;
  st.FrameRounding = 3;
  st.GrabRounding = 3;
  st.FrameBorderSize = 1;
  st.ScaleAllSizes(scale);
  ImGui::GetStyle() = st;
}

void load_fonts(AppState& app) {
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  const float s = app.ui_scale;
  const std::string regular = render::find_font_file(false);
  std::string bold = render::find_font_file(true);
  if (bold.empty()) bold = regular;
  GuiFonts f;
  auto px = [&](float v) { return std::round(v * s); };
  f.plot.tick_px = px(14);
  f.plot.label_px = px(15);
  f.plot.title_px = px(17);
  f.plot_large.tick_px = px(22);
  f.plot_large.label_px = px(24);
  f.plot_large.title_px = px(28);
  // ImGui aborts on a missing font file: only pass paths that exist.
  if (!regular.empty()) {
    ImFontConfig cfg;
    cfg.OversampleH = 2;
    cfg.OversampleV = 2;
    static const ImWchar ranges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2010, 0x2027,
                                     0x2070, 0x209F, 0x2190, 0x21FF, 0x2212, 0x2212, 0};
    f.ui = io.Fonts->AddFontFromFileTTF(regular.c_str(), px(16), &cfg, ranges);
    f.ui_large = io.Fonts->AddFontFromFileTTF(regular.c_str(), px(28), &cfg, ranges);
    f.plot.tick = io.Fonts->AddFontFromFileTTF(regular.c_str(), f.plot.tick_px, &cfg, ranges);
    f.plot.label = io.Fonts->AddFontFromFileTTF(regular.c_str(), f.plot.label_px, &cfg, ranges);
    f.plot.title = io.Fonts->AddFontFromFileTTF(bold.c_str(), f.plot.title_px, &cfg, ranges);
    f.plot_large.tick =
        io.Fonts->AddFontFromFileTTF(regular.c_str(), f.plot_large.tick_px, &cfg, ranges);
    f.plot_large.label =
        io.Fonts->AddFontFromFileTTF(regular.c_str(), f.plot_large.label_px, &cfg, ranges);
    f.plot_large.title =
        io.Fonts->AddFontFromFileTTF(bold.c_str(), f.plot_large.title_px, &cfg, ranges);
    f.dejavu = f.ui != nullptr && f.ui_large != nullptr && f.plot.tick != nullptr &&
               f.plot.title != nullptr && f.plot_large.title != nullptr;
  }
  if (!f.dejavu) {
    io.Fonts->Clear();
    ImFontConfig cfg;
    cfg.SizePixels = px(13);
    f.ui = io.Fonts->AddFontDefault(&cfg);
    ImFontConfig big;
    big.SizePixels = px(26);
    f.ui_large = io.Fonts->AddFontDefault(&big);
    f.plot.tick = f.plot.label = f.plot.title = f.ui;
    f.plot_large.tick = f.plot_large.label = f.plot_large.title = f.ui_large;
  }
  io.FontDefault = f.ui;
  app.fonts = f;
  apply_style(s);
}

void rebuild_fonts_if_needed(AppState& app) {
  if (!app.fonts_dirty) return;
  app.fonts_dirty = false;
  ImGui_ImplOpenGL3_DestroyFontsTexture();
  load_fonts(app);
  ImGui_ImplOpenGL3_CreateFontsTexture();
}

}  // namespace merge::gui
