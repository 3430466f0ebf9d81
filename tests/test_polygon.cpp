// SPDX-License-Identifier: GPL-3.0-or-later
// The positive-winding resolution against hand-made cases and against Clipper's positive-fill
// union (an independent implementation) on random self-crossing rings.
#include <clipper.hpp>

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "polygon/polygon.h"

namespace hatch3d::polygon {
namespace {

Ring square(double x0, double y0, double side, bool clockwise = false) {
  Ring r;
  r.points = {{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}};
  if (clockwise) std::reverse(r.points.begin(), r.points.end());
  r.ids.assign(4, 0);
  return r;
}

double total_area(const std::vector<Ring>& rings) {
  double a = 0;
  for (const Ring& r : rings) a += signed_area(r);
  return a;
}

// Clipper works on integers: scale by 2^20 and compare areas in the same units.
double clipper_positive_area(const std::vector<Ring>& rings) {
  const double scale = 1 << 20;
  ClipperLib::Paths paths;
  for (const Ring& r : rings) {
    ClipperLib::Path p;
    for (const Vec2& v : r.points) p.emplace_back(std::llround(v[0] * scale), std::llround(v[1] * scale));
    paths.push_back(p);
  }
  ClipperLib::Clipper c;
  c.AddPaths(paths, ClipperLib::ptSubject, true);
  ClipperLib::Paths result;
  c.Execute(ClipperLib::ctUnion, result, ClipperLib::pftPositive, ClipperLib::pftPositive);
  double area = 0;
  for (const auto& p : result) area += ClipperLib::Area(p);
  return area / (scale * scale);
}

TEST(PositiveWinding, DisjointSquaresStayAsTheyAre) {
  const auto out = resolve_positive_winding({square(0, 0, 1), square(3, 0, 2)});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(total_area(out), 5.0);
}

TEST(PositiveWinding, OverlappingSquaresUnite) {
  const auto out = resolve_positive_winding({square(0, 0, 2), square(1, 1, 2)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 7.0);
  EXPECT_EQ(out[0].points.size(), 8u);
}

TEST(PositiveWinding, ReversedCopyCancels) {
  EXPECT_TRUE(resolve_positive_winding({square(0, 0, 2), square(0, 0, 2, true)}).empty());
}

TEST(PositiveWinding, DuplicateCopyIsOneSquare) {
  const auto out = resolve_positive_winding({square(0, 0, 2), square(0, 0, 2)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 4.0);
}

TEST(PositiveWinding, HoleIsClockwiseInsideItsOuter) {
  const auto out = resolve_positive_winding({square(0, 0, 4), square(1, 1, 2, true)});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(total_area(out), 12.0);
  EXPECT_TRUE((signed_area(out[0]) > 0) != (signed_area(out[1]) > 0));
}

TEST(PositiveWinding, NestedSameOrientationKeepsOnlyTheOuter) {
  const auto out = resolve_positive_winding({square(0, 0, 4), square(1, 1, 2)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 16.0);
}

TEST(PositiveWinding, FigureEightKeepsItsPositiveLobe) {
  // (0,0) -> (2,2) -> (2,0) -> (0,2): crosses at (1,1); one lobe counter-clockwise, one not.
  Ring eight;
  eight.points = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  eight.ids = {0, 1, 2, 3};
  const auto out = resolve_positive_winding({eight});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 1.0);
  EXPECT_DOUBLE_EQ(clipper_positive_area({eight}), 1.0);
}

TEST(PositiveWinding, EdgesKeepTheIdsOfTheirInputEdges) {
  Ring a = square(0, 0, 2), b = square(1, 1, 2);
  a.ids = {10, 11, 12, 13};
  b.ids = {20, 21, 22, 23};
  const auto out = resolve_positive_winding({a, b});
  ASSERT_EQ(out.size(), 1u);
  for (std::size_t i = 0; i < out[0].points.size(); ++i) {
    const Vec2& p = out[0].points[i];
    const Vec2& q = out[0].points[(i + 1) % out[0].points.size()];
    const std::uint32_t id = out[0].ids[i];
    // The edge lies on the input edge it names: on a's edges x or y is 0 or 2, on b's 1 or 3.
    const double level = (id == 10 || id == 12 || id == 20 || id == 22) ? p[1] : p[0];
    const double other = (id == 10 || id == 12 || id == 20 || id == 22) ? q[1] : q[0];
    EXPECT_EQ(level, other) << id;
    EXPECT_TRUE(id >= 20 ? (level == 1 || level == 3) : (level == 0 || level == 2)) << id;
  }
}

// Random noisy offsets of a circle cross themselves many times: the exact result's area
// matches Clipper's positive fill within its integer rounding.
TEST(PositiveWinding, NoisyCirclesMatchClipper) {
  std::mt19937 random(7);
  for (const int n : {200, 2000}) {
    std::uniform_real_distribution<double> noise(-0.3, 0.3);
    Ring ring;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n, r = 10 + noise(random) * (i % 7 == 0 ? 8 : 1);
      ring.points.push_back({r * std::cos(a), r * std::sin(a)});
      ring.ids.push_back(static_cast<std::uint32_t>(i));
    }
    const auto out = resolve_positive_winding({ring});
    EXPECT_NEAR(total_area(out), clipper_positive_area({ring}), 1e-6 * std::abs(total_area(out))) << n;
    // Two overlapping copies, one shifted: a union.
    Ring shifted = ring;
    for (auto& p : shifted.points) p[0] += 3;
    EXPECT_NEAR(total_area(resolve_positive_winding({ring, shifted})), clipper_positive_area({ring, shifted}),
                1e-6 * std::abs(total_area(out)))
        << n;
  }
}

}  // namespace
}  // namespace hatch3d::polygon
