// The assets folder: where it is found, the font manifest through fontconfig, the one text font
// loader, the plot theme and the window icon.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "assets/asset_dir.hpp"
#include "assets/fonts.hpp"
#include "render/image.hpp"
#include "render/osmesa_context.hpp"
#include "render/plot_assets.hpp"
#include "render/theme.hpp"

namespace fs = std::filesystem;
namespace ma = merge::assets;
namespace mr = merge::render;

namespace {

const fs::path kAssets = fs::path(MERGE_SOURCE_DIR) / "assets";
// Where Debian's fonts-dejavu-core (scripts/setup.sh) puts DejaVu Sans.
const fs::path kDejaVu = "/usr/share/fonts/truetype/dejavu";

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("merge_assets_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Sets an environment variable for one scope.
struct ScopedEnv {
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had_) setenv(name_, old_.c_str(), 1);
    else unsetenv(name_);
  }
  const char* name_;
  std::string old_;
  bool had_ = false;
};

std::string theme_error(const std::string& json) {
  mr::PlotStyle st;
  std::string err;
  EXPECT_FALSE(mr::parse_theme(json, &st, &err)) << json;
  return err;
}

}  // namespace

TEST(AssetDir, InstalledTreeFirstThenTheBuildTreeLink) {
  const auto path = ma::search_path("/opt/ms/bin");
  ASSERT_EQ(path.size(), 2u);
  EXPECT_EQ(path[0], fs::path("/opt/ms/share/merge-studio/assets"));
  EXPECT_EQ(path[1], fs::path("/opt/ms/bin/assets"));
}

TEST(AssetDir, TheSourceTreeFolderIsComplete) {
  EXPECT_EQ(ma::check_assets_dir(kAssets), "");
  const fs::path d = temp_dir("incomplete");
  write_text(d / "theme.json", "{}");
  const std::string problem = ma::check_assets_dir(d);
  EXPECT_NE(problem.find("fonts.json"), std::string::npos) << problem;
  EXPECT_NE(problem.find("icon.png"), std::string::npos) << problem;
  EXPECT_EQ(problem.find("theme.json"), std::string::npos) << problem;
  fs::remove_all(d);
}

TEST(AssetDir, FoundThroughTheLinkNextToThisTestProgram) {
  // tests/CMakeLists.txt links <build>/tests/assets to the source tree's assets/.
  unsetenv(ma::kAssetsEnv);
  std::string err;
  const fs::path dir = ma::find_assets_dir(&err);
  ASSERT_FALSE(dir.empty()) << err;
  EXPECT_EQ(fs::canonical(dir), fs::canonical(kAssets));
  EXPECT_EQ(dir, fs::weakly_canonical(ma::executable_dir() / "assets"));
}

TEST(AssetDir, TheEnvironmentOverridesAndMustBeComplete) {
  const fs::path d = temp_dir("env");
  for (const char* f : ma::kRequiredFiles) fs::copy_file(kAssets / f, d / f);
  {
    ScopedEnv env(ma::kAssetsEnv, d.string());
    std::string err;
    EXPECT_EQ(ma::find_assets_dir(&err), d) << err;
  }
  fs::remove(d / "icon.png");
  {
    ScopedEnv env(ma::kAssetsEnv, d.string());
    std::string err;
    EXPECT_TRUE(ma::find_assets_dir(&err).empty());
    EXPECT_NE(err.find(ma::kAssetsEnv), std::string::npos) << err;
    EXPECT_NE(err.find("icon.png"), std::string::npos) << err;
  }
  fs::remove_all(d);
}

TEST(Fonts, TheManifestResolvesToDejaVuThroughFontconfig) {
  if (!fs::exists(kDejaVu / "DejaVuSans.ttf")) GTEST_SKIP() << "fonts-dejavu-core is not installed";
  ma::FontFiles files;
  std::string err;
  ASSERT_TRUE(ma::find_fonts(kAssets / "fonts.json", &files, &err)) << err;
  EXPECT_EQ(fs::canonical(files.regular), fs::canonical(kDejaVu / "DejaVuSans.ttf"));
  EXPECT_EQ(fs::canonical(files.bold), fs::canonical(kDejaVu / "DejaVuSans-Bold.ttf"));
}

TEST(Fonts, AFamilyThatIsNotInstalledIsNoMatchNotASubstitute) {
  EXPECT_EQ(ma::match_font("No Such Family Merge Studio:style=Bold"), "");
  const fs::path d = temp_dir("fonts");
  write_text(d / "fonts.json", R"({"regular": ["No Such Family Merge Studio"], "bold": ["Nope"]})");
  ma::FontFiles files{"x", "y"};
  std::string err;
  ASSERT_TRUE(ma::find_fonts(d / "fonts.json", &files, &err)) << err;
  EXPECT_EQ(files.regular, "");
  EXPECT_EQ(files.bold, "");
  fs::remove_all(d);
}

