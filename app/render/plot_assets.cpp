#include "render/plot_assets.hpp"

#include "assets/asset_dir.hpp"
#include "render/theme.hpp"

namespace merge::render {

bool load_plot_assets(const std::filesystem::path& dir, PlotAssets* out, std::string* error) {
  PlotAssets a;
  a.dir = dir.empty() ? assets::find_assets_dir(error) : dir;
  if (a.dir.empty() || !load_theme(a.dir / "theme.json", &a.theme, error) ||
      !assets::find_fonts(a.dir / "fonts.json", &a.fonts, error))
    return false;
  *out = std::move(a);
  return true;
}

}  // namespace merge::render
