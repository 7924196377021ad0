// Render tests: headless context, pixel checks against the axis mapping, determinism, goldens.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/figure_svg.hpp"
#include "render/render.hpp"
#include "synthetic.hpp"

namespace mr = merge::render;

namespace {

const std::filesystem::path kGoldenDir = std::filesystem::path(MERGE_SOURCE_DIR) / "tests/render/golden";
const std::filesystem::path kOutDir = std::filesystem::path(MERGE_BINARY_DIR) / "test_render_out";
constexpr int kGoldenW = 960, kGoldenH = 540;

}  // namespace

// Outside the anonymous namespace: TEST_F derives from it (GCC's -Wsubobject-linkage, in a unity
// build where this file is included by another).
class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
    std::string err;
    ctx_ = mr::OffscreenContext::create({kGoldenW, kGoldenH, 0.0f, {}}, &err).release();
    ASSERT_NE(ctx_, nullptr) << err;
    std::filesystem::create_directories(kOutDir);
  }
  static void TearDownTestSuite() {
    delete ctx_;
    ctx_ = nullptr;
  }
  static mr::OffscreenContext* ctx_;
};
mr::OffscreenContext* RenderTest::ctx_ = nullptr;

namespace {

mr::Rgba to_rgba(std::uint32_t c) {
  return {static_cast<std::uint8_t>(c & 0xFF), static_cast<std::uint8_t>((c >> 8) & 0xFF),
          static_cast<std::uint8_t>((c >> 16) & 0xFF), 255};
}
mr::Rgba over_white(std::uint32_t c) {
  const double a = static_cast<double>((c >> 24) & 0xFF) / 255.0;
  const mr::Rgba s = to_rgba(c);
  auto mix = [&](std::uint8_t v) { return static_cast<std::uint8_t>(std::lround(v * a + 255 * (1 - a))); };
  return {mix(s.r), mix(s.g), mix(s.b), 255};
}
mr::Rgba pixel_at(const mr::Image& img, ImVec2 p) {
  return img.at(static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y)));
}
/// The smallest colour distance to `want` within a (2r+1)^2 neighbourhood.
int nearest_distance(const mr::Image& img, ImVec2 p, mr::Rgba want, int r) {
  int best = 1000;
  const int cx = static_cast<int>(std::floor(p.x)), cy = static_cast<int>(std::floor(p.y));
  for (int y = cy - r; y <= cy + r; ++y)
    for (int x = cx - r; x <= cx + r; ++x)
      if (x >= 0 && y >= 0 && x < img.width && y < img.height)
        best = std::min(best, mr::colour_distance(img.at(x, y), want));
  return best;
}

}  // namespace

TEST_F(RenderTest, ContextIsHeadlessAndUsesTheRealRenderer) {
  EXPECT_EQ(std::getenv("DISPLAY"), nullptr);
  // assets/fonts.json names DejaVu Sans, which scripts/setup.sh installs (fonts-dejavu-core).
  EXPECT_EQ(ctx_->has_text_font(),
            std::filesystem::exists("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"));
  const mr::Image img = ctx_->render([](ImDrawList* dl, float, float) {
    dl->AddRectFilled(ImVec2(10, 10), ImVec2(20, 20), mr::rgba(255, 0, 0));
  });
  ASSERT_EQ(img.width, kGoldenW);
  ASSERT_EQ(img.height, kGoldenH);
  EXPECT_EQ(img.at(15, 15), (mr::Rgba{255, 0, 0, 255}));
  EXPECT_EQ(img.at(5, 5), (mr::Rgba{255, 255, 255, 255}));
  EXPECT_EQ(img.at(25, 15), (mr::Rgba{255, 255, 255, 255}));
}

TEST_F(RenderTest, AllFiguresRenderWithoutDisplay) {
  const mr::FigureData d = mr::testing::synthetic_figure_data();
  std::vector<mr::RenderedFigure> out;
  std::string err;
  ASSERT_TRUE(mr::render_to_files(*ctx_, d, {}, kOutDir.string(), &out, &err)) << err;
  EXPECT_EQ(out.size(), 6u);
  for (const auto& f : out) EXPECT_TRUE(std::filesystem::exists(kOutDir / f.file)) << f.file;
}

