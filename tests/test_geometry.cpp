// SPDX-License-Identifier: GPL-3.0-or-later
// The geometry kernel (polygon.h) against independent oracles: CGAL's exact-constructions
// kernel (Epeck: rational arithmetic, nothing shared with the kernel's filter) for orientation,
// segment intersection and point location; GMP rationals for signs and areas; Boost.Geometry
// for areas and Boolean operations; an angle sum for winding numbers. Inputs are random and
// degenerate on purpose: integer grids (collinear points, shared vertices, touching and
// overlapping segments by the thousand), scaled by powers of two to huge and tiny magnitudes
// (which keeps every degeneracy), points one ulp off a line, subnormals and overflow. Then the
// region operations and the constant offset (moved here from the hatch tests).
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "polygon/polygon.h"

namespace hatch3d::polygon {
namespace {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using Q = CGAL::Gmpq;
namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint, false>;  // counter-clockwise outers
using BMulti = bg::model::multi_polygon<BPolygon>;
using BOpenPolygon = bg::model::polygon<BPoint, false, false>;  // counter-clockwise, not closed

EK::Point_2 ek(const Vec2& p) { return {p[0], p[1]}; }

int oracle_cross(const Vec2& a1, const Vec2& b1, const Vec2& a2, const Vec2& b2) {
  const Q d = (Q(b1[0]) - Q(a1[0])) * (Q(b2[1]) - Q(a2[1])) - (Q(b1[1]) - Q(a1[1])) * (Q(b2[0]) - Q(a2[0]));
  return CGAL::sign(d);
}

int oracle_orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  return static_cast<int>(CGAL::orientation(ek(a), ek(b), ek(c)));
}

Contact oracle_contact(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (a == b || c == d) {
    const bool meet = a == b ? (c == d ? a == c : EK::Segment_2(ek(c), ek(d)).has_on(ek(a)))
                             : EK::Segment_2(ek(a), ek(b)).has_on(ek(c));
    return meet ? Contact::touching : Contact::none;
  }
  const EK::Segment_2 s(ek(a), ek(b)), t(ek(c), ek(d));
  const auto result = CGAL::intersection(s, t);
  if (!result) return Contact::none;
  if (boost::get<EK::Segment_2>(&*result)) return Contact::overlapping;
  const EK::Point_2& p = *boost::get<EK::Point_2>(&*result);
  const bool end = p == s.source() || p == s.target() || p == t.source() || p == t.target();
  return end ? Contact::touching : Contact::crossing;
}

// Scales that keep grid coordinates exact (powers of two) from tiny to huge.
const double kScales[] = {1.0, 0x1p-40, 0x1p40, 0x1p-500, 0x1p500, 0x1p-1000, 0x1p900, 3.0};

std::vector<Vec2> grid_points(std::mt19937_64& rng, std::size_t n, int range, double scale, Vec2 shift = {0, 0}) {
  std::uniform_int_distribution<int> coord(-range, range);
  std::vector<Vec2> p(n);
  for (Vec2& q : p) q = {coord(rng) * scale + shift[0], coord(rng) * scale + shift[1]};
  return p;
}

// ---- Predicates.

TEST(Kernel, OrientationByHand) {
  EXPECT_EQ(orientation({0, 0}, {1, 0}, {0, 1}), 1);
  EXPECT_EQ(orientation({0, 0}, {0, 1}, {1, 0}), -1);
  EXPECT_EQ(orientation({0, 0}, {1, 1}, {2, 2}), 0);
  EXPECT_EQ(orientation({0, 0}, {1, 1}, {-3, -3}), 0);    // collinear, behind
  EXPECT_EQ(orientation({1, 1}, {1, 1}, {2, 5}), 0);      // a == b
  EXPECT_EQ(orientation({1, 1}, {2, 5}, {1, 1}), 0);      // c == a
  EXPECT_EQ(orientation({0, 0}, {0, 3}, {0, -7}), 0);     // on an axis: decided without rationals
  EXPECT_EQ(orientation({0.1, 0.1}, {0.2, 0.2}, {0.3, 0.3}), oracle_orientation({0.1, 0.1}, {0.2, 0.2}, {0.3, 0.3}));
}

// The classic failure of a plain double evaluation: points one ulp apart near a line, where
// the rounded determinant takes every sign at random. Kernel and oracle must agree on each.
TEST(Kernel, OrientationNearALineMatchesTheOracleUlpByUlp) {
  const Vec2 b{12, 12}, c{24, 24};
  int zeros = 0, wrong_double = 0;
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < 64; ++j) {
      const Vec2 a{std::nextafter(0.5, 1.0) + i * 0x1p-53, 0.5 + j * 0x1p-53};
      const int expected = oracle_orientation(a, b, c);
      ASSERT_EQ(orientation(a, b, c), expected) << i << " " << j;
      ASSERT_EQ(cross_sign(a, b, a, c), expected);
      zeros += expected == 0;
      const double naive = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
      wrong_double += (naive > 0) - (naive < 0) != expected;
    }
  }
  EXPECT_GT(zeros, 0);         // exactly collinear ones are among them
  EXPECT_GT(wrong_double, 0);  // and the naive evaluation gets some wrong: the filter is needed
}

