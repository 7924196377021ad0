// The GUI's fonts, through the one text font loader shared with the PNG figures
// (assets/fonts.hpp, render/plot_fonts.hpp), and its ImGui style.
#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <cmath>

#include "app_state.hpp"
#include "assets/fonts.hpp"
#include "render/plot_fonts.hpp"

namespace merge::gui {

void apply_style(float scale) {
  ImGuiStyle st;
  ImGui::StyleColorsLight(&st);
  st.WindowRounding = 0;
  st.FrameRounding = 3;
  st.GrabRounding = 3;
  st.FrameBorderSize = 1;
  st.Colors[ImGuiCol_PopupBg].w = 1.0f;  // dialogs and menus are opaque: nothing shows through
  st.ScaleAllSizes(scale);
  ImGui::GetStyle() = st;
}

namespace {

// The fonts of assets/fonts.json at the UI scale; false (atlas to be cleared) if one is missing.
bool add_text_fonts(ImFontAtlas& atlas, const assets::FontFiles& files, float s, GuiFonts& f) {
  f.ui = assets::add_font(atlas, files.regular, std::round(16 * s));
  f.ui_large = assets::add_font(atlas, files.regular, std::round(28 * s));
  return f.ui != nullptr && f.ui_large != nullptr &&
         render::add_plot_fonts(atlas, files, &f.plot) &&
         render::add_plot_fonts(atlas, files, &f.plot_large);
}

}  // namespace

void load_fonts(AppState& app) {
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  const float s = app.ui_scale;
  GuiFonts f;
  auto px = [&](float v) { return std::round(v * s); };
  f.plot.tick_px = px(14);
  f.plot.label_px = px(15);
  f.plot.title_px = px(17);
  f.plot_large.tick_px = px(22);
  f.plot_large.label_px = px(24);
  f.plot_large.title_px = px(28);
  f.text_font = add_text_fonts(*io.Fonts, app.assets.fonts, s, f);
  if (!f.text_font) {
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