TEST_F(RenderTest, PositionFigurePixelsFollowTheAxisMapping) {
  const mr::FigureData d = mr::testing::synthetic_figure_data();
  mr::FigureLayout layout;
  const mr::Image img = mr::render_figure(*ctx_, mr::FigureKind::kPositionTime, d, &layout);
  ASSERT_EQ(layout.panels.size(), 1u);
  const mr::AxisMap& m = layout.panels[0];
  const mr::PlotStyle st = mr::make_style(*ctx_);
  // The DMDP ego's colour on its trajectory (away from the merge annotation at t = 8 s).
  for (double t : {1.0, 6.0, 15.0, 18.0}) {
    const ImVec2 p = m.to_pixel(t, mr::testing::dmdp_l(t));
    ASSERT_TRUE(m.inside(p));
    EXPECT_LE(nearest_distance(img, p, to_rgba(st.ego_dmdp.colour), 2), 16) << "t = " << t;
  }
  // v1's prohibited band at (t, l) = (3 s, p + 6 m): fill over white, nothing else drawn there.
  const double t = 3.0, l = mr::testing::kV1Start + mr::testing::kVehicleSpeed * t + 6.0;
  EXPECT_LE(mr::colour_distance(pixel_at(img, m.to_pixel(t, l)), over_white(st.prohibited_fill)), 3);
  // v1's caution band at (3 s, p + 20 m)
  EXPECT_LE(mr::colour_distance(pixel_at(img, m.to_pixel(t, l + 14.0)), over_white(st.caution_fill)), 3);
  // Background far from any data: early time, high position (between grid lines).
  const ImVec2 empty = m.to_pixel(1.3, 430.0 - 17.0);
  EXPECT_EQ(pixel_at(img, empty), to_rgba(st.plot_background));
}

TEST_F(RenderTest, AnotherRunsTrafficIsDrawnInItsEgosColourWithoutZones) {
  // A vehicle that only the IDM run saw (reactive traffic): l = 300 + 5 t, zones +-13 / +-27 m.
  mr::FigureData d = mr::testing::synthetic_figure_data();
  mr::VehicleTrack v;
  v.id = v.name = "flow0.1";
  v.run = 1;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k, l = 300 + 5 * t;
    v.t_s.push_back(t);
    v.l_m.push_back(l);
    v.v_mps.push_back(5);
    v.cr_m.push_back(l - 27);
    v.pr_m.push_back(l - 13);
    v.pf_m.push_back(l + 13);
    v.cf_m.push_back(l + 27);
  }
  d.vehicles.push_back(v);
  mr::FigureLayout layout;
  const mr::Image img = mr::render_figure(*ctx_, mr::FigureKind::kPositionTime, d, &layout);
  const mr::AxisMap& m = layout.panels.at(0);
  const mr::PlotStyle st = mr::make_style(*ctx_);
  const mr::Rgba idm_light = over_white(mr::with_alpha(st.ego_idm.colour, 150));
  int on_line = 0, samples = 0;
  for (double t = 2.0; t <= 6.01; t += 0.5, ++samples)
    if (nearest_distance(img, m.to_pixel(t, 300 + 5 * t), idm_light, 2) <= 20) ++on_line;
  EXPECT_GE(on_line, samples * 6 / 10) << on_line << " of " << samples << " samples";
  // No zone bands around it: the background 6 m and 20 m ahead of it.
  EXPECT_EQ(pixel_at(img, m.to_pixel(4.3, 300 + 5 * 4.3 + 6)), to_rgba(st.plot_background));
  EXPECT_EQ(pixel_at(img, m.to_pixel(4.3, 300 + 5 * 4.3 + 20)), to_rgba(st.plot_background));
}

