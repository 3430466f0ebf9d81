// SPDX-License-Identifier: GPL-3.0-or-later
// The positive-winding resolution against hand-made cases and against Clipper's positive-fill
// union (an independent implementation) on random self-crossing rings; every result is also
// checked exactly by boundary_problem (simple rings, no crossings, proper nesting), and that
// check is itself shown to catch each kind of broken boundary.
#include <clipper.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "polygon/polygon.h"

namespace hatch3d::polygon {
namespace {

Ring make_ring(std::vector<Vec2> points) {
  Ring r;
  r.points = std::move(points);
  for (std::size_t i = 0; i < r.points.size(); ++i) r.ids.push_back(static_cast<std::uint32_t>(i));
  return r;
}

Ring square(double x0, double y0, double side, bool clockwise = false) {
  Ring r = make_ring({{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}});
  if (clockwise) std::reverse(r.points.begin(), r.points.end());
  r.ids.assign(4, 0);
  return r;
}

Ring reversed(Ring r) {
  std::reverse(r.points.begin(), r.points.end());
  std::reverse(r.ids.begin(), r.ids.end());
  return r;
}

double total_area(const std::vector<Ring>& rings) {
  double a = 0;
  for (const Ring& r : rings) a += signed_area(r);
  return a;
}

double perimeter(const std::vector<Ring>& rings) {
  double length = 0;
  for (const Ring& r : rings)
    for (std::size_t i = 0; i < r.points.size(); ++i) {
      const Vec2 &a = r.points[i], &b = r.points[(i + 1) % r.points.size()];
      length += std::hypot(b[0] - a[0], b[1] - a[1]);
    }
  return length;
}

constexpr double kScale = 1 << 20;

// Clipper works on integers: scale by 2^20 and compare areas in the same units.
double clipper_positive_area(const std::vector<Ring>& rings) {
  ClipperLib::Paths paths;
  for (const Ring& r : rings) {
    ClipperLib::Path p;
    for (const Vec2& v : r.points) p.emplace_back(std::llround(v[0] * kScale), std::llround(v[1] * kScale));
    paths.push_back(p);
  }
  ClipperLib::Clipper c;
  c.AddPaths(paths, ClipperLib::ptSubject, true);
  ClipperLib::Paths result;
  c.Execute(ClipperLib::ctUnion, result, ClipperLib::pftPositive, ClipperLib::pftPositive);
  double area = 0;
  for (const auto& p : result) area += ClipperLib::Area(p);
  return area / (kScale * kScale);
}

// Clipper moves every input point and every crossing it makes by at most half a unit on each
// axis, so its area is off by at most about the input's perimeter times 2^-20 units.
double clipper_tolerance(const std::vector<Ring>& input) { return perimeter(input) / kScale + 1e-12; }

// Resolves, checks the result exactly, and compares its area with Clipper's.
std::vector<Ring> resolve_checked(const std::vector<Ring>& input) {
  std::vector<Ring> out = resolve_positive_winding(input);
  EXPECT_EQ(boundary_problem(out), "");
  EXPECT_NEAR(total_area(out), clipper_positive_area(input), clipper_tolerance(input));
  return out;
}

// The noisy offset of a circle: every vertex moved radially by up to `radial` vertex spacings
// and along the ring by up to `along` spacings (neighbours swap order: loops and figure-8s).
Ring noisy_circle(double cx, double cy, double r, int n, double along, double radial, std::mt19937& random) {
  const double spacing = 2 * M_PI * r / n;
  std::uniform_real_distribution<double> t(-along, along), d(-radial * spacing, radial * spacing);
  Ring ring;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * (i + t(random)) / n, rr = r + d(random);
    ring.points.push_back({cx + rr * std::cos(a), cy + rr * std::sin(a)});
    ring.ids.push_back(static_cast<std::uint32_t>(i));
  }
  return ring;
}

TEST(PositiveWinding, DisjointSquaresStayAsTheyAre) {
  const auto out = resolve_checked({square(0, 0, 1), square(3, 0, 2)});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(total_area(out), 5.0);
}

TEST(PositiveWinding, OverlappingSquaresUnite) {
  ResolveStats stats;
  const auto out = resolve_positive_winding({square(0, 0, 2), square(1, 1, 2)}, &stats);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 7.0);
  EXPECT_EQ(out[0].points.size(), 8u);
  EXPECT_EQ(stats.crossings, 2u);
  EXPECT_EQ(stats.crossing_rings, 2u);
  EXPECT_EQ(stats.resolved_edges, 4u);
}

