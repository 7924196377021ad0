#pragma once
// The three plot fonts (ticks, labels, bold title) of a PlotStyle, loaded through the one text
// font loader (assets/fonts.hpp) by the offscreen context and by the GUI alike.
#include <imgui.h>

#include "assets/fonts.hpp"
#include "render/plot_style.hpp"

namespace merge::render {

/// Adds the tick and label fonts (regular) and the title font (bold) at the sizes in *fonts
/// (tick_px, label_px, title_px) and sets its handles. Returns false, with the handles null, when
/// `files` has no regular face or a font cannot be loaded.
bool add_plot_fonts(ImFontAtlas& atlas, const assets::FontFiles& files, Fonts* fonts);

/// ImGui's built-in font at `size_px` for all three (when no text font was found).
void add_builtin_plot_fonts(ImFontAtlas& atlas, float size_px, Fonts* fonts);

}  // namespace merge::render