TEST_F(RenderTest, ValueMapPixelsShowTheHeatMapAndTrajectory) {
  const mr::FigureData d = mr::testing::synthetic_figure_data();
  mr::FigureLayout layout;
  const mr::Image img = mr::render_figure(*ctx_, mr::FigureKind::kValueMap, d, &layout);
  const mr::AxisMap& m = layout.panels[0];
  // A zero-value cell inside v1's prohibited zone (reachable there) at t = 8.5 s is grey.
  const ImVec2 z = m.to_pixel(8.5, 239.5);
  EXPECT_EQ(pixel_at(img, z), (mr::Rgba{190, 190, 190, 255}));
  // The optimal trajectory is vermillion.
  const ImVec2 p = m.to_pixel(6.0, mr::testing::dmdp_l(6.0));
  EXPECT_LE(nearest_distance(img, p, mr::Rgba{213, 94, 0, 255}, 2), 16);  // the theme's vermillion
}

TEST_F(RenderTest, RendersAreDeterministic) {
  const mr::FigureData d = mr::testing::synthetic_figure_data();
  for (mr::FigureKind k : mr::kAllFigures) {
    const mr::Image a = mr::render_figure(*ctx_, k, d);
    const mr::Image b = mr::render_figure(*ctx_, k, d);
    EXPECT_TRUE(a.rgba == b.rgba) << mr::figure_name(k);
  }
}

// Goldens: tests/render/golden/<figure>.png, rendered from the synthetic data at 960x540.
// Regenerate with:  MERGE_UPDATE_GOLDEN=1 build/release/tests/test_render --gtest_filter='*Golden*'
TEST_F(RenderTest, FiguresMatchTheirGoldenImages) {
  const bool update = std::getenv("MERGE_UPDATE_GOLDEN") != nullptr &&
                      std::string(std::getenv("MERGE_UPDATE_GOLDEN")) == "1";
  const mr::FigureData d = mr::testing::synthetic_figure_data();
  for (mr::FigureKind k : mr::kAllFigures) {
    const mr::Image img = mr::render_figure(*ctx_, k, d);
    const auto path = kGoldenDir / (std::string(mr::figure_name(k)) + ".png");
    std::string err;
    if (update) {
      std::filesystem::create_directories(kGoldenDir);
      ASSERT_TRUE(mr::write_png(img, path.string(), &err)) << err;
      continue;
    }
    mr::Image golden;
    ASSERT_TRUE(mr::read_png(path.string(), &golden, &err))
        << err << " (regenerate: MERGE_UPDATE_GOLDEN=1 test_render --gtest_filter='*Golden*')";
    const mr::ImageDiff diff = mr::compare_images(img, golden, 8);
    EXPECT_TRUE(diff.same_size) << mr::figure_name(k);
    EXPECT_LE(diff.fraction(), 0.002) << mr::figure_name(k) << ": " << diff.differing_pixels
                                      << " pixels differ (max delta " << diff.max_channel_delta
                                      << "); written to " << (kOutDir / path.filename()).string();
    if (diff.fraction() > 0.002) mr::write_png(img, (kOutDir / path.filename()).string(), &err);
  }
}

TEST_F(RenderTest, OneFrameAfterWarmUpEqualsSeveralFrames) {
  const mr::FigureData d = mr::testing::synthetic_figure_data();
  const mr::PlotStyle style = mr::make_style(*ctx_);
  auto draw = [&](ImDrawList* dl, float w, float h) {
    mr::plot_figure(mr::FigureKind::kPositionTime, dl, ImVec2(0, 0), ImVec2(w, h), d, style);
  };
  const mr::Image one = ctx_->render(draw, 1);
  const mr::Image three = ctx_->render(draw, 3);
  EXPECT_TRUE(one.rgba == three.rgba);
}