TEST(PositiveWinding, ReversedCopyCancels) {
  EXPECT_TRUE(resolve_positive_winding({square(0, 0, 2), square(0, 0, 2, true)}).empty());
}

TEST(PositiveWinding, DuplicateCopyIsOneSquare) {
  const auto out = resolve_checked({square(0, 0, 2), square(0, 0, 2)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 4.0);
}

TEST(PositiveWinding, HoleIsClockwiseInsideItsOuter) {
  const auto out = resolve_checked({square(0, 0, 4), square(1, 1, 2, true)});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(total_area(out), 12.0);
  EXPECT_TRUE((signed_area(out[0]) > 0) != (signed_area(out[1]) > 0));
}

TEST(PositiveWinding, NestedSameOrientationKeepsOnlyTheOuter) {
  const auto out = resolve_checked({square(0, 0, 4), square(1, 1, 2)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 16.0);
}

TEST(PositiveWinding, IslandInAHoleStays) {
  const auto out = resolve_checked({square(0, 0, 6), square(1, 1, 4, true), square(2, 2, 2)});
  ASSERT_EQ(out.size(), 3u);
  EXPECT_DOUBLE_EQ(total_area(out), 36.0 - 16.0 + 4.0);
}

TEST(PositiveWinding, LoneClockwiseRingIsEmpty) {
  EXPECT_TRUE(resolve_positive_winding({square(0, 0, 2, true)}).empty());
}

TEST(PositiveWinding, DegenerateRingsAreIgnored) {
  Ring line = make_ring({{0, 0}, {1, 0}, {2, 0}});  // there and back along a line
  Ring point = make_ring({{1, 1}, {1, 1}, {1, 1}});
  const auto out = resolve_checked({line, point, square(5, 5, 1)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 1.0);
}

TEST(PositiveWinding, ZeroLengthEdgesAreIgnored) {
  Ring r = make_ring({{0, 0}, {0, 0}, {2, 0}, {2, 2}, {2, 2}, {0, 2}, {0, 0}});
  const auto out = resolve_checked({r});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].points.size(), 4u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 4.0);
}

TEST(PositiveWinding, FigureEightKeepsItsPositiveLobe) {
  // (0,0) -> (2,2) -> (2,0) -> (0,2): crosses at (1,1); one lobe counter-clockwise, one not.
  Ring eight = make_ring({{0, 0}, {2, 2}, {2, 0}, {0, 2}});
  const auto out = resolve_checked({eight});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 1.0);
  EXPECT_DOUBLE_EQ(clipper_positive_area({eight}), 1.0);
  // The same ring the other way round keeps the other lobe.
  const auto other = resolve_checked({reversed(eight)});
  ASSERT_EQ(other.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(other[0]), 1.0);
  EXPECT_NE(out[0].points, other[0].points);
}

TEST(PositiveWinding, FigureEightWithBothLobesPositive) {
  // A ring that crosses itself twice: the middle lobe is clockwise and drops out, the two outer
  // lobes stay as two rings meeting nowhere.
  Ring r = make_ring({{0, 0}, {3, 2}, {6, 0}, {6, 2}, {3, 0}, {0, 2}});
  const auto out = resolve_checked({r});
  EXPECT_EQ(out.size(), 2u);
  for (const Ring& ring : out) EXPECT_GT(signed_area(ring), 0);
}

TEST(PositiveWinding, RingThatWindsTwice) {
  // Around the unit square twice: winding 2 inside, so one reversed copy leaves it positive and
  // two cancel it.
  Ring twice = make_ring({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}, {1, 0}, {1, 1}, {0, 1}});
  const Ring back = square(0, 0, 1, true);
  auto out = resolve_checked({twice});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 1.0);
  out = resolve_checked({twice, back});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 1.0);
  EXPECT_TRUE(resolve_positive_winding({twice, back, back}).empty());
  // A loop inside a loop, joined by two crossing edges: winding 2 in the inner square. A
  // reversed inner square brings it down to 1 (still inside), two make it a hole.
  Ring spiral = make_ring({{0, 0}, {4, 0}, {4, 4}, {0, 4}, {1, 1}, {3, 1}, {3, 3}, {1, 3}});
  const Ring inner_back = square(1, 1, 2, true);
  const double alone = total_area(resolve_checked({spiral}));
  EXPECT_NEAR(total_area(resolve_checked({spiral, inner_back})), alone, 1e-12);
  out = resolve_checked({spiral, inner_back, inner_back});
  EXPECT_NEAR(total_area(out), alone - 4.0, 1e-12);
}

