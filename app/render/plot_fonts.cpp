#include "render/plot_fonts.hpp"

namespace merge::render {

bool add_plot_fonts(ImFontAtlas& atlas, const assets::FontFiles& files, Fonts* fonts) {
  Fonts f = *fonts;
  f.tick = assets::add_font(atlas, files.regular, f.tick_px);
  f.label = assets::add_font(atlas, files.regular, f.label_px);
  f.title = assets::add_font(atlas, files.bold.empty() ? files.regular : files.bold, f.title_px);
  if (f.tick == nullptr || f.label == nullptr || f.title == nullptr) {
    fonts->tick = fonts->label = fonts->title = nullptr;
    return false;
  }
  *fonts = f;
  return true;
}

void add_builtin_plot_fonts(ImFontAtlas& atlas, float size_px, Fonts* fonts) {
  ImFontConfig cfg;
  cfg.SizePixels = size_px;
  ImFont* f = atlas.AddFontDefault(&cfg);
  fonts->tick = fonts->label = fonts->title = f;
}

}  // namespace merge::render