TEST_F(RenderTest, MissingFiguresAreSkipped) {
  mr::FigureData d = mr::testing::synthetic_figure_data();
  d.has_value_map = false;
  for (auto& e : d.egos) e.plan_ms.clear();
  EXPECT_FALSE(mr::figure_available(mr::FigureKind::kValueMap, d));
  EXPECT_FALSE(mr::figure_available(mr::FigureKind::kCalcTime, d));
  std::vector<mr::RenderedFigure> out;
  std::string err;
  ASSERT_TRUE(mr::render_to_files(*ctx_, d, {}, (kOutDir / "skip").string(), &out, &err)) << err;
  EXPECT_EQ(out.size(), 4u);
}

// A series of width 0 is markers only: without a marker it draws nothing (ImGui's anti-aliased
// polyline of thickness 0 would still draw a hairline).
TEST_F(RenderTest, AZeroWidthSeriesDrawsNoLine) {
  const mr::PlotStyle st = mr::make_style(*ctx_);
  int added = -1;
  ctx_->render([&](ImDrawList* dl, float w, float h) {
    mr::PlotCanvas c(dl, ImVec2(0, 0), ImVec2(w, h), st);
    c.begin(mr::Range{0, 10}, mr::Range{0, 10});
    const double xs[3] = {1, 5, 9}, ys[3] = {1, 8, 2};
    const int before = dl->IdxBuffer.Size;
    c.line(xs, ys, mr::SeriesStyle{mr::rgba(255, 0, 0), 0.0f, mr::LineStyle::kSolid, mr::Marker::kNone, 6.0f});
    added = dl->IdxBuffer.Size - before;
    c.line(xs, ys, mr::SeriesStyle{mr::rgba(255, 0, 0), 1.0f, mr::LineStyle::kSolid, mr::Marker::kNone, 6.0f});
    EXPECT_GT(dl->IdxBuffer.Size - before, 0);  // the same series 1 px wide does draw
    c.end();
  });
  EXPECT_EQ(added, 0);
}

// A speed axis in km/h: the ticks are nice in km/h (placed at their m/s values), the data and
// the view stay in m/s (the same limits as in m/s).
TEST_F(RenderTest, SpeedAxesAreLabelledInTheStylesUnit) {
  mr::PlotStyle kmh = mr::make_style(*ctx_);
  kmh.speed_scale = 3.6;
  kmh.speed_unit = "km/h";
  std::vector<double> ticks;
  double step = 0;
  auto canvas = [&](ImDrawList* dl, float w, float h) {
    mr::PlotCanvas c(dl, ImVec2(0, 0), ImVec2(w, h), kmh);
    c.set_y_scale(kmh.speed_scale);
    c.begin(mr::Range{0, 10}, mr::Range{0, 10});
    ticks = c.y_ticks();
    step = c.y_tick_step();
    c.end();
  };
  ctx_->render(canvas, 1);
  ASSERT_GE(ticks.size(), 3u);
  bool off_whole_mps = false;
  for (double t : ticks) {
    EXPECT_NEAR(std::remainder(t * 3.6, step), 0.0, 1e-9) << t;  // nice in km/h
    EXPECT_GE(t, -1e-12);
    EXPECT_LE(t, 10 + 1e-12);
    off_whole_mps = off_whole_mps || std::abs(t - std::round(t)) > 1e-6;
  }
  EXPECT_TRUE(off_whole_mps);  // e.g. 10 km/h = 2.78 m/s: not the m/s ticks
  const mr::FigureData d = mr::testing::synthetic_figure_data();
  const mr::PlotStyle mps = mr::make_style(*ctx_);
  mr::FigureLayout in_mps, in_kmh;
  ctx_->render([&](ImDrawList* dl, float w, float h) {
    in_mps = mr::plot_figure(mr::FigureKind::kVelocityTime, dl, ImVec2(0, 0), ImVec2(w, h), d, mps);
  }, 1);
  ctx_->render([&](ImDrawList* dl, float w, float h) {
    in_kmh = mr::plot_figure(mr::FigureKind::kVelocityTime, dl, ImVec2(0, 0), ImVec2(w, h), d, kmh);
  }, 1);
  ASSERT_EQ(in_mps.panels.size(), 1u);
  ASSERT_EQ(in_kmh.panels.size(), 1u);
  EXPECT_DOUBLE_EQ(in_mps.panels[0].y.lo, in_kmh.panels[0].y.lo);
  EXPECT_DOUBLE_EQ(in_mps.panels[0].y.hi, in_kmh.panels[0].y.hi);
}