TEST(PositiveWinding, CoincidentEdgesOfTwoRingsVanish) {
  // Side by side: the shared edge runs both ways and cancels.
  auto out = resolve_checked({square(0, 0, 1), square(1, 0, 1)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 2.0);
  for (const Vec2& p : out[0].points) EXPECT_TRUE(p[1] == 0 || p[1] == 1 || p[0] == 0 || p[0] == 2);
  // Sharing part of an edge, and a square sharing a whole edge with a bigger one.
  out = resolve_checked({square(0, 0, 2), square(2, 1, 2)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 8.0);
  out = resolve_checked({square(0, 0, 2), make_ring({{2, 0}, {3, 1}, {2, 2}})});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 5.0);
  // Coincident and in the same direction: the overlap of two squares stacked halfway.
  out = resolve_checked({square(0, 0, 2), make_ring({{0, 0}, {2, 0}, {2, 1}, {0, 1}})});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 4.0);
}

TEST(PositiveWinding, OverlappingCopiesAreOneRing) {
  std::mt19937 random(3);
  const Ring ring = noisy_circle(0, 0, 10, 500, 1.5, 1.5, random);
  const auto one = resolve_checked({ring});
  const auto three = resolve_checked({ring, ring, ring});
  ASSERT_EQ(three.size(), one.size());
  EXPECT_NEAR(total_area(three), total_area(one), 1e-9);
  // A copy that starts elsewhere along the ring is the same ring.
  Ring rotated = ring;
  std::rotate(rotated.points.begin(), rotated.points.begin() + 123, rotated.points.end());
  EXPECT_NEAR(total_area(resolve_checked({ring, rotated})), total_area(one), 1e-9);
}

TEST(PositiveWinding, ReversedCopiesCancelToEmpty) {
  std::mt19937 random(4);
  const Ring ring = noisy_circle(0, 0, 10, 500, 1.5, 1.5, random);
  EXPECT_TRUE(resolve_positive_winding({ring, reversed(ring)}).empty());
  EXPECT_TRUE(resolve_positive_winding({ring, ring, reversed(ring), reversed(ring)}).empty());
  // Reversing the copy of a self-crossing ring also cancels its loops of winding 2.
  EXPECT_TRUE(resolve_positive_winding({reversed(ring), ring}).empty());
}

TEST(PositiveWinding, RingsTouchingAtOneVertexStayApart) {
  auto out = resolve_checked({square(0, 0, 1), square(1, 1, 1)});
  ASSERT_EQ(out.size(), 2u);
  for (const Ring& r : out) {
    EXPECT_EQ(r.points.size(), 4u);
    EXPECT_DOUBLE_EQ(signed_area(r), 1.0);
  }
  // A vertex touching the inside of another ring's edge.
  out = resolve_checked({square(0, 0, 2), make_ring({{2, 1}, {4, 0}, {4, 2}})});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(total_area(out), 6.0);
}