TEST(Fonts, LaterPatternsAreFallbacksAndBoldFallsBackToRegular) {
  if (!fs::exists(kDejaVu / "DejaVuSans.ttf")) GTEST_SKIP() << "fonts-dejavu-core is not installed";
  const fs::path d = temp_dir("fallback");
  write_text(d / "fonts.json",
             R"({"regular": ["No Such Family Merge Studio", "DejaVu Sans"], "bold": ["Nope"]})");
  ma::FontFiles files;
  std::string err;
  ASSERT_TRUE(ma::find_fonts(d / "fonts.json", &files, &err)) << err;
  EXPECT_EQ(fs::path(files.regular).filename(), "DejaVuSans.ttf");
  EXPECT_EQ(files.bold, files.regular);
  fs::remove_all(d);
}

TEST(Fonts, AMalformedManifestIsRefusedWithItsFileAndField) {
  const fs::path d = temp_dir("bad_fonts");
  const std::pair<const char*, const char*> cases[] = {
      {R"({"regular": ["DejaVu Sans"], "bold": ["DejaVu Sans"], "italic": []})", "italic"},
      {R"({"regular": "DejaVu Sans", "bold": ["DejaVu Sans"]})", "regular"},
      {R"({"regular": ["DejaVu Sans"], "bold": [3]})", "bold"},
      {R"({"regular": ["DejaVu Sans"]})", "bold"},
      {R"([1, 2])", "JSON object"},
      {R"({"regular": [)", "JSON object"}};
  for (const auto& [text, needle] : cases) {
    write_text(d / "fonts.json", text);
    ma::FontFiles files;
    std::string err;
    EXPECT_FALSE(ma::find_fonts(d / "fonts.json", &files, &err)) << text;
    EXPECT_NE(err.find("fonts.json"), std::string::npos) << err;
    EXPECT_NE(err.find(needle), std::string::npos) << err;
  }
  std::string err;
  ma::FontFiles files;
  EXPECT_FALSE(ma::find_fonts(d / "missing.json", &files, &err));
  EXPECT_NE(err.find("cannot be read"), std::string::npos) << err;
  fs::remove_all(d);
}

TEST(Fonts, OneLoaderHoldsTheGlyphsTheLabelsUse) {
  if (!fs::exists(kDejaVu / "DejaVuSans.ttf")) GTEST_SKIP() << "fonts-dejavu-core is not installed";
  ImFontAtlas atlas;
  ImFont* f = ma::add_font(atlas, (kDejaVu / "DejaVuSans.ttf").string(), 18.0f);
  ASSERT_NE(f, nullptr);
  ASSERT_TRUE(atlas.Build());
  // m/s², the minus sign, a dash, Greek (gamma), an arrow, a subscript: used by plot and UI labels.
  for (ImWchar c : {ImWchar{'A'}, ImWchar{0x00B2}, ImWchar{0x2212}, ImWchar{0x2014}, ImWchar{0x03B3},
                    ImWchar{0x2192}, ImWchar{0x2080}})
    EXPECT_NE(f->FindGlyphNoFallback(c), nullptr) << std::hex << c;
  EXPECT_EQ(f->FindGlyphNoFallback(0x4E00), nullptr);  // CJK is not loaded
  EXPECT_EQ(ma::add_font(atlas, "", 18.0f), nullptr);
  EXPECT_EQ(ma::add_font(atlas, "/nonexistent/font.ttf", 18.0f), nullptr);
}

TEST(Theme, TheShippedThemeHoldsTheOkabeItoPaletteAndTheRoles) {
  mr::PlotStyle st;
  std::string err;
  ASSERT_TRUE(mr::load_theme(kAssets / "theme.json", &st, &err)) << err;
  // Okabe & Ito (2008), "Color Universal Design": the published RGB values.
  EXPECT_EQ(st.palette.orange, mr::rgba(230, 159, 0));
  EXPECT_EQ(st.palette.sky_blue, mr::rgba(86, 180, 233));
  EXPECT_EQ(st.palette.bluish_green, mr::rgba(0, 158, 115));
  EXPECT_EQ(st.palette.yellow, mr::rgba(240, 228, 66));
  EXPECT_EQ(st.palette.blue, mr::rgba(0, 114, 178));
  EXPECT_EQ(st.palette.vermillion, mr::rgba(213, 94, 0));
  EXPECT_EQ(st.palette.reddish_purple, mr::rgba(204, 121, 167));
  // The two planners differ in colour, line and marker (readable in greyscale).
  EXPECT_EQ(st.ego_dmdp.colour, st.palette.blue);
  EXPECT_EQ(st.ego_idm.colour, st.palette.vermillion);
  EXPECT_NE(st.ego_dmdp.line, st.ego_idm.line);
  EXPECT_NE(st.ego_dmdp.marker, st.ego_idm.marker);
  EXPECT_EQ(st.prohibited_fill, mr::with_alpha(st.palette.reddish_purple, 150));
  EXPECT_EQ(st.caution_fill, mr::with_alpha(st.palette.yellow, 140));
  EXPECT_EQ(st.plot_background, mr::rgba(255, 255, 255));
  EXPECT_GT(st.axis_px, 0.0f);
  for (const mr::SeriesStyle* s : {&st.ego_dmdp, &st.ego_idm, &st.ego_other, &st.vehicle,
                                   &st.merge_point, &st.limit, &st.statistic, &st.value_trajectory,
                                   &st.value_halo, &st.value_prohibited, &st.value_caution})
    EXPECT_GT(s->width_px, 0.0f);
  EXPECT_EQ(st.unsafe.marker, mr::Marker::kCross);  // markers only, no line
  EXPECT_GT(st.unsafe.marker_px, 0.0f);
}

