// Band simplification (kept_points, the figures' zone bands): every point dropped lies within
// the tolerance of the segment drawn instead of it, checked by brute force on random polylines
// and pairs of them; the ends and the corners stay; straight runs shrink to their chords.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "render/plot_canvas.hpp"

namespace mr = merge::render;

namespace {

// [px] distance from p to the segment [a, b], in double precision
double segment_distance(ImVec2 p, ImVec2 a, ImVec2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  double u = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  u = std::min(1.0, std::max(0.0, u));
  return std::hypot(p.x - (a.x + u * dx), p.y - (a.y + u * dy));
}

// A random polyline: smooth stretches (a sampled curve, as the figures' runs) with kinks.
std::vector<ImVec2> random_polyline(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<ImVec2> p;
  float x = 100 * unit(rng), y = 100 * unit(rng), heading = 6.28f * unit(rng), turn = 0;
  for (std::size_t i = 0; i < n; ++i) {
    p.emplace_back(x, y);
    if (unit(rng) < 0.03f) heading += 3.0f * (unit(rng) - 0.5f);  // a kink
    if (unit(rng) < 0.1f) turn = 0.02f * (unit(rng) - 0.5f);      // the curvature changes
    heading += turn;
    const float step = 0.8f + 3.0f * unit(rng);
    x += step * std::cos(heading);
    y += step * std::sin(heading);
  }
  return p;
}

// Every point between two consecutive kept points is within tol of their segment.
void expect_within(const std::vector<ImVec2>& p, const std::vector<std::size_t>& kept, double tol) {
  ASSERT_FALSE(kept.empty());
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), p.size() - 1);
  for (std::size_t i = 0; i + 1 < kept.size(); ++i) {
    ASSERT_LT(kept[i], kept[i + 1]);
    for (std::size_t j = kept[i] + 1; j < kept[i + 1]; ++j)
      EXPECT_LE(segment_distance(p[j], p[kept[i]], p[kept[i + 1]]), tol + 1e-6) << "point " << j;
  }
}

}  // namespace

TEST(PolylineSimplification, DroppedPointsLieWithinTheToleranceOfTheirSegment) {
  std::mt19937 rng(7);
  std::size_t points = 0, kept_total = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<ImVec2> p = random_polyline(rng, 2 + trial * 3);
    for (float tol : {0.05f, 0.5f, 3.0f}) {
      const std::vector<std::size_t> kept = mr::kept_points(p, nullptr, tol);
      expect_within(p, kept, tol);
      if (tol == mr::kBandSimplifyPx) points += p.size(), kept_total += kept.size();
    }
  }
  EXPECT_LT(kept_total, points);  // some points do go
}

TEST(PolylineSimplification, ABandKeepsWhatEitherEdgeNeeds) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const std::size_t n = 2 + static_cast<std::size_t>(trial) * 4;
    const std::vector<ImVec2> bottom = random_polyline(rng, n), top = random_polyline(rng, n);
    const std::vector<std::size_t> kept = mr::kept_points(bottom, &top, 0.2f);
    expect_within(bottom, kept, 0.2);
    expect_within(top, kept, 0.2);
    // a straight edge needs nothing: what is kept is what the other edge needs
    std::vector<ImVec2> straight;
    for (std::size_t i = 0; i < n; ++i) straight.emplace_back(static_cast<float>(i), 50.0f);
    const std::vector<std::size_t> top_alone = mr::kept_points(top, nullptr, 0.2f);
    EXPECT_EQ(mr::kept_points(straight, &top, 0.2f), top_alone);
  }
}

TEST(PolylineSimplification, StraightRunsShrinkAndCornersStay) {
  // 301 collinear samples (a vehicle at constant speed): chords of at most 16 points each.
  std::vector<ImVec2> line;
  for (int i = 0; i <= 300; ++i) {
    const float f = static_cast<float>(i);
    line.emplace_back(10.0f + 2.5f * f, 700.0f - 1.3f * f);
  }
  const std::vector<std::size_t> few = mr::kept_points(line, nullptr, mr::kBandSimplifyPx);
  EXPECT_LE(few.size(), 2u + 300u / 16u);
  // A right angle: its corner stays, however fine the samples.
  std::vector<ImVec2> corner;
  for (int i = 0; i <= 10; ++i) corner.emplace_back(static_cast<float>(i), 0.0f);
  for (int i = 1; i <= 10; ++i) corner.emplace_back(10.0f, static_cast<float>(i));
  EXPECT_EQ(mr::kept_points(corner, nullptr, 0.5f), (std::vector<std::size_t>{0, 10, 20}));
  // No tolerance: every point stays.
  EXPECT_EQ(mr::kept_points(corner, nullptr, 0.0f).size(), corner.size());
}