// A figure draws nothing outside its canvas, even where its legend is taller than the canvas
// (a small view at a large UI scale): every draw command's visible part (its vertices' bounds
// within its clip rectangle) lies inside the canvas. A legend marker once escaped it.
TEST_F(RenderTest, FiguresDrawNothingOutsideTheirCanvas) {
  const mr::FigureData d = mr::testing::synthetic_figure_data();
  mr::PlotStyle st = mr::make_style(*ctx_);
  // Shorter than the legends: a narrow canvas (legend below) and a wide one (legend beside).
  const std::pair<ImVec2, ImVec2> canvases[] = {{ImVec2(120, 80), ImVec2(580, 280)},
                                                {ImVec2(30, 200), ImVec2(930, 320)}};
  for (const auto& [lo, hi] : canvases)
  for (const mr::FigureKind k : mr::kAllFigures) {
    if (!mr::figure_available(k, d)) continue;
    int outside = 0, visible = 0;
    ctx_->render([&](ImDrawList* dl, float, float) {
      const int first = dl->CmdBuffer.Size;
      mr::plot_figure(k, dl, lo, hi, d, st);
      for (int c = std::max(0, first - 1); c < dl->CmdBuffer.Size; ++c) {
        const ImDrawCmd& cmd = dl->CmdBuffer[c];
        if (cmd.ElemCount == 0) continue;
        ImVec2 bmin(1e9f, 1e9f), bmax(-1e9f, -1e9f);
        for (unsigned i = 0; i < cmd.ElemCount; ++i) {
          const ImVec2 v = dl->VtxBuffer[static_cast<int>(cmd.VtxOffset + dl->IdxBuffer[static_cast<int>(cmd.IdxOffset + i)])].pos;
          bmin = ImVec2(std::min(bmin.x, v.x), std::min(bmin.y, v.y));
          bmax = ImVec2(std::max(bmax.x, v.x), std::max(bmax.y, v.y));
        }
        // the part the clip rectangle lets through
        bmin = ImVec2(std::max(bmin.x, cmd.ClipRect.x), std::max(bmin.y, cmd.ClipRect.y));
        bmax = ImVec2(std::min(bmax.x, cmd.ClipRect.z), std::min(bmax.y, cmd.ClipRect.w));
        if (bmin.x >= bmax.x || bmin.y >= bmax.y) continue;
        ++visible;
        // (2 px: a glyph's quad carries a transparent pixel of the font atlas's padding)
        if (bmin.x < lo.x - 2 || bmin.y < lo.y - 2 || bmax.x > hi.x + 2 || bmax.y > hi.y + 2) ++outside;
      }
    }, 1);
    EXPECT_GT(visible, 0) << mr::figure_name(k) << " in a " << hi.x - lo.x << " px wide canvas";
    EXPECT_EQ(outside, 0) << mr::figure_name(k) << " in a " << hi.x - lo.x << " px wide canvas";
  }
}

// A title longer than its canvas is elided, not cut at the canvas's edge: no glyph of any
// figure (the title's, the legend's, the axes') reaches past the canvas, clip rectangles aside.
TEST_F(RenderTest, ALongTitleIsElidedWithinItsCanvas) {
  mr::FigureData d = mr::testing::synthetic_figure_data();
  d.scenario = "a_scenario_name_long_enough_to_overflow_any_figure_title_at_this_width";
  const mr::PlotStyle st = mr::make_style(*ctx_);
  const ImVec2 lo(40, 40), hi(640, 440);
  for (const mr::FigureKind k : mr::kAllFigures) {
    if (!mr::figure_available(k, d)) continue;
    int glyphs_outside = 0;
    ctx_->render([&](ImDrawList* dl, float, float) {
      const int first = dl->VtxBuffer.Size;
      mr::plot_figure(k, dl, lo, hi, d, st);
      const ImVec2 white = ImGui::GetIO().Fonts->TexUvWhitePixel;
      for (int i = first; i < dl->VtxBuffer.Size; ++i) {
        const ImDrawVert& v = dl->VtxBuffer[i];
        const bool glyph = v.uv.x != white.x || v.uv.y != white.y;
        if (glyph && (v.pos.x > hi.x + 2 || v.pos.x < lo.x - 2)) ++glyphs_outside;
      }
    }, 1);
    EXPECT_EQ(glyphs_outside, 0) << mr::figure_name(k);
  }
}