TEST(Kernel, OrientationAtExtremeMagnitudes) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  // Subnormal coordinates: products underflow to zero or to subnormals.
  EXPECT_EQ(orientation({0, 0}, {tiny, 0}, {0, tiny}), 1);
  EXPECT_EQ(orientation({0, 0}, {3 * tiny, tiny}, {6 * tiny, 2 * tiny}), 0);
  EXPECT_EQ(orientation({0, 0}, {3 * tiny, tiny}, {6 * tiny, 3 * tiny}), 1);
  EXPECT_EQ(orientation({1e-160, 1e-160}, {2e-160, 2e-160}, {3e-160, 3.0000000001e-160}), 1);
  // Huge: products overflow to infinity, the exact fallback decides.
  EXPECT_EQ(orientation({-1e300, -1e300}, {1e300, 1e300}, {1e300, 1e300 * (1 - 1e-15)}), -1);
  EXPECT_EQ(orientation({-1e300, -1e300}, {1e300, 1e300}, {5e299, 5e299}), 0);
  EXPECT_EQ(orientation({-1.7e308, 0}, {1.7e308, 0}, {0, 1e-300}), 1);
  for (const Vec2& c : {Vec2{1e300, -1e300}, Vec2{-1e-300, 1e-300}, Vec2{1.7e308, 1.7e308}}) {
    EXPECT_EQ(orientation({-1e300, 1e300}, {1e-300, 2e-300}, c), oracle_orientation({-1e300, 1e300}, {1e-300, 2e-300}, c));
  }
}

// Random doubles of every magnitude and random grid points (mostly degenerate) at every scale.
TEST(Kernel, CrossSignAndOrientationMatchTheOracle) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> exponent(-1020, 1020);
  for (int trial = 0; trial < 20000; ++trial) {
    std::array<Vec2, 4> p;
    if (trial % 2 == 0) {
      const int e = exponent(rng) / (1 + trial % 7);
      for (Vec2& q : p) q = {std::ldexp(unit(rng), e), std::ldexp(unit(rng), e)};
    } else {
      const auto g = grid_points(rng, 4, 3, kScales[trial / 2 % 8]);
      std::copy(g.begin(), g.end(), p.begin());
    }
    ASSERT_EQ(cross_sign(p[0], p[1], p[2], p[3]), oracle_cross(p[0], p[1], p[2], p[3])) << trial;
    ASSERT_EQ(orientation(p[0], p[1], p[2]), oracle_orientation(p[0], p[1], p[2])) << trial;
  }
}

