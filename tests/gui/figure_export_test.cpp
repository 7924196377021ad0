// Export from a figure in the GUI: the PNG is the figure as on screen (its size), the SVG the
// same figure as vectors at that size with the playback line, the CSV holds the data the figure
// shows (the DMDP ego's every sample).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "render/image.hpp"
#include "script_fixture.hpp"

namespace fs = std::filesystem;
using namespace merge;
using namespace merge_test;

namespace {

// The editor's playback line: bluish green (#009e73) at alpha 200.
const char* const kPlaybackFill = "fill=\"#009e73\" fill-opacity=\"0.784\"";

// The distinct x coordinates of the vertices of the SVG's paths filled with `fill`.
std::vector<float> path_xs(const std::string& svg, const std::string& fill) {
  std::vector<float> xs;
  for (std::size_t at = svg.find(fill); at != std::string::npos; at = svg.find(fill, at + 1)) {
    const std::size_t d = svg.find(" d=\"", at) + 4, end = svg.find('"', d);
    std::istringstream in(svg.substr(d, end - d));
    char op = 0;
    float x = 0, y = 0;
    while (in >> op) {
      if (op == 'Z') continue;
      if (!(in >> x >> y)) break;
      if (std::find(xs.begin(), xs.end(), x) == xs.end()) xs.push_back(x);
    }
  }
  return xs;
}

}  // namespace

TEST(GuiFigureExport, PngIsTheFigureOnScreenAndCsvItsData) {
  const std::string dir = temp_dir("figexport");
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "seek 5\nwait 2\n"
                           "click_item \"Export PNG, SVG + CSV\"\nwait 3\n"
                           "assert_state status contains \"paper_scenario2_position.png\"\n";
  gui::AppState::Rect fig{};
  render::AxisMap plot;
  std::vector<double> t, l;
  ASSERT_EQ(run_script_text(dir, body, [&](gui::AppState& app) {
              fig = app.items["figure:position"];
              plot = app.plots.at("figure:position");
              t = app.result->figures.egos.at(0).t_s;
              l = app.result->figures.egos.at(0).l_m;
            }),
            0);
  render::Image png;
  std::string err;
  ASSERT_TRUE(render::read_png(dir + "/paper_scenario2_position.png", &png, &err)) << err;
  EXPECT_NEAR(png.width, fig.max.x - fig.min.x, 1.0);
  EXPECT_NEAR(png.height, fig.max.y - fig.min.y, 1.0);
  const std::string svg = read_text(dir + "/paper_scenario2_position.svg");
  char size[96];
  std::snprintf(size, sizeof size, "width=\"%g\" height=\"%g\"", std::round(fig.max.x - fig.min.x),
                std::round(fig.max.y - fig.min.y));
  EXPECT_NE(svg.find(size), std::string::npos) << size;
  EXPECT_NE(svg.find("Position over time"), std::string::npos);
  EXPECT_NE(svg.find(">ego (DMDP)</text>"), std::string::npos);  // the legend
  EXPECT_EQ(svg.rfind("</svg>\n"), svg.size() - 7);
  // The playback line (t = 5 s), as on screen.
  const std::vector<float> line_x = path_xs(svg, kPlaybackFill);
  ASSERT_EQ(line_x.size(), 2u) << "one vertical quad";
  const float x5 = plot.to_pixel(5.0, 0).x - fig.min.x;
  EXPECT_NEAR(std::abs(line_x[1] - line_x[0]), 1.5f, 0.6f);  // 2 px at the figure's scale
  EXPECT_NEAR((line_x[0] + line_x[1]) / 2, x5, 0.6f);  // ImGui draws lines through pixel centres
  std::stringstream csv(read_text(dir + "/paper_scenario2_position.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "series,t_s,l_m");
  std::size_t n = 0;
  while (std::getline(csv, line)) {
    if (line.rfind("ego (DMDP),", 0) != 0) continue;
    double ts = 0, ls = 0;
    ASSERT_EQ(std::sscanf(line.c_str() + 11, "%lf,%lf", &ts, &ls), 2);
    ASSERT_LT(n, t.size());
    EXPECT_NEAR(ts, t[n], 1e-9);
    EXPECT_NEAR(ls, l[n], 1e-6 * (1 + std::abs(l[n])));
    ++n;
  }
  EXPECT_EQ(n, t.size());
  fs::remove_all(dir);
}