TEST(PositiveWinding, HoleTouchingItsOuterAtAVertex) {
  // The hole's corner (2,0) lies on the outer's bottom edge: one ring walking round both would
  // pass (2,0) twice; it comes out as an outer and a clockwise hole meeting at that point.
  const Ring outer = square(0, 0, 4);
  const Ring hole = make_ring({{2, 0}, {1, 2}, {3, 2}});  // clockwise
  auto out = resolve_checked({outer, hole});
  ASSERT_EQ(out.size(), 2u);
  std::sort(out.begin(), out.end(), [](const Ring& a, const Ring& b) { return signed_area(a) > signed_area(b); });
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 16.0);
  EXPECT_DOUBLE_EQ(signed_area(out[1]), -2.0);
  EXPECT_EQ(out[0].points.size(), 5u);  // the touching point is a vertex of the outer
  // The same touching at a vertex of the outer: a hole in the corner.
  out = resolve_checked({outer, make_ring({{0, 0}, {1, 2}, {2, 1}})});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(total_area(out), 16.0 - 1.5);
  // And a self-crossing ring whose positive part touches its own hole.
  out = resolve_checked({make_ring({{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 0}, {2, 0}, {1, 2}, {3, 2}, {2, 0}})});
  EXPECT_NEAR(total_area(out), 14.0, 1e-12);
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
// matches Clipper's positive fill within its integer rounding, and the result checks out.
TEST(PositiveWinding, NoisyCirclesMatchClipper) {
  std::mt19937 random(7);
  for (const int n : {2000, 20000}) {
    ResolveStats stats;
    const Ring ring = noisy_circle(0, 0, 10, n, 1.5, 1.5, random);
    const auto out = resolve_positive_winding({ring}, &stats);
    EXPECT_GT(stats.crossings, static_cast<std::size_t>(n / 50)) << n;
    EXPECT_EQ(boundary_problem(out), "") << n;
    EXPECT_NEAR(total_area(out), clipper_positive_area({ring}), clipper_tolerance({ring})) << n;
    // With a noisy hole, a second ring crossing both, and a spiky ring (radial spikes).
    const Ring hole = reversed(noisy_circle(0, 0, 5, n / 4, 1.5, 1.5, random));
    const Ring beside = noisy_circle(12, 0, 4, n / 4, 1.5, 1.5, random);
    Ring spiky = noisy_circle(-8, 3, 3, n / 4, 0.3, 1, random);
    for (std::size_t i = 0; i < spiky.points.size(); i += 7) spiky.points[i][0] *= 1.1;
    const std::vector<Ring> input = {ring, hole, beside, spiky};
    const auto all = resolve_positive_winding(input);
    EXPECT_EQ(boundary_problem(all), "") << n;
    EXPECT_NEAR(total_area(all), clipper_positive_area(input), clipper_tolerance(input)) << n;
  }
}

// Rings on a small integer grid: collinear overlaps, vertices on edges, repeated vertices and
// crossings through vertices everywhere.
TEST(PositiveWinding, RandomGridRingsMatchClipper) {
  std::mt19937 random(11);
  std::uniform_int_distribution<int> count(3, 12), rings(1, 4);
  for (int trial = 0; trial < 3000; ++trial) {
    std::uniform_int_distribution<int> coordinate(0, 2 + trial % 7);
    std::vector<Ring> input;
    for (int r = rings(random); r > 0; --r) {
      std::vector<Vec2> points;
      for (int k = count(random); k > 0; --k) points.push_back({double(coordinate(random)), double(coordinate(random))});
      input.push_back(make_ring(points));
    }
    const auto out = resolve_positive_winding(input);
    ASSERT_EQ(boundary_problem(out), "") << "trial " << trial;
    ASSERT_NEAR(total_area(out), clipper_positive_area(input), clipper_tolerance(input)) << "trial " << trial;
  }
}

TEST(PositiveWinding, ManySmallRingsSomeOverlapping) {
  std::vector<Ring> input;
  std::mt19937 random(5);
  for (int k = 0; k < 400; ++k) {
    input.push_back(noisy_circle(k % 20 - (k % 25 == 24 ? 0.5 : 0), k / 20, 0.3, 50, 0.3, 0.5, random));
  }
  input.push_back(reversed(noisy_circle(5, 5, 0.2, 50, 0.3, 0.5, random)));  // a hole in one of them
  ResolveStats stats;
  const auto out = resolve_positive_winding(input, &stats);
  EXPECT_EQ(boundary_problem(out), "");
  EXPECT_NEAR(total_area(out), clipper_positive_area(input), clipper_tolerance(input));
  EXPECT_EQ(stats.crossing_rings, 2u * 16u);
}