// Where the filter fails and the differences are exact (nearby points of a part on the plate):
// the fallback's sum of the products' exact expansions, also where the rounded products are
// equal but the exact ones are not (only the expansions' low parts decide), beside products so
// small that their errors would underflow (then Mpzf decides), and differences that round.
TEST(Kernel, CrossSignOfNearbyPointsMatchesTheOracle) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> centre(60, 140), step(-0.3, 0.3), t(-1, 2);
  std::uniform_int_distribution<int> ulps(-4, 4);
  auto ulp = [](double v) { return std::nextafter(std::fabs(v), INFINITY) - std::fabs(v); };
  int equal_products_unequal_exactly = 0, zeros = 0;
  for (int trial = 0; trial < 40000; ++trial) {
    Vec2 a{centre(rng), centre(rng)}, b{a[0] + step(rng), a[1] + step(rng)};
    double s = t(rng);
    if (trial % 2) {  // multiples of 2^-30 and a dyadic parameter: exactly parallel before the ulps
      for (Vec2* p : {&a, &b}) *p = {std::ldexp(std::round(std::ldexp((*p)[0], 30)), -30), std::ldexp(std::round(std::ldexp((*p)[1], 30)), -30)};
      s = std::ldexp(std::round(std::ldexp(s, 4)), -4);
    }
    Vec2 c{a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])};
    c = {c[0] + ulps(rng) * ulp(c[0]), c[1] + ulps(rng) * ulp(c[1])};  // on or a few ulps off
    Vec2 d{c[0] + s * (b[0] - a[0]), c[1] + s * (b[1] - a[1])};  // c -> d parallel to a -> b, rounded
    if (trial % 3 == 0) d = {d[0] + ulps(rng) * ulp(d[0]), d[1]};
    const int want_orientation = oracle_cross(a, b, a, c), want_cross = oracle_cross(a, b, c, d);
    ASSERT_EQ(orientation(a, b, c), want_orientation) << trial;
    ASSERT_EQ(cross_sign(a, b, c, d), want_cross) << trial;
    zeros += want_cross == 0;
    const double p = (b[0] - a[0]) * (d[1] - c[1]), q = (b[1] - a[1]) * (d[0] - c[0]);
    equal_products_unequal_exactly += p == q && want_cross != 0;
  }
  EXPECT_GT(zeros, 1000);
  EXPECT_GT(equal_products_unequal_exactly, 10);
  // Tiny: products near and below 2^-960, where the product's error would be a subnormal or less.
  for (const double scale : {0x1p-470, 0x1p-480, 0x1p-490, 0x1p-530}) {
    for (int trial = 0; trial < 2000; ++trial) {
      const Vec2 a{centre(rng) * scale, centre(rng) * scale}, b{a[0] + step(rng) * scale, a[1] + step(rng) * scale};
      const double s = t(rng);
      const Vec2 c{a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])};
      ASSERT_EQ(orientation(a, b, c), oracle_cross(a, b, a, c)) << scale << " " << trial;
    }
  }
  // Differences that round (points on both sides of the origin, of unlike magnitudes).
  std::uniform_real_distribution<double> wide(-1, 1);
  for (int trial = 0; trial < 20000; ++trial) {
    const Vec2 a{wide(rng) * 1e-3, wide(rng) * 1e3}, b{wide(rng) * 1e3, wide(rng) * 1e-3};
    const double s = t(rng);
    const Vec2 c{a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])};
    ASSERT_EQ(orientation(a, b, c), oracle_cross(a, b, a, c)) << trial;
  }
}

// closer_than skips hypot only where hypot's answer is known: the same answer as hypot's for
// pairs of every distance around the threshold, along the axes (where hypot is the larger
// difference itself) and at points of every magnitude.
TEST(Kernel, CloserThanAnswersAsHypotDoes) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(-1, 1), factor(0, 3);
  std::uniform_int_distribution<int> exponent(-30, 30);
  int closer = 0, farther = 0;
  for (int trial = 0; trial < 100000; ++trial) {
    const double distance = std::ldexp(1.0, exponent(rng) / 3) * 1e-6;
    const Vec2 p{std::ldexp(unit(rng), exponent(rng)), std::ldexp(unit(rng), exponent(rng))};
    const double r = factor(rng) * distance, angle = trial % 4 == 0 ? 0.0 : 6.283185307179586 * unit(rng);
    const Vec2 q{p[0] + r * std::cos(angle), p[1] + r * std::sin(angle)};
    const bool want = std::hypot(q[0] - p[0], q[1] - p[1]) < distance;
    ASSERT_EQ(closer_than(p, q, distance), want) << trial;
    (want ? closer : farther) += 1;
  }
  EXPECT_GT(closer, 20000);
  EXPECT_GT(farther, 20000);
}

// Points constructed on a line: rounded onto it (within an ulp, rarely exactly on it), and
// dyadic ones exactly on it.
TEST(Kernel, OrientationOfRoundedPointsOnLines) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> coord(-100, 100), t(-2, 3);
  std::uniform_int_distribution<int> dyadic(-(1 << 20), 1 << 20);
  const double exact_t[] = {-1, 0.5, 2, 0.25, -3};
  int collinear = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Vec2 a{coord(rng), coord(rng)}, b{coord(rng), coord(rng)};
    double s = t(rng);
    if (trial % 2) {  // multiples of 2^-20 and a dyadic parameter: c is exactly on the line
      a = {dyadic(rng) * 0x1p-20, dyadic(rng) * 0x1p-20};
      b = {dyadic(rng) * 0x1p-20, dyadic(rng) * 0x1p-20};
      s = exact_t[trial / 2 % 5];
    }
    const Vec2 c{a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])};
    const int expected = oracle_orientation(a, b, c);
    ASSERT_EQ(orientation(a, b, c), expected) << trial;
    ASSERT_EQ(orientation(c, a, b), expected) << trial;  // cyclic
    ASSERT_EQ(orientation(b, a, c), -expected) << trial;  // swapped
    collinear += expected == 0;
  }
  EXPECT_GT(collinear, 5000);
}

