#include "assets/fonts.hpp"

#include <fontconfig/fontconfig.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

namespace merge::assets {
namespace {

bool same_name(const char* a, const char* b) {
  const std::string x(a), y(b);
  return x.size() == y.size() &&
         std::equal(x.begin(), x.end(), y.begin(), [](unsigned char p, unsigned char q) {
           return std::tolower(p) == std::tolower(q);
         });
}

const char* as_chars(const FcChar8* s) { return reinterpret_cast<const char*>(s); }

// True if `font` has a family name equal to `family`.
bool has_family(FcPattern* font, const char* family) {
  FcChar8* name = nullptr;
  for (int i = 0; FcPatternGetString(font, FC_FAMILY, i, &name) == FcResultMatch; ++i)
    if (same_name(as_chars(name), family)) return true;
  return false;
}

struct FcDeleter {
  void operator()(FcPattern* p) const { FcPatternDestroy(p); }
  void operator()(FcConfig* c) const { FcConfigDestroy(c); }
};
using Pattern = std::unique_ptr<FcPattern, FcDeleter>;
using Config = std::unique_ptr<FcConfig, FcDeleter>;

std::string match_in(FcConfig* config, const std::string& pattern) {
  Pattern wanted(FcNameParse(reinterpret_cast<const FcChar8*>(pattern.c_str())));
  if (!wanted) return {};
  FcChar8* family = nullptr;
  if (FcPatternGetString(wanted.get(), FC_FAMILY, 0, &family) != FcResultMatch) return {};
  const std::string wanted_family = as_chars(family);
  FcConfigSubstitute(config, wanted.get(), FcMatchPattern);
  FcDefaultSubstitute(wanted.get());
  FcResult result = FcResultNoMatch;
  Pattern font(FcFontMatch(config, wanted.get(), &result));
  if (!font || result != FcResultMatch || !has_family(font.get(), wanted_family.c_str())) return {};
  FcChar8* file = nullptr;
  if (FcPatternGetString(font.get(), FC_FILE, 0, &file) != FcResultMatch) return {};
  return as_chars(file);
}

// Sets *file to the match of the first pattern of manifest entry `key` that has one (left "" if
// none has); false, with *error, when the entry is not a non-empty list of strings.
bool first_match(FcConfig* config, const nlohmann::json& manifest, const char* key,
                 std::string* file, std::string* error) {
  const auto it = manifest.find(key);
  if (it == manifest.end() || !it->is_array() || it->empty()) {
    *error = std::string("\"") + key + "\" must be a non-empty list of fontconfig patterns";
    return false;
  }
  for (const auto& p : *it) {
    if (!p.is_string()) {
      *error = std::string("\"") + key + "\": every entry must be a string";
      return false;
    }
    if (file->empty()) *file = match_in(config, p.get<std::string>());
  }
  return true;
}

}  // namespace

std::string match_font(const std::string& pattern) {
  Config config(FcInitLoadConfigAndFonts());
  if (!config) return {};
  return match_in(config.get(), pattern);
}

bool find_fonts(const std::filesystem::path& fonts_json, FontFiles* files, std::string* error) {
  std::string problem;
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = fonts_json.string() + ": " + m;
    return false;
  };
  std::ifstream in(fonts_json);
  if (!in) return fail("cannot be read");
  const nlohmann::json manifest = nlohmann::json::parse(in, nullptr, false);
  if (manifest.is_discarded() || !manifest.is_object()) return fail("is not a JSON object");
  for (const auto& [key, value] : manifest.items())
    if (key != "regular" && key != "bold") return fail("unknown field \"" + key + "\"");
  Config config(FcInitLoadConfigAndFonts());
  if (!config) return fail("fontconfig could not be initialised");
  FontFiles found;
  if (!first_match(config.get(), manifest, "regular", &found.regular, &problem) ||
      !first_match(config.get(), manifest, "bold", &found.bold, &problem))
    return fail(problem);
  if (found.bold.empty()) found.bold = found.regular;
  *files = found;
  return true;
}

const ImWchar* glyph_ranges() {
  static const ImWchar kRanges[] = {0x0020, 0x00FF,   // Basic Latin, Latin-1 (superscript 2, 3)
                                    0x0370, 0x03FF,   // Greek
                                    0x2010, 0x2027,   // dashes, quotes, bullets
                                    0x2070, 0x209F,   // superscripts and subscripts
                                    0x2190, 0x21FF,   // arrows
                                    0x2212, 0x2212,   // minus sign
                                    0};
  return kRanges;
}

ImFont* add_font(ImFontAtlas& atlas, const std::string& file, float size_px) {
  std::error_code ec;
  if (file.empty() || !std::filesystem::is_regular_file(file, ec)) return nullptr;
  ImFontConfig cfg;  // ImGui asserts on an unreadable file: checked above
  cfg.OversampleH = 2;
  cfg.OversampleV = 2;
  cfg.PixelSnapH = false;
  cfg.GlyphRanges = glyph_ranges();
  return atlas.AddFontFromFileTTF(file.c_str(), size_px, &cfg);
}

}  // namespace merge::assets