// A ring around many rings: the winding around each comes from an index of its edges by y.
TEST(PositiveWinding, ManyRingsInsideABigOne) {
  std::mt19937 random(8);
  std::vector<Ring> input = {noisy_circle(0, 0, 10, 2000, 0.3, 0.5, random)};
  for (int k = 0; k < 36; ++k) {
    const double x = -6 + 2 * (k % 6) + (k % 9 == 4 ? 1.2 : 0), y = -6 + 2 * (k / 6);
    Ring ring = noisy_circle(x, y, 0.7, 40, 0.3, 0.5, random);
    input.push_back(k % 2 ? reversed(ring) : ring);  // holes, and islands that change nothing
  }
  input.push_back(noisy_circle(30, 0, 1, 40, 0.3, 0.5, random));  // outside
  const auto out = resolve_checked(input);
  EXPECT_NEAR(total_area(out), clipper_positive_area(input), clipper_tolerance(input));
}

// The check catches each way a boundary can be wrong.
TEST(BoundaryProblem, CatchesBrokenBoundaries) {
  EXPECT_EQ(boundary_problem({square(0, 0, 1), square(1, 1, 1), square(3, 0, 4), square(4, 1, 1, true)}), "");
  EXPECT_NE(boundary_problem({make_ring({{0, 0}, {2, 2}, {2, 0}, {0, 2}})}), "");             // figure-8
  EXPECT_NE(boundary_problem({make_ring({{0, 0}, {2, 0}, {1, 0}, {1, 1}})}), "");             // folds back
  EXPECT_NE(boundary_problem({make_ring({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}})}), "");     // touches itself
  EXPECT_NE(boundary_problem({square(0, 0, 2), square(1, 1, 2)}), "");                         // rings cross
  EXPECT_NE(boundary_problem({square(0, 0, 1), square(1, 0, 1)}), "");                         // share an edge
  EXPECT_NE(boundary_problem({square(0, 0, 4), square(1, 1, 2)}), "");                         // outer in outer
  EXPECT_NE(boundary_problem({square(0, 0, 2, true)}), "");                                    // hole in nothing
  EXPECT_NE(boundary_problem({square(0, 0, 4), square(5, 1, 2, true)}), "");                   // hole outside
  // Through vertices only: from inside the square to outside at (2,0), back in at (0,2).
  EXPECT_NE(boundary_problem({square(0, 0, 4), make_ring({{1, 1}, {2, 0}, {3, -1}, {-1, -1}, {0, 2}})}), "");
  EXPECT_NE(boundary_problem({make_ring({{0, 0}, {1, 0}})}), "");                              // too short
}


// Clipper's intersection or difference of two ring sets, each filled by the positive rule.
double clipper_area(const std::vector<Ring>& a, const std::vector<Ring>& b, ClipperLib::ClipType type) {
  auto paths = [](const std::vector<Ring>& rings) {
    ClipperLib::Paths out;
    for (const Ring& r : rings) {
      ClipperLib::Path p;
      for (const Vec2& v : r.points) p.emplace_back(std::llround(v[0] * kScale), std::llround(v[1] * kScale));
      out.push_back(p);
    }
    return out;
  };
  ClipperLib::Clipper c;
  c.AddPaths(paths(a), ClipperLib::ptSubject, true);
  c.AddPaths(paths(b), ClipperLib::ptClip, true);
  ClipperLib::Paths result;
  c.Execute(type, result, ClipperLib::pftPositive, ClipperLib::pftPositive);
  double area = 0;
  for (const auto& p : result) area += ClipperLib::Area(p);
  return area / (kScale * kScale);
}

// Winding >= 2 over two resolved sets is their intersection; one set reversed and winding >= 1
// is their difference. Both against Clipper's own intersection and difference. Resolved sets
// have rounded crossing points (thirds, sevenths): this once gave needles whose rounded
// boundaries crossed, in 18 of these 3,000 operations.
TEST(WindingAtLeast, IntersectionAndDifferenceMatchClipper) {
  std::mt19937 random(23);
  std::uniform_int_distribution<int> count(3, 10), rings(1, 3);
  for (int trial = 0; trial < 1500; ++trial) {
    std::uniform_int_distribution<int> coordinate(0, 2 + trial % 6);
    std::vector<Ring> a, b;
    for (auto* set : {&a, &b})
      for (int r = rings(random); r > 0; --r) {
        std::vector<Vec2> points;
        for (int k = count(random); k > 0; --k) points.push_back({double(coordinate(random)), double(coordinate(random))});
        set->push_back(make_ring(points));
      }
    const std::vector<Ring> ra = resolve_positive_winding(a), rb = resolve_positive_winding(b);
    std::vector<Ring> both = ra;
    both.insert(both.end(), rb.begin(), rb.end());
    const auto intersection = resolve_winding_at_least(both, 2);
    ASSERT_NEAR(total_area(intersection), clipper_area(a, b, ClipperLib::ctIntersection), 2 * clipper_tolerance(both))
        << "trial " << trial;
    std::vector<Ring> minus = ra;
    for (const Ring& r : rb) minus.push_back(reversed(r));
    const auto difference = resolve_winding_at_least(minus, 1);
    ASSERT_EQ(boundary_problem(intersection), "") << "trial " << trial;
    ASSERT_EQ(boundary_problem(difference), "") << "trial " << trial;
    ASSERT_NEAR(total_area(difference), clipper_area(a, b, ClipperLib::ctDifference), 2 * clipper_tolerance(both))
        << "trial " << trial;
  }
}