TEST(Kernel, SegmentContactByHand) {
  EXPECT_EQ(segment_contact({0, 0}, {2, 2}, {0, 2}, {2, 0}), Contact::crossing);
  EXPECT_EQ(segment_contact({0, 0}, {2, 0}, {1, 0}, {1, 5}), Contact::touching);   // T
  EXPECT_EQ(segment_contact({0, 0}, {2, 0}, {2, 0}, {3, 5}), Contact::touching);   // shared vertex
  EXPECT_EQ(segment_contact({0, 0}, {2, 0}, {2, 0}, {3, 0}), Contact::touching);   // collinear, end to end
  EXPECT_EQ(segment_contact({0, 0}, {2, 0}, {1, 0}, {3, 0}), Contact::overlapping);
  EXPECT_EQ(segment_contact({0, 0}, {2, 0}, {2, 0}, {0, 0}), Contact::overlapping);  // the same, reversed
  EXPECT_EQ(segment_contact({0, 0}, {4, 0}, {1, 0}, {2, 0}), Contact::overlapping);  // one inside the other
  EXPECT_EQ(segment_contact({0, 0}, {2, 0}, {3, 0}, {4, 0}), Contact::none);         // collinear, apart
  EXPECT_EQ(segment_contact({0, 0}, {2, 0}, {0, 1}, {2, 1}), Contact::none);         // parallel
  EXPECT_EQ(segment_contact({0, 0}, {2, 0}, {3, -1}, {3, 1}), Contact::none);
  EXPECT_EQ(segment_contact({1, 0}, {1, 0}, {0, 0}, {2, 0}), Contact::touching);     // a point on a segment
  EXPECT_EQ(segment_contact({1, 1}, {1, 1}, {0, 0}, {2, 0}), Contact::none);
  EXPECT_EQ(segment_contact({1, 1}, {1, 1}, {1, 1}, {1, 1}), Contact::touching);     // two equal points
  EXPECT_TRUE(segments_meet({0, 0}, {2, 0}, {1, 0}, {1, 5}));
  EXPECT_FALSE(segments_meet({0, 0}, {2, 0}, {1, 1e-300}, {1, 5}));
  EXPECT_TRUE(folds_back({0, 0}, {2, 0}, {1, 0}));
  EXPECT_TRUE(folds_back({0, 0}, {2, 0}, {-1, 0}));
  EXPECT_FALSE(folds_back({0, 0}, {2, 0}, {3, 0}));
  EXPECT_FALSE(folds_back({0, 0}, {2, 0}, {3, 1}));
}

// Grid segments: every kind of degeneracy, at every scale; and random doubles near each other.
TEST(Kernel, SegmentContactMatchesTheOracle) {
  std::mt19937_64 rng(16);
  std::array<int, 4> seen{};
  for (int trial = 0; trial < 40000; ++trial) {
    const double scale = kScales[trial % 8];
    const auto p = grid_points(rng, 4, trial % 3 == 0 ? 2 : 4, scale, trial % 5 == 0 ? Vec2{1, -1} : Vec2{0, 0});
    const Contact expected = oracle_contact(p[0], p[1], p[2], p[3]);
    ASSERT_EQ(segment_contact(p[0], p[1], p[2], p[3]), expected) << trial;
    ASSERT_EQ(segment_contact(p[2], p[3], p[0], p[1]), expected) << trial;
    ASSERT_EQ(segments_meet(p[0], p[1], p[2], p[3]), expected != Contact::none) << trial;
    ++seen[static_cast<int>(expected)];
  }
  for (int k = 0; k < 4; ++k) EXPECT_GT(seen[k], 100) << k;
  std::uniform_real_distribution<double> coord(0, 1);
  for (int trial = 0; trial < 10000; ++trial) {
    const Vec2 a{coord(rng), coord(rng)}, b{coord(rng), coord(rng)};
    const double s = coord(rng);
    const Vec2 m{a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])};  // near or on a-b
    const Vec2 c = m, d{coord(rng), coord(rng)};
    ASSERT_EQ(segment_contact(a, b, c, d), oracle_contact(a, b, c, d)) << trial;
  }
}

// ---- Winding numbers, location, area.

