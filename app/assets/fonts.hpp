#pragma once
// The text fonts of merge-studio, for the GUI and the PNG figures alike. assets/fonts.json names
// them as fontconfig patterns ("DejaVu Sans:style=Bold"), tried in order; fontconfig finds the
// installed files. add_font is the one way text fonts enter an ImGui atlas: the same rasteriser
// settings and the same glyph ranges everywhere, so a label renders the same in both.
#include <filesystem>
#include <string>

#include <imgui.h>

namespace merge::assets {

/// Font files for the two weights; "" when no installed font matched.
struct FontFiles {
  std::string regular, bold;
};

/// The file of the installed font fontconfig matches to `pattern`, when its family is the
/// pattern's (fontconfig substitutes another family rather than fail: that counts as no match).
/// "" if none.
std::string match_font(const std::string& pattern);

/// Reads the manifest `fonts_json` ({"regular": [patterns], "bold": [patterns]}) and matches its
/// patterns. A weight without a match stays "" (a missing bold face falls back to the regular
/// one). Returns false and sets *error when the manifest cannot be read or is malformed.
bool find_fonts(const std::filesystem::path& fonts_json, FontFiles* files, std::string* error);

/// The glyph ranges every text font is loaded with: Basic Latin and Latin-1, Greek, general
/// punctuation (dashes), super- and subscripts, arrows and the minus sign.
const ImWchar* glyph_ranges();

/// Adds `file` at `size_px` to `atlas` with the shared settings and glyph_ranges(). Returns
/// nullptr (adding nothing) when `file` is empty or not a readable file.
ImFont* add_font(ImFontAtlas& atlas, const std::string& file, float size_px);

}  // namespace merge::assets