// A legend beside a plot too short for its rows draws them closer together rather than cutting
// the last ones off: in a canvas 20 % shorter than its 9 rows at their normal spacing need, every
// entry's text lies inside the canvas.
TEST_F(RenderTest, AShortLegendBesideThePlotKeepsEveryEntry) {
  const mr::FigureData d = mr::testing::synthetic_figure_data();
  const mr::PlotStyle st = mr::make_style(*ctx_);
  const float row = std::max(st.fonts.tick_px * 1.45f, 22.0f * st.scale);
  const float needed = row * 9.0f + st.fonts.title_px + 4 * st.pad_px * st.scale;  // 9 entries
  const ImVec2 lo(20, 20), hi(940, 20 + std::round(needed * 0.8f));
  std::vector<mr::SvgText> texts;
  ctx_->render([&](ImDrawList* dl, float, float) {
    const mr::TextRecorder rec(&texts, st.fonts.title);
    mr::plot_figure(mr::FigureKind::kPositionTime, dl, lo, hi, d, st);
  }, 1);
  int entries = 0;
  for (const char* entry : {"ego (DMDP)", "prohibited zone", "ramp end", "merge point (lane change)"})
    for (const mr::SvgText& t : texts)
      if (t.text == entry) {
        ++entries;
        EXPECT_GE(t.pos.y, lo.y) << entry;
        EXPECT_LE(t.pos.y + t.px, std::min(hi.y, t.clip_max.y) + 1) << entry << " is cut off";
      }
  EXPECT_EQ(entries, 4);
}

namespace {

// The synthetic data with a pinned run's ghosts and an unsafe step: 12 legend entries in the
// position-time figure, and a box of four merge lines ("A: DMDP merges: ...").
mr::FigureData data_with_twelve_legend_entries() {
  mr::FigureData d = mr::testing::synthetic_figure_data();
  for (std::size_t i = 0; i < 2; ++i) {
    mr::EgoTrack g = d.egos[i];
    g.ghost = true;
    g.planner = "A: " + g.planner;
    d.egos.push_back(g);
  }
  d.egos[0].unsafe_t_s = {3.0};
  d.egos[0].unsafe_l_m = {mr::testing::dmdp_l(3.0)};
  return d;
}

// The style with its fonts and lines `k` times as large.
mr::PlotStyle scaled(mr::PlotStyle st, float k) {
  st.scale *= k;
  st.fonts.tick_px *= k;
  st.fonts.label_px *= k;
  st.fonts.title_px *= k;
  return st;
}

}  // namespace