double angle_winding(const std::vector<Vec2>& ring, const Vec2& p) {
  double total = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2 &a = ring[i], &b = ring[(i + 1) % ring.size()];
    total += std::atan2((a[0] - p[0]) * (b[1] - p[1]) - (a[1] - p[1]) * (b[0] - p[0]),
                        (a[0] - p[0]) * (b[0] - p[0]) + (a[1] - p[1]) * (b[1] - p[1]));
  }
  return total / (2 * 3.14159265358979323846);
}

bool oracle_on_ring(const std::vector<Vec2>& ring, const Vec2& p) {
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2 &a = ring[i], &b = ring[(i + 1) % ring.size()];
    if (a == b ? a == p : EK::Segment_2(ek(a), ek(b)).has_on(ek(p))) return true;
  }
  return false;
}

// Self-crossing grid rings (any winding): the winding number off the ring is the angle sum's.
TEST(Kernel, WindingNumbersOfSelfCrossingRingsMatchTheAngleSum) {
  std::mt19937_64 rng(17);
  int nonzero = 0, high = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double scale = kScales[trial % 5];  // the angle sum needs no overflow: up to 2^500
    const auto ring = grid_points(rng, 3 + trial % 9, 6, scale);
    for (const Vec2& p : grid_points(rng, 50, 7, scale)) {
      if (oracle_on_ring(ring, p)) {
        ASSERT_EQ(locate(ring, p), Location::on_boundary);
        continue;
      }
      const long expected = std::lround(angle_winding(ring, p));
      ASSERT_EQ(winding_number(ring, p), expected) << trial;
      ASSERT_EQ(locate(ring, p), expected != 0 ? Location::inside : Location::outside);
      nonzero += expected != 0;
      high += std::abs(expected) > 1;
    }
  }
  EXPECT_GT(nonzero, 1000);
  EXPECT_GT(high, 10);
}

// A star-shaped simple polygon about the origin with grid vertices.
std::vector<Vec2> star(std::mt19937_64& rng, std::size_t n, double scale) {
  std::vector<Vec2> p;
  std::uniform_int_distribution<int> radius(2, 9);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979323846 * static_cast<double>(i) / static_cast<double>(n);
    const int r = radius(rng);
    p.push_back({std::round(r * std::cos(a)) * scale, std::round(r * std::sin(a)) * scale});
  }
  p.erase(std::unique(p.begin(), p.end()), p.end());
  while (p.size() > 1 && p.back() == p.front()) p.pop_back();
  return p;
}

// Simple polygons: location against CGAL's bounded_side_2 (exact kernel), area against
// Boost.Geometry and the exact rational sum.
TEST(Kernel, LocationAndAreaOfSimplePolygonsMatchTheOracles) {
  std::mt19937_64 rng(18);
  std::array<int, 3> seen{};
  int tested = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const double scale = kScales[trial % 8];
    const auto ring = star(rng, 5 + trial % 12, scale);
    std::vector<EK::Point_2> poly;
    for (const Vec2& v : ring) poly.push_back(ek(v));
    if (ring.size() < 3 || !CGAL::is_simple_2(poly.begin(), poly.end(), EK())) continue;
    ++tested;
    for (const Vec2& p : grid_points(rng, 60, 10, scale)) {
      const auto side = CGAL::bounded_side_2(poly.begin(), poly.end(), ek(p), EK());
      const Location expected = side == CGAL::ON_BOUNDED_SIDE     ? Location::inside
                                : side == CGAL::ON_BOUNDARY         ? Location::on_boundary
                                                                    : Location::outside;
      ASSERT_EQ(locate(ring, p), expected) << trial;
      Region region{ring, {}};
      ASSERT_EQ(locate(region, p), expected) << trial;
      ++seen[static_cast<int>(expected)];
    }
    // Area: the grid's exact value (in units of scale^2) against Boost.Geometry and the kernel.
    Q twice = 0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2 &a = ring[i], &b = ring[(i + 1) % ring.size()];
      twice += Q(a[0] / scale) * Q(b[1] / scale) - Q(b[0] / scale) * Q(a[1] / scale);
    }
    const double exact = CGAL::to_double(twice) / 2;
    if (scale >= 0x1p-500 && scale <= 0x1p500) {  // the area itself must be a normal double
      EXPECT_DOUBLE_EQ(signed_area(ring) / (scale * scale), exact) << trial;
      BOpenPolygon b;
      for (const Vec2& v : ring) bg::append(b.outer(), BPoint(v[0], v[1]));
      EXPECT_DOUBLE_EQ(bg::area(b) / (scale * scale), exact) << trial;
    }
  }
  EXPECT_GT(tested, 200);
  for (int k = 0; k < 3; ++k) EXPECT_GT(seen[k], 500) << k;
}

