// SPDX-License-Identifier: GPL-3.0-or-later
// toolpath::simplify_path: fewer points, none of the old ones farther than max_deviation from the
// new path, the seam and every change of width or speed kept, and the steps of a hatched wall's
// offsets that are larger than the tolerance still there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "toolpath/toolpath.h"

namespace {

using hatch3d::toolpath::Path;
using hatch3d::toolpath::Vec2;
constexpr double kPi = 3.14159265358979323846;

// Distance from p to the nearest point of the path's segments (computed here, not by the code
// under test: projection onto each segment).
double distance_to_path(const Vec2& p, const Path& path) {
  double best = INFINITY;
  const std::size_t n = path.points.size();
  for (std::size_t i = 0; i < path.segment_count(); ++i) {
    const Vec2& a = path.points[i];
    const Vec2& b = path.points[(i + 1) % n];
    const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
    const double t = l2 > 0 ? std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1]));
  }
  return best;
}

Path loop(const std::vector<Vec2>& points, double width = 0.35, double speed = 15) {
  Path p;
  p.closed = true;
  p.points = points;
  p.width.assign(points.size(), width);
  p.speed.assign(points.size(), speed);
  return p;
}

// A 40 mm circle sampled as a fine mesh's slice is: `count` points, radius r(angle).
template <class Radius>
std::vector<Vec2> circle(std::size_t count, Radius radius) {
  std::vector<Vec2> points;
  for (std::size_t i = 0; i < count; ++i) {
    const double a = 2 * kPi * static_cast<double>(i) / static_cast<double>(count);
    points.push_back({radius(a) * std::cos(a), radius(a) * std::sin(a)});
  }
  return points;
}

TEST(SimplifyPath, AFineCircleKeepsFewPointsAllWithinTheTolerance) {
  const Path before = loop(circle(1800, [](double) { return 20.0; }));
  Path after = before;
  hatch3d::toolpath::simplify_path(after, 0.01);
  // A chord of a 20 mm circle deviates 0.01 mm at about 1.26 mm long: some 100 points.
  EXPECT_LT(after.points.size(), 200u);
  EXPECT_GT(after.points.size(), 50u);
  EXPECT_TRUE(after.closed);
  EXPECT_EQ(after.points.front(), before.points.front());  // the seam, where the travel arrives
  ASSERT_EQ(after.width.size(), after.points.size());
  ASSERT_EQ(after.speed.size(), after.points.size());
  for (const Vec2& p : before.points) EXPECT_LE(distance_to_path(p, after), 0.01 + 1e-12);
  // ...and the new points are old ones, so the new path stays on the old one too.
  for (const Vec2& p : after.points) EXPECT_EQ(distance_to_path(p, before), 0.0);
}

TEST(SimplifyPath, AHatchedWallKeepsEveryOffsetStepLargerThanTheTolerance) {
  // The outer wall of a hatched layer: the outline displaced by the tone, here in 12 sectors
  // alternating by 0.04 mm (the paper's offsets are up to 0.08 mm).
  const auto radius = [](double a) { return 20.0 + (static_cast<int>(std::floor(a / (2 * kPi) * 12)) % 2 ? 0.04 : 0.0); };
  const Path before = loop(circle(2400, radius));
  Path after = before;
  hatch3d::toolpath::simplify_path(after, 0.01);
  EXPECT_LT(after.points.size(), before.points.size() / 5);
  for (const Vec2& p : before.points) EXPECT_LE(distance_to_path(p, after), 0.01 + 1e-12);
  // Each sector's radius, read back from the simplified wall at its middle, is the one the tone
  // asked for within the tolerance: the hatching is intact.
  for (int sector = 0; sector < 12; ++sector) {
    const double a = (sector + 0.5) * 2 * kPi / 12;
    const double r = radius(a);
    // The wall's radius in direction a: the path's point nearest the ray, by bisection of the
    // distance to the path along the ray.
    double lo = r - 0.03, hi = r + 0.03;
    for (int k = 0; k < 60; ++k) {
      const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
      const double d1 = distance_to_path({m1 * std::cos(a), m1 * std::sin(a)}, after);
      const double d2 = distance_to_path({m2 * std::cos(a), m2 * std::sin(a)}, after);
      (d1 < d2 ? hi : lo) = d1 < d2 ? m2 : m1;
    }
    EXPECT_NEAR(0.5 * (lo + hi), r, 0.01) << "sector " << sector;
  }
}

TEST(SimplifyPath, EveryChangeOfWidthOrSpeedStays) {
  // A horizontal hatching line: 0.4 mm samples, each with its width and the speed of constant flow,
  // and runs of equal samples in between (a flat tone).
  Path line;
  line.closed = false;
  const std::vector<double> widths = {0.3, 0.3, 0.3, 0.5, 0.5, 0.2, 0.2, 0.2, 0.2, 0.6};
  for (std::size_t i = 0; i <= widths.size(); ++i) line.points.push_back({0.4 * static_cast<double>(i), 0.0});
  for (const double w : widths) {
    line.width.push_back(w);
    line.speed.push_back(0.875 / (w * 0.1));
  }
  line.speed[1] = 99;  // a speed change alone splits too
  Path after = line;
  hatch3d::toolpath::simplify_path(after, 0.01);
  // Runs: [0.3 s], [0.3 99], [0.3 s], [0.5 0.5], [0.2 x4], [0.6]: 6 segments, 7 points.
  ASSERT_EQ(after.points.size(), 7u);
  ASSERT_EQ(after.width.size(), 6u);
  // At every distance along the line the bead has the width and speed it had.
  for (double x = 0.05; x < 4.0; x += 0.1) {
    const auto segment_at = [&](const Path& p) {
      std::size_t i = 0;
      while (i + 1 < p.segment_count() && p.points[i + 1][0] <= x) ++i;
      return i;
    };
    const std::size_t i = segment_at(line), j = segment_at(after);
    EXPECT_EQ(after.width[j], line.width[i]) << "at x = " << x;
    EXPECT_EQ(after.speed[j], line.speed[i]) << "at x = " << x;
  }
  EXPECT_EQ(after.points.front(), line.points.front());
  EXPECT_EQ(after.points.back(), line.points.back());
}

TEST(SimplifyPath, OffOrNothingToDropLeavesThePathAsItIs) {
  const Path fine = loop(circle(400, [](double) { return 5.0; }));
  Path off = fine;
  hatch3d::toolpath::simplify_path(off, 0.0);
  EXPECT_EQ(off.points, fine.points);
  // A loop smaller than the tolerance keeps its points rather than collapse to a line.
  const Path tiny = loop(circle(8, [](double) { return 0.004; }));
  Path t = tiny;
  hatch3d::toolpath::simplify_path(t, 0.01);
  EXPECT_EQ(t.points, tiny.points);
  // A square's corners all stay.
  const Path square = loop({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  Path s = square;
  hatch3d::toolpath::simplify_path(s, 0.01);
  EXPECT_EQ(s.points, square.points);
}

}  // namespace