TEST(Theme, ColoursAreHexOrPaletteNamesWithAlpha) {
  std::string text = read_text(kAssets / "theme.json");
  const std::string from = R"("value_zero": "#BEBEBE")";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), R"("value_zero": "#11223344")");
  mr::PlotStyle st;
  std::string err;
  ASSERT_TRUE(mr::parse_theme(text, &st, &err)) << err;
  EXPECT_EQ(st.value_zero_fill, mr::rgba(0x11, 0x22, 0x33, 0x44));
}

TEST(Theme, EveryProblemIsRefusedWithItsJsonPointer) {
  const std::string good = read_text(kAssets / "theme.json");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    return t;
  };
  EXPECT_NE(theme_error(with(R"("line": "dashed", "marker": "square")", R"("line": "dash", "marker": "square")"))
                .find("/series/ego_idm/line"), std::string::npos);
  EXPECT_NE(theme_error(with(R"("blue": "#0072B2")", R"("blue": "#0072B")")).find("/palette/blue"),
            std::string::npos);
  EXPECT_NE(theme_error(with(R"("grid": "#D7D7D7")", R"("grid": "grey")")).find("/plot/grid"),
            std::string::npos);
  EXPECT_NE(theme_error(with(R"("alpha": 150)", R"("alpha": 300)")).find("/fills/prohibited/alpha"),
            std::string::npos);
  EXPECT_NE(theme_error(with(R"("pad_px": 10.0)", R"("pad_px": 10.0, "margin_px": 2)")).find("margin_px"),
            std::string::npos);
  EXPECT_NE(theme_error(with(R"("axis_px": 1.5,)", "")).find("/plot: missing field \"axis_px\""),
            std::string::npos);
  EXPECT_NE(theme_error("{").find("not a JSON object"), std::string::npos);
  mr::PlotStyle st;
  std::string err;
  EXPECT_FALSE(mr::load_theme("/nonexistent/theme.json", &st, &err));
  EXPECT_NE(err.find("/nonexistent/theme.json"), std::string::npos) << err;
}

TEST(Icon, IsASmallOpaqueSquareWithTransparentRoundedCorners) {
  mr::Image icon;
  std::string err;
  ASSERT_TRUE(mr::read_png((kAssets / "icon.png").string(), &icon, &err)) << err;
  EXPECT_EQ(icon.width, 64);
  EXPECT_EQ(icon.height, 64);
  EXPECT_EQ(icon.at(0, 0).a, 0);
  EXPECT_EQ(icon.at(63, 63).a, 0);
  EXPECT_EQ(icon.at(32, 32).a, 255);
  // The ego on the ramp is drawn in the theme's blue (0, 114, 178).
  int blue = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      if (mr::colour_distance(icon.at(x, y), {0, 114, 178, 255}) < 8) ++blue;
  EXPECT_GT(blue, 30);
}

TEST(PlotAssets, TheShippedFolderGivesTheThemeAndTheFonts) {
  mr::PlotAssets a;
  std::string err;
  ASSERT_TRUE(mr::load_plot_assets(kAssets, &a, &err)) << err;
  EXPECT_EQ(a.dir, kAssets);
  EXPECT_EQ(a.theme.palette.blue, mr::rgba(0, 114, 178));
  if (fs::exists(kDejaVu / "DejaVuSans.ttf")) {
    EXPECT_FALSE(a.fonts.regular.empty());
  }
}

TEST(PlotAssets, ABrokenThemeStopsTheOffscreenContextWithItsFileAndField) {
  const fs::path d = temp_dir("broken_theme");
  for (const char* f : ma::kRequiredFiles) fs::copy_file(kAssets / f, d / f);
  std::string text = read_text(d / "theme.json");
  text.replace(text.find("\"#E69F00\""), 9, "\"orange\"");  // a palette entry must be hex
  write_text(d / "theme.json", text);
  mr::PlotAssets a;
  std::string err;
  EXPECT_FALSE(mr::load_plot_assets(d, &a, &err));
  EXPECT_NE(err.find("theme.json"), std::string::npos) << err;
  EXPECT_NE(err.find("/palette/orange"), std::string::npos) << err;
  unsetenv("DISPLAY");
  std::string ctx_err;
  EXPECT_EQ(mr::OffscreenContext::create({320, 180, 0.0f, d}, &ctx_err), nullptr);
  EXPECT_EQ(ctx_err, err);
  fs::remove_all(d);
}