TEST(Kernel, SignedAreaFarFromTheOrigin) {
  // A unit square a kilometre out, and its reversal: the sum about the first point keeps it exact.
  std::vector<Vec2> sq{{1e6, 1e6}, {1e6 + 1, 1e6}, {1e6 + 1, 1e6 + 1}, {1e6, 1e6 + 1}};
  EXPECT_EQ(signed_area(sq), 1.0);
  std::reverse(sq.begin(), sq.end());
  EXPECT_EQ(signed_area(sq), -1.0);
  EXPECT_EQ(signed_area(std::vector<Vec2>{{0, 0}, {1, 1}}), 0.0);
  EXPECT_EQ(signed_area(std::vector<Vec2>{{0, 0}, {1, 1}, {2, 2}}), 0.0);
}

// A region with a hole and an island in the hole (two regions): location of every grid point.
TEST(Kernel, LocationInRegionsWithHoles) {
  const Region frame{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{{2, 2}, {2, 8}, {8, 8}, {8, 2}}}};
  const Region island{{{4, 4}, {6, 4}, {6, 6}, {4, 6}}, {}};
  const Regions both{frame, island};
  for (int x = -1; x <= 11; ++x) {
    for (int y = -1; y <= 11; ++y) {
      const Vec2 p{double(x), double(y)};
      auto in_square = [&](double lo, double hi, bool closed) {
        return closed ? (lo <= x && x <= hi && lo <= y && y <= hi) : (lo < x && x < hi && lo < y && y < hi);
      };
      const bool boundary = (in_square(0, 10, true) && !in_square(0, 10, false)) ||
                            (in_square(2, 8, true) && !in_square(2, 8, false)) ||
                            (in_square(4, 6, true) && !in_square(4, 6, false));
      const bool inside = (in_square(0, 10, false) && !in_square(2, 8, true)) || in_square(4, 6, false);
      const Location expected = boundary ? Location::on_boundary : inside ? Location::inside : Location::outside;
      EXPECT_EQ(locate(both, p), expected) << x << " " << y;
    }
  }
}

// ---- Nesting.

TEST(Kernel, NestingPutsEachHoleInTheSmallestOuterAroundIt) {
  const std::vector<Vec2> big{{0, 0}, {20, 0}, {20, 20}, {0, 20}}, small{{2, 2}, {10, 2}, {10, 10}, {2, 10}},
      hole_in_small{{4, 4}, {4, 6}, {6, 6}, {6, 4}}, hole_in_big{{12, 12}, {12, 14}, {14, 14}, {14, 12}},
      hole_outside{{30, 30}, {30, 31}, {31, 31}, {31, 30}},
      // touches the big square's corner from inside: its first vertex is on the outer
      touching{{0, 0}, {1, 3}, {3, 1}},
      // all vertices on the small square's sides: decided at an edge's exact midpoint
      diamond{{6, 2}, {2, 6}, {6, 10}, {10, 6}};
  const auto nests = nest({&big, &small, &hole_in_small, &hole_in_big, &hole_outside, &touching, &diamond});
  ASSERT_EQ(nests.size(), 2u);
  EXPECT_EQ(nests[0].outer, 1u);  // the smaller first
  EXPECT_EQ(nests[0].holes, (std::vector<std::size_t>{2, 6}));
  EXPECT_EQ(nests[1].outer, 0u);
  EXPECT_EQ(nests[1].holes, (std::vector<std::size_t>{3, 5}));
}

// A clockwise ring outside an outer, in a pocket of it, touching it at its first vertex, is no
// hole of it: the half-open winding rule alone counts that vertex as inside (and the nesting
// of slice and hatch before the kernel took it for a hole).
TEST(Kernel, NestingIgnoresARingTouchingAnOuterFromOutside) {
  // A U opening downwards; the triangle hangs from the pocket's top edge.
  const std::vector<Vec2> u{{0, 0}, {1, 0}, {1, 3}, {3, 3}, {3, 0}, {4, 0}, {4, 4}, {0, 4}},
      hanging{{2, 3}, {2.5, 1}, {1.5, 1}}, inside{{3.5, 1}, {3.5, 2}, {3.8, 2}};
  EXPECT_EQ(winding_number(u, {2, 3}), 1);  // on the boundary: the rule's count
  EXPECT_EQ(locate(u, {2, 3}), Location::on_boundary);
  const auto nests = nest({&u, &hanging, &inside});
  ASSERT_EQ(nests.size(), 1u);
  EXPECT_EQ(nests[0].holes, (std::vector<std::size_t>{2}));
}

