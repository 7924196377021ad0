#pragma once
// What the plots read from the assets folder, once per program: the plot theme and the font
// files. The offscreen context and the GUI both start from load_plot_assets.
#include <filesystem>
#include <string>

#include "assets/fonts.hpp"
#include "render/plot_style.hpp"

namespace merge::render {

struct PlotAssets {
  std::filesystem::path dir;  // fonts.json, theme.json, icon.png
  PlotStyle theme;            // theme.json (its fonts unset)
  assets::FontFiles fonts;    // the files fonts.json names ("" when not installed)
};

/// Reads the assets folder `dir` ("" = assets::find_assets_dir()): the theme and the font files.
/// Returns false and sets *error (the folder searched, or the file and field) on failure.
bool load_plot_assets(const std::filesystem::path& dir, PlotAssets* out, std::string* error);

}  // namespace merge::render