// A legend of many entries never takes the plot's room: in canvases the size of the GUI's
// side-by-side panes and of presentation mode (at UI scale 1 and 1.5), the plot area keeps at
// least 55 % of the canvas's width and 35 % of its height, and the merge box stays inside it.
TEST_F(RenderTest, AManyEntryLegendLeavesThePlotItsShare) {
  const mr::FigureData d = data_with_twelve_legend_entries();
  const mr::PlotStyle base = mr::make_style(*ctx_);
  const float unit = 1.0f / base.scale;  // the GUI's plot style at UI scale 1
  struct Case { ImVec2 size; float k; };
  const Case cases[] = {{{560, 500}, unit},        {{760, 560}, unit}, {{840, 780}, 1.3f * unit},
                        {{560, 500}, 1.5f * unit}, {{940, 520}, unit}};
  for (const Case& c : cases) {
    const mr::PlotStyle st = scaled(base, c.k);
    const ImVec2 lo(10, 10), hi(10 + c.size.x, 10 + c.size.y);
    std::vector<mr::SvgText> texts;
    mr::FigureLayout layout;
    ctx_->render([&](ImDrawList* dl, float, float) {
      const mr::TextRecorder rec(&texts, st.fonts.title);
      layout = mr::plot_figure(mr::FigureKind::kPositionTime, dl, lo, hi, d, st);
    }, 1);
    const std::string what = std::to_string(c.size.x) + "x" + std::to_string(c.size.y) +
                             " at scale " + std::to_string(st.scale);
    ASSERT_EQ(layout.panels.size(), 1u);
    const mr::AxisMap& m = layout.panels[0];
    EXPECT_GE(m.max.x - m.min.x, 0.55f * c.size.x) << what;
    EXPECT_GE(m.max.y - m.min.y, 0.35f * c.size.y) << what;
    int merge_lines = 0;
    for (const mr::SvgText& t : texts) {
      if (t.text.find("merges:") == std::string::npos) continue;
      ++merge_lines;
      const float w = mr::text_size(st.fonts.tick, t.px, t.text).x;
      EXPECT_GE(t.pos.x, m.min.x) << what << ": " << t.text;
      EXPECT_LE(t.pos.x + w, m.max.x) << what << ": " << t.text << " is cut off";
    }
    EXPECT_EQ(merge_lines, 4) << what;
  }
}

TEST(RenderUnits, NiceTicksAndLabels) {
  double step = 0;
  const auto t = mr::nice_ticks({0.0, 20.0}, 5, &step);
  EXPECT_DOUBLE_EQ(step, 5.0);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 20.0);
  EXPECT_EQ(mr::format_tick(2.5, 2.5), "2.5");
  EXPECT_EQ(mr::format_tick(-10, 5), "\xE2\x88\x92" "10");
  EXPECT_EQ(mr::format_tick(-0.0, 1), "0");
  mr::AxisMap m;
  m.min = ImVec2(100, 50);
  m.max = ImVec2(500, 450);
  m.x = {0, 10};
  m.y = {0, 100};
  EXPECT_FLOAT_EQ(m.to_pixel(5, 50).x, 300.0f);
  EXPECT_FLOAT_EQ(m.to_pixel(5, 50).y, 250.0f);
  EXPECT_FLOAT_EQ(m.to_pixel(0, 100).y, 50.0f);
  EXPECT_NEAR(m.x_of(300.0f), 5.0, 1e-9);
  EXPECT_NEAR(m.y_of(250.0f), 50.0, 1e-9);
}

TEST(RenderUnits, ValueGridTakesTheBestValuePerBin) {
  mr::ValueMap m;
  m.dt_s = 0.5;
  m.cell_m = 1.0;
  m.cells = {{0.0, 10.0, 1.0}, {0.0, 10.2, 3.0}, {0.5, 12.0, 2.0}};
  const mr::HeatGrid g = mr::value_grid(m);
  EXPECT_EQ(g.nx, 2);
  EXPECT_GE(g.ny, 3);
  EXPECT_DOUBLE_EQ(g.at(0, 0), 3.0);
  EXPECT_TRUE(std::isnan(g.at(1, 0)));
}

// Every vehicle of a figure is told apart by its line and marker: no two of the first 16 share
// both (a duplicated vehicle must not look like the one it was copied from).
TEST(RenderUnits, FirstSixteenVehicleStylesAreDistinct) {
  const mr::PlotStyle st;
  for (int i = 0; i < 16; ++i)
    for (int j = i + 1; j < 16; ++j) {
      const mr::SeriesStyle a = st.vehicle_line(i), b = st.vehicle_line(j);
      EXPECT_FALSE(a.line == b.line && a.marker == b.marker) << i << " and " << j;
    }
}
