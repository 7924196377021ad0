// SVG export: a hand-made draw list gives exactly its triangles and its text (rectangles with
// crisp edges); a figure's SVG holds its title (bold), axis labels (the y label rotated), the
// ego's colour, translucent fills with their opacity, and balanced, escaped markup.
#include <gtest/gtest.h>
#include <imgui.h>

#include <regex>
#include <string>

#include "render/figure_svg.hpp"
#include "render/osmesa_context.hpp"
#include "synthetic.hpp"

namespace mr = merge::render;

namespace {

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

std::string hex(std::uint32_t c) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", c & 0xFF, (c >> 8) & 0xFF, (c >> 16) & 0xFF);
  return b;
}

}  // namespace

// Outside the anonymous namespace: TEST_F derives from it (see figures_test.cpp).
class SvgTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string err;
    ctx_ = mr::OffscreenContext::create({800, 600, 0.0f, {}}, &err).release();
    ASSERT_NE(ctx_, nullptr) << err;
  }
  static void TearDownTestSuite() {
    delete ctx_;
    ctx_ = nullptr;
  }
  // Runs f with the context's ImGui context current.
  static void with_imgui(const std::function<void()>& f) {
    ctx_->render([&](ImDrawList*, float, float) { f(); });
  }
  static mr::OffscreenContext* ctx_;
};
mr::OffscreenContext* SvgTest::ctx_ = nullptr;

TEST_F(SvgTest, ADrawListGivesItsTrianglesAndTexts) {
  std::string svg;
  with_imgui([&] {
    ImDrawList dl(ImGui::GetDrawListSharedData());
    dl._ResetForNewFrame();
    dl.Flags = ImDrawListFlags_None;
    dl.PushClipRect(ImVec2(0, 0), ImVec2(100, 100));
    dl.PushTextureID(ImGui::GetIO().Fonts->TexID);
    dl.AddRectFilled(ImVec2(10, 10), ImVec2(20, 30), IM_COL32(255, 0, 0, 255));
    dl.AddRectFilled(ImVec2(40, 40), ImVec2(50, 50), IM_COL32(0, 0, 255, 128));
    dl.AddTriangleFilled(ImVec2(60, 60), ImVec2(70, 60), ImVec2(65, 70), IM_COL32(0, 255, 0, 255));
    mr::SvgText t;
    t.text = "a<b & c";
    t.pos = ImVec2(5, 6);
    t.px = 10;
    t.ascent_px = 8;
    t.colour = IM_COL32(0, 128, 0, 255);
    t.clip_max = ImVec2(100, 100);
    svg = mr::svg_document(dl, {t}, ImVec2(100, 100), ImGui::GetIO().Fonts->TexUvWhitePixel);
  });
  // A rectangle is two triangles: (a, (b.x, a.y), b) and (a, b, (a.x, b.y)).
  EXPECT_NE(svg.find("fill=\"#ff0000\" d=\"M10 10L20 10L20 30ZM10 10L20 30L10 30Z\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("fill=\"#0000ff\" fill-opacity=\"0.502\" d=\"M40 40L50 40L50 50ZM40 40L50 50L40 50Z\""),
            std::string::npos) << svg;
  EXPECT_NE(svg.find("fill=\"#00ff00\" d=\"M60 60L70 60L65 70Z\"/>"), std::string::npos) << svg;
  EXPECT_EQ(count(svg, "<path"), 3);
  // Rectangles have crisp edges (no seam between two that touch), the triangle is anti-aliased.
  EXPECT_EQ(count(svg, "Z\" shape-rendering=\"crispEdges\"/>"), 2) << svg;
  EXPECT_NE(svg.find("x=\"5\" y=\"14\""), std::string::npos) << svg;  // baseline = top + ascent
  EXPECT_NE(svg.find(">a&lt;b &amp; c</text>"), std::string::npos) << svg;
  EXPECT_EQ(count(svg, "<clipPath"), 1);  // the rectangles and the text share one clip
  EXPECT_NE(svg.find("<rect x=\"0\" y=\"0\" width=\"100\" height=\"100\"/>"), std::string::npos);
  EXPECT_EQ(svg.rfind("</svg>\n"), svg.size() - 7);
}

TEST_F(SvgTest, AFiguresSvgHasItsTextColoursAndFills) {
  const mr::FigureData d = mr::testing::synthetic_figure_data();
  const mr::PlotStyle& st = ctx_->style();
  std::string svg;
  with_imgui([&] { svg = mr::figure_svg(mr::FigureKind::kPositionTime, d, st, {}, ImVec2(800, 600)); });
  ASSERT_FALSE(svg.empty());
  EXPECT_EQ(svg.find("<?xml"), 0u);
  EXPECT_NE(svg.find("width=\"800\" height=\"600\" viewBox=\"0 0 800 600\""), std::string::npos);
  EXPECT_NE(svg.find("font-weight=\"bold\""), std::string::npos);  // the title
  EXPECT_NE(svg.find(std::string(mr::figure_title(mr::FigureKind::kPositionTime))), std::string::npos);
  EXPECT_NE(svg.find(">time t [s]</text>"), std::string::npos);
  EXPECT_NE(svg.find("rotate(-90"), std::string::npos);  // the y label
  EXPECT_NE(svg.find(">position l [m]</text>"), std::string::npos);
  EXPECT_NE(svg.find("fill=\"" + hex(st.ego_dmdp.colour) + "\""), std::string::npos);  // the ego
  EXPECT_GT(count(svg, "fill-opacity="), 0);  // the zones are translucent
  EXPECT_EQ(count(svg, "<text"), count(svg, "</text>"));
  EXPECT_EQ(count(svg, "<clipPath"), count(svg, "</clipPath>"));
  EXPECT_GT(count(svg, "<path"), 10);
  EXPECT_FALSE(std::regex_search(svg, std::regex("[ML\" ]-?(nan|inf)")));  // every number finite
}