// ---- Regions.

Region rect(double x0, double y0, double x1, double y1) { return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}}; }

double area_of(const Regions& regions) {
  double a = 0;
  for (const Region& r : regions) {
    a += signed_area(r.outer);
    for (const auto& h : r.holes) a += signed_area(h);
  }
  return a;
}

std::string problem_of(const Regions& regions) {
  std::vector<Ring> rings;
  for (const Region& r : regions) {
    rings.push_back({r.outer, std::vector<std::uint32_t>(r.outer.size(), 0)});
    for (const auto& h : r.holes) rings.push_back({h, std::vector<std::uint32_t>(h.size(), 0)});
  }
  return boundary_problem(rings);
}

BMulti boost_of(const Regions& regions) {
  BMulti m;
  for (const Region& r : regions) {
    BPolygon p;
    for (const Vec2& v : r.outer) bg::append(p.outer(), BPoint(v[0], v[1]));
    for (const auto& h : r.holes) {
      p.inners().emplace_back();
      for (const Vec2& v : h) bg::append(p.inners().back(), BPoint(v[0], v[1]));
    }
    bg::correct(p);
    m.push_back(p);
  }
  return m;
}

// Random grid rectangles (shared edges, touching corners, nested ones): Union, Intersect and
// Difference against Boost.Geometry's, by area (integer-grid areas are exact in double).
TEST(Regions, BooleanOperationsMatchBoostGeometry) {
  std::mt19937_64 rng(19);
  std::uniform_int_distribution<int> coord(0, 8);
  auto random_set = [&](int n) {
    Regions set;
    for (int k = 0; k < n; ++k) {
      int x0 = coord(rng), x1 = coord(rng), y0 = coord(rng), y1 = coord(rng);
      if (x0 == x1 || y0 == y1) continue;
      if (x0 > x1) std::swap(x0, x1);
      if (y0 > y1) std::swap(y0, y1);
      set = unite(set, {rect(x0, y0, x1, y1)});
    }
    return set;
  };
  for (int trial = 0; trial < 150; ++trial) {
    const Regions a = random_set(1 + trial % 4), b = random_set(1 + trial % 3);
    const BMulti ba = boost_of(a), bb = boost_of(b);
    BMulti u, i, d;
    bg::union_(ba, bb, u);
    bg::intersection(ba, bb, i);
    bg::difference(ba, bb, d);
    const Regions ru = unite(a, b), ri = intersect(a, b), rd = subtract(a, b);
    EXPECT_EQ(area_of(ru), bg::area(u)) << trial;
    EXPECT_EQ(area_of(ri), bg::area(i)) << trial;
    EXPECT_EQ(area_of(rd), bg::area(d)) << trial;
    for (const Regions* r : {&ru, &ri, &rd}) EXPECT_EQ(problem_of(*r), "") << trial;
    EXPECT_EQ(intersect(std::vector<const Regions*>{&a, &b, &a}).size(), ri.size());
  }
}

TEST(Regions, IdenticalAndEmptySetsAreShortCuts) {
  const Regions a{rect(0, 0, 2, 2)}, none;
  EXPECT_TRUE(subtract(a, a).empty());
  EXPECT_EQ(area_of(unite(a, a)), 4.0);
  EXPECT_EQ(area_of(intersect(a, a)), 4.0);
  EXPECT_TRUE(intersect(a, none).empty());
  EXPECT_TRUE(intersect(std::vector<const Regions*>{}).empty());
  EXPECT_EQ(area_of(subtract(a, none)), 4.0);
  EXPECT_EQ(area_of(unite(none, a)), 4.0);
}

// ---- Constant offsets (walls, skins, skirts).

TEST(Offset, InsetOfASquareWithAHole) {
  Region r = rect(0, 0, 10, 10);
  r.holes.push_back({{4, 4}, {4, 6}, {6, 6}, {6, 4}});  // clockwise
  const auto inset = offset({r}, -0.5);
  ASSERT_EQ(inset.size(), 1u);
  ASSERT_EQ(inset[0].holes.size(), 1u);
  // 9 x 9 outer (its convex corners shortcut), 3 x 3 hole whose corners, sharp towards the solid,
  // are bevelled at b = 1.1: four cut triangles of legs 0.5 (1 - sqrt 0.21) give back area.
  const double leg = 0.5 * (1 - std::sqrt(0.21));
  EXPECT_NEAR(area_of(inset), 81.0 - (9.0 - 4 * 0.5 * leg * leg), 1e-9);
  EXPECT_EQ(problem_of(inset), "");
  // Insetting further than the ring is wide makes it vanish, cleanly.
  EXPECT_TRUE(offset({rect(0, 0, 1, 1)}, -0.6).empty());
}

