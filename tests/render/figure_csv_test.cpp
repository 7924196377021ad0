// Figure data as CSV: every drawn sample once, exact values, absent samples left out.
#include <gtest/gtest.h>

#include <sstream>

#include "render/figure_csv.hpp"

namespace mr = merge::render;

namespace {

std::vector<std::string> rows(const std::string& csv) {
  std::vector<std::string> out;
  std::stringstream ss(csv);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

mr::FigureData two_tracks() {
  mr::FigureData d;
  mr::EgoTrack e;
  e.planner = "DMDP";
  e.t_s = {0, 0.5, 1};
  e.l_m = {0, 10.25, 21};
  e.v_mps = {20, 21, 22};
  e.plan_t_s = {0, 1};
  e.plan_ms = {3.5, 4};
  d.egos.push_back(e);
  mr::VehicleTrack v;
  v.name = "v1: lead, fast";  // a comma: quoted
  v.t_s = {0, 0.5, 1};
  v.l_m = {50, mr::kNaN, 72};  // absent at 0.5 s
  v.v_mps = {22, mr::kNaN, 22};
  d.vehicles.push_back(v);
  return d;
}

}  // namespace

TEST(FigureCsv, PositionFigureListsEverySampleOnceWithItsUnits) {
  const auto r = rows(mr::figure_csv(mr::FigureKind::kPositionTime, two_tracks()));
  ASSERT_EQ(r.size(), 1u + 3u + 2u);
  EXPECT_EQ(r[0], "series,t_s,l_m");
  EXPECT_EQ(r[1], "ego (DMDP),0,0");
  EXPECT_EQ(r[2], "ego (DMDP),0.5,10.25");
  EXPECT_EQ(r[3], "ego (DMDP),1,21");
  EXPECT_EQ(r[4], "\"v1: lead, fast\",0,50");
  EXPECT_EQ(r[5], "\"v1: lead, fast\",1,72");
}

// The velocity figure draws the speed limit at the first ego's position: its CSV has it too,
// under the legend's name.
TEST(FigureCsv, VelocityFigureListsTheSpeedLimitAtTheEgo) {
  mr::FigureData d = two_tracks();
  d.egos[0].v_max_mps = {27.5, 27.5, 25};
  const auto r = rows(mr::figure_csv(mr::FigureKind::kVelocityTime, d));
  ASSERT_EQ(r.size(), 1u + 3u + 2u + 3u);
  EXPECT_EQ(r[0], "series,t_s,v_mps");
  EXPECT_EQ(r[1], "ego (DMDP),0,20");
  EXPECT_EQ(r[6], "v_max at the ego (DMDP),0,27.5");
  EXPECT_EQ(r[8], "v_max at the ego (DMDP),1,25");
  // without a speed limit in the data, no such rows
  EXPECT_EQ(rows(mr::figure_csv(mr::FigureKind::kVelocityTime, two_tracks())).size(), 1u + 3u + 2u);
}

TEST(FigureCsv, CalcTimeAndEmptyFigures) {
  const auto r = rows(mr::figure_csv(mr::FigureKind::kCalcTime, two_tracks()));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0], "series,t_s,plan_ms");
  EXPECT_EQ(r[2], "ego (DMDP),1,4");
  EXPECT_EQ(mr::figure_csv(mr::FigureKind::kValueMap, two_tracks()), "");  // no value map
  EXPECT_EQ(mr::figure_csv(mr::FigureKind::kPositionTime, mr::FigureData{}), "");
}