// The Boolean operations check no ring of their inputs against itself (resolved rings are
// simple): their answers must be exactly, point for point, those of the full resolution of the
// same rings. Grid rings (touching, overlapping, vertices on edges) and alike noisy circles.
Regions regions_of(const std::vector<Ring>& rings) { return to_regions(resolve_positive_winding(rings)); }

std::vector<Ring> rings_of(const Regions& regions, bool reverse) {
  std::vector<Ring> rings;
  for (const Region& r : regions) {
    for (const auto* points : [&] {
           std::vector<const std::vector<Vec2>*> all{&r.outer};
           for (const auto& h : r.holes) all.push_back(&h);
           return all;
         }()) {
      Ring ring;
      ring.points = *points;
      if (reverse) std::reverse(ring.points.begin(), ring.points.end());
      ring.ids.assign(ring.points.size(), 0);
      rings.push_back(std::move(ring));
    }
  }
  return rings;
}

void expect_same_regions(const Regions& got, const Regions& want, int trial, const char* what) {
  ASSERT_EQ(got.size(), want.size()) << what << ", trial " << trial;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].outer, want[i].outer) << what << ", trial " << trial;
    ASSERT_EQ(got[i].holes, want[i].holes) << what << ", trial " << trial;
  }
}

TEST(RegionBooleans, EqualTheFullResolutionOfTheSameRings) {
  std::mt19937 random(29);
  std::uniform_int_distribution<int> count(3, 10), rings(1, 3);
  std::uniform_real_distribution<double> shift(-0.02, 0.02);
  int met = 0;
  for (int trial = 0; trial < 1200; ++trial) {
    std::vector<Ring> a, b;
    if (trial % 3 == 2) {  // alike outlines, as neighbouring layers' are
      a.push_back(noisy_circle(0, 0, 5, 60, 0.2, 0.3, random));
      b.push_back(noisy_circle(shift(random), shift(random), 5 + shift(random), 60, 0.2, 0.3, random));
      b.push_back(noisy_circle(shift(random), 0, 2, 24, 0.2, 0.3, random));
      b.back() = reversed(b.back());
    } else {
      std::uniform_int_distribution<int> coordinate(0, 2 + trial % 6);
      for (auto* set : {&a, &b})
        for (int r = rings(random); r > 0; --r) {
          std::vector<Vec2> points;
          for (int k = count(random); k > 0; --k) points.push_back({double(coordinate(random)), double(coordinate(random))});
          set->push_back(make_ring(points));
        }
    }
    const Regions ra = regions_of(a), rb = regions_of(b);
    if (ra.empty() || rb.empty()) continue;
    std::vector<Ring> both = rings_of(ra, false), minus = both;
    for (const Ring& r : rings_of(rb, false)) both.push_back(r);
    for (const Ring& r : rings_of(rb, true)) minus.push_back(r);
    ResolveStats stats;
    const Regions full_union = to_regions(resolve_positive_winding(both, &stats));
    met += stats.crossings > 0;
    expect_same_regions(unite(ra, rb), full_union, trial, "union");
    expect_same_regions(intersect(ra, rb), to_regions(resolve_winding_at_least(both, 2)), trial, "intersection");
    expect_same_regions(subtract(ra, rb), to_regions(resolve_positive_winding(minus)), trial, "difference");
  }
  EXPECT_GT(met, 600);  // most pairs meet: the operations were not all answered whole
}