// Two squares 0.1 mm apart offset outward by 0.2 overlap: the resolution unites them.
TEST(Offset, OverlapsAreResolved) {
  Region a = rect(0, 0, 5, 5), b = rect(5.1, 0, 10.1, 5);
  const auto grown = offset({a, b}, 0.2, /*bevel_ratio=*/2);  // keep the miters: areas by hand
  ASSERT_EQ(grown.size(), 1u);
  EXPECT_NEAR(area_of(grown), 5.4 * 10.5, 1e-9);
  EXPECT_EQ(problem_of(grown), "");
}

// An inset whose corners swallow short edges: the L's inner corner is a staircase of 0.1 mm
// steps, a 1 mm inset passes over all of them (joined through the corners, and the loops that
// makes cut away exactly). The result is a valid boundary inside the L, every point at least
// the inset from the L's boundary; its area lies between the L's erosion by a 2 mm square
// (28 + the 0.1 mm cell the staircase adds at the inner corner: mitres everywhere) and that plus
// what a round erosion adds at the staircase's three reflex corners (the bevels lie between).
TEST(Offset, InwardCornersSwallowingShortEdgesAreCutExactly) {
  const Region l{{{0, 0}, {10, 0}, {10, 4}, {4.2, 4}, {4.2, 4.1}, {4.1, 4.1}, {4.1, 4.2}, {4, 4.2}, {4, 10}, {0, 10}}, {}};
  const auto inset = offset({l}, -1);
  ASSERT_EQ(inset.size(), 1u);
  EXPECT_EQ(problem_of(inset), "");
  auto distance_to_l = [&l](const Vec2& p) {
    double best = INFINITY;
    for (std::size_t i = 0; i < l.outer.size(); ++i) {
      const Vec2 &a = l.outer[i], &b = l.outer[(i + 1) % l.outer.size()];
      const double dx = b[0] - a[0], dy = b[1] - a[1];
      const double t = std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
      best = std::min(best, std::hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1]));
    }
    return best;
  };
  for (const Vec2& p : inset[0].outer) {
    EXPECT_EQ(locate(l, p), Location::inside);
    EXPECT_GE(distance_to_l(p), 1 - 1e-9);
  }
  EXPECT_GE(area_of(inset), 28.01 - 1e-9);
  EXPECT_LE(area_of(inset), 28.01 + 3 * (1 - 3.14159265358979323846 / 4));
}

// Insets of a 96-gon whose sides carry an extra vertex at 37 %: turns there are straight up to
// rounding. Eq. 3 with cancellation threw such corners along the outline and the next inset
// bulged out of the part (spikes to 3.41 mm on a 3.3 mm polygon).
TEST(Offset, InsetsOfAPolygonWithStraightExtraVerticesStayInside) {
  constexpr double kPi = 3.14159265358979323846;
  const double R = 3.3;
  const int N = 96;
  Region polygon;
  for (int i = 0; i < N; ++i) {
    const double a0 = 2 * kPi * i / N, a1 = 2 * kPi * (i + 1) / N;
    const Vec2 p{R * std::cos(a0), R * std::sin(a0)}, q{R * std::cos(a1), R * std::sin(a1)};
    polygon.outer.push_back(p);
    polygon.outer.push_back({p[0] + 0.37 * (q[0] - p[0]), p[1] + 0.37 * (q[1] - p[1])});
  }
  const double apothem = R * std::cos(kPi / N);
  const Regions wall0 = offset({polygon}, -0.175);
  const Regions wall1 = offset(wall0, -0.35);
  for (const auto& [regions, depth] : {std::pair{&wall0, 0.175}, std::pair{&wall1, 0.525}}) {
    ASSERT_EQ(regions->size(), 1u) << depth;
    for (const Vec2& p : (*regions)[0].outer) {
      const double r = std::hypot(p[0], p[1]);
      EXPECT_GE(r, apothem - depth - 1e-9) << depth;
      EXPECT_LE(r, (apothem - depth) / std::cos(kPi / N) + 1e-9) << depth;
    }
    EXPECT_TRUE(subtract(*regions, {polygon}).empty()) << "an inset reaches outside the polygon";
  }
}

}  // namespace
}  // namespace hatch3d::polygon