TEST(WindingAtLeast, ThreeSquaresMeetInOneCell) {
  const auto out = resolve_winding_at_least({square(0, 0, 2), square(1, 0, 2), square(0, 1, 2)}, 3);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(out[0]), 1.0);
  EXPECT_TRUE(resolve_winding_at_least({square(0, 0, 1), square(5, 0, 1)}, 2).empty());
}

// ---------------------------------------------------------------------------------------------
// The floating-point baseline of the robustness studies (Arithmetic::floating_point).

// On generic input (no three points near a line) the baseline is the same algorithm giving the
// same region: the study compares an honest implementation, not a broken one.
TEST(FloatingPointBaseline, GenericInputGivesTheExactRegion) {
  std::mt19937 random(7);
  for (const int n : {2000, 20000}) {
    const Ring ring = noisy_circle(0, 0, 10, n, 1.5, 1.5, random);
    const auto exact = resolve_positive_winding({ring});
    const auto floating = resolve_positive_winding({ring}, nullptr, Arithmetic::floating_point);
    EXPECT_EQ(boundary_problem(floating), "") << n;
    EXPECT_EQ(floating.size(), exact.size()) << n;
    EXPECT_NEAR(total_area(floating), total_area(exact), 1e-9 * std::abs(total_area(exact))) << n;
  }
  // Small integers: every double evaluation is exact, so the two agree to the bit.
  std::mt19937 grid(3);
  std::uniform_int_distribution<int> coordinate(0, 6), count(3, 10);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Ring> input;
    for (int r = 0; r < 3; ++r) {
      std::vector<Vec2> points;
      for (int k = count(grid); k > 0; --k) points.push_back({double(coordinate(grid)), double(coordinate(grid))});
      input.push_back(make_ring(points));
    }
    const auto floating = resolve_positive_winding(input, nullptr, Arithmetic::floating_point);
    ASSERT_EQ(boundary_problem(floating), "") << trial;
    ASSERT_NEAR(total_area(floating), total_area(resolve_positive_winding(input)), 1e-12) << trial;
  }
}

// The same grid rings with coordinates in tenths of a millimetre and rotated (as a model's
// outline is after a rotation): collinear overlaps and vertices on edges become near-degenerate
// to rounding. The exact resolution is right every time (checked against Clipper); the
// floating-point baseline's tolerance decisions contradict each other on some of them, which it
// reports as an exception or returns as a broken boundary. This is what the studies' exact
// versus double table measures.
TEST(FloatingPointBaseline, NearDegenerateRingsBreakOnlyTheBaseline) {
  std::mt19937 random(11);
  std::uniform_int_distribution<int> count(3, 12), rings(1, 4);
  int exact_failures = 0, floating_failures = 0;
  constexpr int kTrials = 600;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::uniform_int_distribution<int> coordinate(0, 2 + trial % 7);
    const double angle = 0.3 + 0.001 * trial, c = std::cos(angle), s = std::sin(angle);
    std::vector<Ring> input;
    for (int r = rings(random); r > 0; --r) {
      std::vector<Vec2> points;
      for (int k = count(random); k > 0; --k) {
        const double x = 0.1 * coordinate(random), y = 0.1 * coordinate(random);
        points.push_back({c * x - s * y + 100, s * x + c * y + 50});
      }
      input.push_back(make_ring(points));
    }
    const auto exact = resolve_positive_winding(input);
    const bool exact_ok = boundary_problem(exact).empty() &&
                          std::abs(total_area(exact) - clipper_positive_area(input)) <= clipper_tolerance(input);
    exact_failures += !exact_ok;
    try {
      const auto floating = resolve_positive_winding(input, nullptr, Arithmetic::floating_point);
      floating_failures += !boundary_problem(floating).empty() ||
                           std::abs(total_area(floating) - total_area(exact)) > clipper_tolerance(input);
    } catch (const std::runtime_error&) {
      ++floating_failures;
    }
  }
  EXPECT_EQ(exact_failures, 0);
  EXPECT_GT(floating_failures, kTrials / 20) << "the baseline no longer shows what exactness buys";
  std::cout << "near-degenerate rings: exact " << exact_failures << ", floating point " << floating_failures << " of "
            << kTrials << " failed\n";
}

}  // namespace
}  // namespace hatch3d::polygon
