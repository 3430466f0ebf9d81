// SPDX-License-Identifier: GPL-3.0-or-later
// The toolpath stage's geometry: line clipping (counts and lengths worked by hand; area by an
// independent shoelace sum within a proven Riemann bound), exact boundary crossing (hand cases
// and near-degenerate points whose answer is known exactly), zig-zag joining (joins checked by
// sampling against the shapes' own inequalities) and travel ordering (nearest neighbour,
// rotation and reversal with per-segment values, retraction and combing).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "toolpath/internal/geometry_boundary_index.h"
#include "toolpath/internal/order.h"
#include "toolpath/toolpath.h"

namespace hatch3d::toolpath {
namespace {

using hatch::Region;
using Segment = std::array<Vec2, 2>;
constexpr double kPi = 3.14159265358979323846;

std::vector<Vec2> rectangle(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }
std::vector<Vec2> reversed(std::vector<Vec2> ring) {
  std::reverse(ring.begin(), ring.end());
  return ring;
}
Region square_region(double x0, double y0, double side) { return {rectangle(x0, y0, x0 + side, y0 + side), {}}; }

double length(const Vec2& a, const Vec2& b) { return std::hypot(b[0] - a[0], b[1] - a[1]); }
double total_length(const std::vector<Segment>& segments) {
  double sum = 0;
  for (const auto& s : segments) sum += length(s[0], s[1]);
  return sum;
}

// Independent of the library: long-double even-odd ray cast over every ring, and the distance
// to the nearest edge, so a point on the boundary up to `tol` counts as inside.
double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const long double dx = b[0] - a[0], dy = b[1] - a[1];
  long double t = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy);
  t = std::clamp(t, 0.0L, 1.0L);
  return static_cast<double>(std::hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1]));
}
bool inside_closed(const std::vector<Region>& regions, const Vec2& p, double tol = 1e-9) {
  bool inside = false;
  for (const Region& r : regions) {
    std::vector<const std::vector<Vec2>*> rings = {&r.outer};
    for (const auto& h : r.holes) rings.push_back(&h);
    for (const auto* ring : rings) {
      for (std::size_t i = 0; i < ring->size(); ++i) {
        const Vec2& a = (*ring)[i];
        const Vec2& b = (*ring)[(i + 1) % ring->size()];
        if (distance_to_segment(p, a, b) <= tol) return true;
        if ((a[1] > p[1]) != (b[1] > p[1])) {
          const long double x = a[0] + static_cast<long double>(p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
          if (x > p[0]) inside = !inside;
        }
      }
    }
  }
  return inside;
}

// Every point of a-b (sampled) inside the closed regions.
bool segment_inside(const std::vector<Region>& regions, const Vec2& a, const Vec2& b, int samples = 400) {
  for (int i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / samples;
    if (!inside_closed(regions, {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])})) return false;
  }
  return true;
}

double shoelace(const std::vector<Vec2>& ring) {
  double sum = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    sum += a[0] * b[1] - a[1] * b[0];
  }
  return 0.5 * sum;
}
double perimeter(const std::vector<Vec2>& ring) {
  double sum = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) sum += length(ring[i], ring[(i + 1) % ring.size()]);
  return sum;
}

// A noisy star around the origin: radius r(theta) > 0 at increasing angles, so it is simple.
std::vector<Vec2> noisy_star(std::mt19937& rng, std::size_t n, double radius, double wave, double noise) {
  std::uniform_real_distribution<double> jitter(-noise, noise), phase(0, 2 * kPi);
  const double p = phase(rng);
  std::vector<Vec2> ring;
  for (std::size_t i = 0; i < n; ++i) {
    const double theta = 2 * kPi * static_cast<double>(i) / static_cast<double>(n);
    const double r = radius * (1 + wave * std::sin(5 * theta + p)) + jitter(rng);
    ring.push_back({r * std::cos(theta), r * std::sin(theta)});
  }
  return ring;
}

// covers_apart against the region arithmetic: it says yes exactly when the difference is empty
// and no two boundary edges meet (checked pair by pair with the kernel). Alike noisy outlines
// shifted and scaled (as neighbouring layers and the inner area are), holes in either set
// (one inside the inner area breaks the cover without any edge meeting), and a shared vertex.
polygon::Regions resolved(const std::vector<std::vector<Vec2>>& rings) {
  std::vector<polygon::Ring> in;
  for (const auto& r : rings) in.push_back({r, std::vector<std::uint32_t>(r.size(), 0)});
  return polygon::to_regions(polygon::resolve_positive_winding(in));
}

bool boundaries_meet(const polygon::Regions& a, const polygon::Regions& b) {
  std::vector<const std::vector<Vec2>*> ra, rb;
  for (const auto& r : a) {
    ra.push_back(&r.outer);
    for (const auto& h : r.holes) ra.push_back(&h);
  }
  for (const auto& r : b) {
    rb.push_back(&r.outer);
    for (const auto& h : r.holes) rb.push_back(&h);
  }
  for (const auto* p : ra)
    for (const auto* q : rb)
      for (std::size_t i = 0; i < p->size(); ++i)
        for (std::size_t j = 0; j < q->size(); ++j)
          if (polygon::segments_meet((*p)[i], (*p)[(i + 1) % p->size()], (*q)[j], (*q)[(j + 1) % q->size()])) return true;
  return false;
}

TEST(CoversApart, SaysYesExactlyWhenTheDifferenceIsEmptyAndTheBoundariesApart) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> scale(0.75, 1.08), shift(-0.6, 0.6), unit(0, 1);
  int yes = 0, no = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::vector<Vec2>> outer_rings = {noisy_star(rng, 300, 10, 0.2, 0.3)};
    const double f = scale(rng), dx = shift(rng), dy = shift(rng);
    std::vector<Vec2> inner_ring;
    // Half the time the same outline shrunk (mostly covered), else another one (mostly not).
    const std::vector<Vec2> shape = trial % 2 ? outer_rings.front() : noisy_star(rng, 200, 10, 0.2, 0.3);
    for (const Vec2& p : shape) inner_ring.push_back({f * p[0] + dx, f * p[1] + dy});
    std::vector<std::vector<Vec2>> inner_rings = {inner_ring};
    const double kind = unit(rng);
    if (kind < 0.2) outer_rings.push_back(reversed(rectangle(-1, -1, 1, 1)));          // a hole inside inner
    else if (kind < 0.35) inner_rings.push_back(reversed(rectangle(-2, -2, 2, 2)));    // inner with a hole
    else if (kind < 0.45) outer_rings.push_back(reversed(rectangle(-30, -30, -20, -20)));  // a hole far away
    const polygon::Regions outer = resolved(outer_rings), inner = resolved(inner_rings);
    ASSERT_FALSE(outer.empty());
    ASSERT_FALSE(inner.empty());
    const bool want = polygon::subtract(inner, outer).empty() && !boundaries_meet(inner, outer);
    const geometry::BoundaryIndex index(outer);
    ASSERT_EQ(geometry::covers_apart(index, outer, inner), want) << "trial " << trial;
    (want ? yes : no) += 1;
  }
  EXPECT_GT(yes, 50);
  EXPECT_GT(no, 50);

  // Inside and touching at one vertex: the difference is empty, but the boundaries meet.
  const polygon::Regions big = resolved({rectangle(0, 0, 10, 10)}), touching = resolved({{{0, 0}, {5, 2}, {2, 5}}});
  EXPECT_TRUE(polygon::subtract(touching, big).empty());
  EXPECT_FALSE(geometry::covers_apart(geometry::BoundaryIndex(big), big, touching));
  const polygon::Regions apart = resolved({{{1, 1}, {5, 2}, {2, 5}}});
  EXPECT_TRUE(geometry::covers_apart(geometry::BoundaryIndex(big), big, apart));
  EXPECT_FALSE(geometry::covers_apart(geometry::BoundaryIndex(apart), apart, big));
  EXPECT_FALSE(geometry::covers_apart(geometry::BoundaryIndex({}), {}, apart));
}

// The skins test one inner area against every layer of the context with its runs made once:
// the runs (several per ring, rings of any length against kRun, holes included) give each
// outer the answer of the region arithmetic, whichever outers came before.
TEST(CoversApart, OneInnerAreasRunsServeEveryOuterSet) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> scale(0.8, 1.15), shift(-0.5, 0.5);
  const std::vector<Vec2> shape = noisy_star(rng, 203, 10, 0.2, 0.3);  // 203 edges: a short last run
  const polygon::Regions inner = resolved({shape, reversed(rectangle(-2, -2, 2, 3))});
  const geometry::InnerRuns runs = geometry::inner_runs(inner);
  std::size_t edges = 0;
  for (const auto& r : runs.runs) edges += r.last - r.first;
  EXPECT_EQ(edges, inner.front().outer.size() + inner.front().holes.front().size());
  int yes = 0, no = 0;
  for (int trial = 0; trial < 120; ++trial) {
    std::vector<Vec2> ring;
    const double f = scale(rng), dx = shift(rng), dy = shift(rng);
    for (const Vec2& p : shape) ring.push_back({f * p[0] + dx, f * p[1] + dy});
    const polygon::Regions outer = resolved({ring});
    const bool want = polygon::subtract(inner, outer).empty() && !boundaries_meet(inner, outer);
    ASSERT_EQ(geometry::covers_apart(geometry::BoundaryIndex(outer), outer, inner, runs), want) << "trial " << trial;
    (want ? yes : no) += 1;
  }
  EXPECT_GT(yes, 20);
  EXPECT_GT(no, 20);
}

// The U used by several tests: [0, 28] x [0, 20] without the notch [10, 19] x [5, 20].
Region u_shape() { return {{{0, 0}, {28, 0}, {28, 20}, {19, 20}, {19, 5}, {10, 5}, {10, 20}, {0, 20}}, {}}; }
bool in_notch_interior(const Vec2& p) { return p[0] > 10 + 1e-9 && p[0] < 19 - 1e-9 && p[1] > 5 + 1e-9; }

// ---------------------------------------------------------------------------------------------
// clip_lines

TEST(ClipLines, SquareAtZeroDegreesGivesTenFullPiecesForAnyPhase) {
  // Lines y = phase + k (mod 1); the half-open rule keeps y in [0, 10): exactly 10 lines for any
  // phase, the one at y = 0 (phase 0) along the bottom edge, none along the top.
  const std::vector<Region> square = {square_region(0, 0, 10)};
  for (const double phase : {0.0, 0.5, 0.3, 7.25, -0.75}) {
    const auto pieces = clip_lines(square, 0, 1, phase);
    ASSERT_EQ(pieces.size(), 10u) << "phase " << phase;
    const double first_y = phase - std::floor(phase);
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      EXPECT_EQ(pieces[k][0][0], 0.0);
      EXPECT_EQ(pieces[k][1][0], 10.0);
      EXPECT_NEAR(pieces[k][0][1], first_y + static_cast<double>(k), 1e-12);
      EXPECT_EQ(pieces[k][0][1], pieces[k][1][1]);
    }
  }
}

TEST(ClipLines, SquareAtFortyFiveDegreesCoversAreaOverSpacing) {
  // Total length ~ area / spacing = 200; the sum of chord lengths differs from the integral by at
  // most one spacing times the chord length's variation, i.e. by less than the longest chord (10 sqrt 2).
  const std::vector<Region> square = {square_region(0, 0, 10)};
  const auto pieces = clip_lines(square, 45, 0.5, 0.1);
  EXPECT_NEAR(total_length(pieces), 100 / 0.5, 10 * std::sqrt(2.0));
  const double c = std::sqrt(0.5);
  double previous_v = -1e9;
  for (const auto& s : pieces) {
    const double dx = s[1][0] - s[0][0], dy = s[1][1] - s[0][1];
    EXPECT_NEAR(dx, dy, 1e-9);  // along (cos 45, sin 45), forwards
    EXPECT_GT(dx, 0);
    const double v = c * (s[0][1] - s[0][0]);
    EXPECT_GT(v, previous_v + 0.5 - 1e-9);  // one piece per line here, lines in normal order
    previous_v = v;
    EXPECT_NEAR(std::remainder(v - 0.1, 0.5), 0, 1e-9);  // lines at phase + k spacing
  }
}

TEST(ClipLines, SquareWithHoleGivesTwoPiecesThroughTheHole) {
  // Lines y = 0.5 .. 9.5; the four at 3.5 .. 6.5 cross the hole [3, 7]^2: 6 + 4 x 2 = 14 pieces.
  const std::vector<Region> part = {{rectangle(0, 0, 10, 10), {reversed(rectangle(3, 3, 7, 7))}}};
  const auto pieces = clip_lines(part, 0, 1, 0.5);
  ASSERT_EQ(pieces.size(), 14u);
  std::map<double, std::vector<Segment>> by_line;
  for (const auto& s : pieces) by_line[s[0][1]].push_back(s);
  ASSERT_EQ(by_line.size(), 10u);
  for (const auto& [y, line] : by_line) {
    if (y > 3 && y < 7) {
      ASSERT_EQ(line.size(), 2u) << y;
      EXPECT_EQ(line[0][0][0], 0.0);
      EXPECT_EQ(line[0][1][0], 3.0);
      EXPECT_EQ(line[1][0][0], 7.0);
      EXPECT_EQ(line[1][1][0], 10.0);
    } else {
      ASSERT_EQ(line.size(), 1u) << y;
      EXPECT_EQ(length(line[0][0], line[0][1]), 10.0);
    }
  }
}

TEST(ClipLines, LinesThroughVerticesNeitherDoubleNorLosePieces) {
  // Diamond (5,0) (10,5) (5,10) (0,5), lines y = 0 .. 10: y = 0 only touches the bottom tip (an
  // empty piece, dropped), y = 10 the top tip (no hit at all), y = 5 runs through both side
  // vertices: one piece [0, 10]. Pieces at y = k are 2 min(k, 10 - k) long: 9 pieces.
  const std::vector<Region> diamond = {{{{5, 0}, {10, 5}, {5, 10}, {0, 5}}, {}}};
  const auto pieces = clip_lines(diamond, 0, 1, 0);
  ASSERT_EQ(pieces.size(), 9u);
  for (std::size_t i = 0; i < 9; ++i) {
    const double y = static_cast<double>(i + 1);
    EXPECT_EQ(pieces[i][0][1], y);
    EXPECT_NEAR(length(pieces[i][0], pieces[i][1]), 2 * std::min(y, 10 - y), 1e-12);
  }
  EXPECT_EQ(pieces[4][0][0], 0.0);
  EXPECT_EQ(pieces[4][1][0], 10.0);

  // A side bent inwards at (1, 5), the boundary passing through the line: one hit there, one piece [1, 10].
  const std::vector<Region> bent = {{{{0, 0}, {10, 0}, {10, 10}, {0, 10}, {1, 5}}, {}}};
  const auto bent_pieces = clip_lines(bent, 0, 1, 0);
  ASSERT_EQ(bent_pieces.size(), 10u);
  EXPECT_EQ(bent_pieces[5][0][0], 1.0);
  EXPECT_EQ(bent_pieces[5][1][0], 10.0);

  // A V notch from the top, its tip (5, 5) on the line: the line splits there, 5 + 5, no overlap.
  const std::vector<Region> notch = {{{{0, 0}, {10, 0}, {10, 10}, {5, 5}, {0, 10}}, {}}};
  std::vector<Segment> at_five;
  for (const auto& s : clip_lines(notch, 0, 1, 0)) {
    if (s[0][1] == 5) at_five.push_back(s);
  }
  ASSERT_EQ(at_five.size(), 2u);
  EXPECT_EQ(at_five[0][0][0], 0.0);
  EXPECT_EQ(at_five[0][1][0], 5.0);
  EXPECT_EQ(at_five[1][0][0], 5.0);
  EXPECT_EQ(at_five[1][1][0], 10.0);

  // The same diamond turned by 90 degrees (vertical lines) is the same count by symmetry.
  EXPECT_EQ(clip_lines(diamond, 90, 1, 0).size(), 9u);
}

TEST(ClipLines, NoisyStarsLengthTimesSpacingIsTheArea) {
  // |sum of chords x spacing - area| <= spacing x (variation of the chord length along the
  // normal) <= spacing x perimeter. Area and perimeter by the shoelace formula, independently.
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> angle(-180, 180), phase(0, 1);
  for (int trial = 0; trial < 12; ++trial) {
    Region region{noisy_star(rng, 500 + 250 * static_cast<std::size_t>(trial), 10, 0.3, 0.5), {}};
    if (trial % 2 == 1) region.holes.push_back(reversed(noisy_star(rng, 300, 3, 0.2, 0.3)));
    double area = shoelace(region.outer), boundary = perimeter(region.outer);
    for (const auto& h : region.holes) area += shoelace(h), boundary += perimeter(h);
    const double spacing = 0.2;
    const auto pieces = clip_lines({region}, angle(rng), spacing, phase(rng));
    EXPECT_NEAR(total_length(pieces) * spacing, area, spacing * boundary) << "trial " << trial;
    // Much tighter in practice; and every piece lies inside.
    EXPECT_NEAR(total_length(pieces) * spacing, area, 0.01 * area) << "trial " << trial;
    for (std::size_t i = 0; i < pieces.size(); i += 7) {
      const auto& s = pieces[i];
      EXPECT_TRUE(inside_closed({region}, {0.5 * (s[0][0] + s[1][0]), 0.5 * (s[0][1] + s[1][1])}));
    }
  }
}

TEST(ClipLines, LargeRegionsAreQuick) {
  // 10^5 vertices, 2000 lines: a scanline, not lines x edges.
  std::mt19937 rng(7);
  const Region region{noisy_star(rng, 100000, 10, 0.3, 0.05), {}};
  const auto t0 = std::chrono::steady_clock::now();
  const auto pieces = clip_lines({region}, 30, 0.01, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NEAR(total_length(pieces) * 0.01, shoelace(region.outer), 0.002 * shoelace(region.outer));
  EXPECT_LT(seconds, 2.0);  // ~0.05 s here; the bound only catches a quadratic regression
}

// ---------------------------------------------------------------------------------------------
// crosses_boundary

TEST(CrossesBoundary, HandCases) {
  const std::vector<Region> square = {square_region(0, 0, 10)};
  EXPECT_FALSE(crosses_boundary(square, {2, 2}, {8, 8}));      // inside
  EXPECT_FALSE(crosses_boundary(square, {11, 0}, {11, 10}));   // outside
  EXPECT_FALSE(crosses_boundary(square, {-5, -5}, {-1, 20}));  // outside, beside it
  EXPECT_TRUE(crosses_boundary(square, {5, 5}, {15, 5}));      // crossing
  EXPECT_TRUE(crosses_boundary(square, {-1, 5}, {11, 6}));     // crossing twice
  EXPECT_TRUE(crosses_boundary(square, {8, 12}, {12, 8}));     // through the vertex (10, 10) from outside
  EXPECT_TRUE(crosses_boundary(square, {12, 12}, {10, 10}));   // ending at a vertex
  EXPECT_TRUE(crosses_boundary(square, {5, 5}, {10, 5}));      // ending on an edge
  EXPECT_TRUE(crosses_boundary(square, {10, 2}, {10, 5}));     // along an edge
  EXPECT_TRUE(crosses_boundary(square, {10, -2}, {10, 12}));   // along an edge, beyond both ends
  EXPECT_FALSE(crosses_boundary(square, {10, 11}, {10, 12}));  // on the edge's line, beyond it
  EXPECT_TRUE(crosses_boundary(square, {3, 10}, {3, 10}));     // a point on the boundary
  EXPECT_FALSE(crosses_boundary(square, {3, 3}, {3, 3}));      // a point inside

  const std::vector<Region> holed = {{rectangle(0, 0, 10, 10), {reversed(rectangle(3, 3, 7, 7))}}};
  EXPECT_FALSE(crosses_boundary(holed, {4, 4}, {6, 6}));  // inside the hole
  EXPECT_FALSE(crosses_boundary(holed, {1, 1}, {9, 1}));  // in the part, below the hole
  EXPECT_TRUE(crosses_boundary(holed, {1, 5}, {5, 5}));   // into the hole
  EXPECT_TRUE(crosses_boundary(holed, {1, 1}, {9, 9}));   // through the hole's corners
  EXPECT_FALSE(crosses_boundary({}, {0, 0}, {1, 1}));
}

TEST(CrossesBoundary, IsExactNearADiagonalEdge) {
  // The edge (-12,-12) -> (24,24) of a triangle lying above y = x. p = (0.5 + i e, 0.5 + j e),
  // e = 2^-53, travels to (1.5, -0.5) below the line: it meets the edge exactly when j >= i
  // (p on or above the diagonal). A naive double orientation (24 + 12)(p.y + 12) - (24 + 12)(p.x + 12)
  // gets 282 of these 576 signs wrong: p + 12 is rounded.
  const std::vector<Region> triangle = {{{{-12, -12}, {24, 24}, {-12, 24}}, {}}};
  const geometry::BoundaryIndex index(triangle);
  const double e = std::ldexp(1.0, -53);
  for (int i = 0; i < 24; ++i) {
    for (int j = 0; j < 24; ++j) {
      const Vec2 p{0.5 + i * e, 0.5 + j * e};
      EXPECT_EQ(crosses_boundary(triangle, p, {1.5, -0.5}), j >= i) << i << " " << j;
      EXPECT_EQ(crosses_boundary(triangle, {1.5, -0.5}, p), j >= i) << i << " " << j;
      EXPECT_EQ(index.meets(p, {1.5, -0.5}), j >= i) << i << " " << j;
      const auto where = index.locate(p, 0);
      EXPECT_EQ(where.region, j >= i ? 0 : -1) << i << " " << j;
      EXPECT_EQ(where.on_boundary, i == j);
    }
  }
}

TEST(CrossesBoundary, IndexAgreesWithTheEdgeScan) {
  // The grid must never hide an edge: random segments of every length on a noisy star with a
  // hole, and segments through its vertices, give the same answer as the plain scan.
  std::mt19937 rng(99);
  const std::vector<Region> part = {{noisy_star(rng, 3000, 10, 0.3, 0.4), {reversed(noisy_star(rng, 800, 3, 0.2, 0.2))}}};
  const geometry::BoundaryIndex index(part);
  std::uniform_real_distribution<double> coordinate(-15, 15), scale(-12, 0);
  int meeting = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 a{coordinate(rng), coordinate(rng)};
    const double reach = std::pow(10.0, scale(rng) / 4);  // 1e-3 .. 1 times a random offset
    Vec2 b{a[0] + reach * coordinate(rng), a[1] + reach * coordinate(rng)};
    if (k % 3 == 0) b = part[0].outer[static_cast<std::size_t>(k) % part[0].outer.size()];  // ends on a vertex
    const bool scan = crosses_boundary(part, a, b);
    ASSERT_EQ(index.meets(a, b), scan) << k;
    meeting += scan;
    if (k % 10 == 0) {
      const auto where = index.locate(a, 0);
      EXPECT_EQ(where.region == 0, inside_closed(part, a, 0)) << k;
    }
  }
  EXPECT_GT(meeting, 1000);
  EXPECT_LT(meeting, 2900);
}

TEST(BoundaryIndex, RingsContactsAndLocationsNameTheInputEdges) {
  // The index keeps every ring of two points or more, in order, with its region; its arc lengths
  // run from 0 to the perimeter. Every contact and boundary location names edge i of a ring as
  // ring[i] -> ring[i + 1] (wrapping): a real edge (never a repeated point) that holds the point.
  std::mt19937 rng(3);
  std::vector<Vec2> star = noisy_star(rng, 400, 10, 0.3, 0.3);
  for (std::size_t i = 0; i < star.size(); i += 37) star.insert(star.begin() + static_cast<long>(i), star[i]);
  star.push_back(star.front());  // a closing repeat: a degenerate last edge
  const std::vector<Region> part = {{star, {reversed(noisy_star(rng, 90, 3, 0.2, 0.2)), {{1, 1}}}},
                                    {{{30, 0}}, {}},  // a lone point: no ring
                                    {rectangle(20, -5, 26, 5), {{{22, 0}, {22, 0}, {22, 0}}}}};  // a hole of one repeated point
  std::vector<std::pair<const std::vector<Vec2>*, int>> kept;
  for (std::size_t g = 0; g < part.size(); ++g) {
    if (part[g].outer.size() >= 2) kept.push_back({&part[g].outer, static_cast<int>(g)});
    for (const auto& h : part[g].holes)
      if (h.size() >= 2) kept.push_back({&h, static_cast<int>(g)});
  }
  const geometry::BoundaryIndex index(part);
  ASSERT_EQ(index.ring_count(), kept.size());
  for (std::size_t r = 0; r < kept.size(); ++r) {
    const auto ring = index.ring(r);
    ASSERT_EQ(std::vector<Vec2>(ring.begin(), ring.end()), *kept[r].first) << r;
    EXPECT_EQ(index.ring_region(r), kept[r].second) << r;
    const auto arc = index.ring_arc(r);
    ASSERT_EQ(arc.size(), ring.size() + 1);
    double perimeter = 0;
    for (std::size_t i = 0; i < ring.size(); ++i) perimeter += length(ring[i], ring[(i + 1) % ring.size()]);
    EXPECT_EQ(arc.front(), 0.0);
    EXPECT_TRUE(std::is_sorted(arc.begin(), arc.end()));
    EXPECT_NEAR(arc.back(), perimeter, 1e-9 * (1 + perimeter));
  }
  auto names_an_edge_holding = [&](std::uint32_t r, std::uint32_t edge, const Vec2& p, double tol) {
    if (r >= index.ring_count()) return false;
    const auto ring = index.ring(r);
    if (edge >= ring.size()) return false;
    const Vec2 &a = ring[edge], &b = ring[(edge + 1) % ring.size()];
    return a != b && distance_to_segment(p, a, b) <= tol;
  };
  std::uniform_real_distribution<double> coordinate(-14, 28);
  int contacts = 0, on_boundary = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec2 a{coordinate(rng), coordinate(rng)};
    Vec2 b{coordinate(rng), coordinate(rng)};
    if (k % 4 == 0) b = star[static_cast<std::size_t>(k) % star.size()];  // through a vertex (some repeated)
    for (const auto& c : index.contacts(a, b)) {
      ASSERT_TRUE(names_an_edge_holding(c.ring, c.edge, c.point, 1e-9)) << k;
      ++contacts;
    }
    for (const Vec2& p : {a, b}) {
      const auto where = index.locate(p, 0.05);
      if (!where.on_boundary) continue;
      ASSERT_TRUE(names_an_edge_holding(where.ring, where.edge, p, 0.05)) << k;
      EXPECT_EQ(where.region, index.ring_region(where.ring));
      ++on_boundary;
    }
  }
  EXPECT_GT(contacts, 2000);
  EXPECT_GT(on_boundary, 300);
}

// ---------------------------------------------------------------------------------------------
// connect_lines

TEST(ConnectLines, SquareBecomesOneZigZag) {
  const std::vector<Region> square = {square_region(0, 0, 10)};
  const auto pieces = clip_lines(square, 0, 1, 0.5);
  const auto polylines = connect_lines(pieces, square, 1.5);
  ASSERT_EQ(polylines.size(), 1u);
  const auto& z = polylines[0];
  ASSERT_EQ(z.size(), 20u);
  for (std::size_t i = 0; i + 1 < z.size(); i += 2) {  // the lines, alternating direction
    EXPECT_EQ(z[i][1], z[i + 1][1]);
    EXPECT_EQ(length(z[i], z[i + 1]), 10.0);
    EXPECT_EQ(z[i][0], (i / 2) % 2 == 0 ? 0.0 : 10.0);
  }
  for (std::size_t i = 1; i + 1 < z.size(); i += 2) {  // the joins, along the sides
    EXPECT_EQ(length(z[i], z[i + 1]), 1.0);
    EXPECT_TRUE(segment_inside(square, z[i], z[i + 1]));
  }

  // At 45 degrees joins run along the sides (0.5 sqrt 2 long) or cut a corner: still one polyline.
  const auto diagonal = connect_lines(clip_lines(square, 45, 0.5, 0.1), square, 1.0);
  ASSERT_EQ(diagonal.size(), 1u);
  const auto& d = diagonal[0];
  for (std::size_t i = 1; i + 1 < d.size(); i += 2) {
    EXPECT_LE(length(d[i], d[i + 1]), 1.0);
    EXPECT_TRUE(segment_inside(square, d[i], d[i + 1]));
  }
}

TEST(ConnectLines, UShapeJoinsNeverCrossTheNotch) {
  // Vertical lines x = 27.5 .. 0.5. The right arm's 9 lines end at the top (y = 20) beside the
  // notch: both ends of the next line (x = 18.5, y in [0, 5]) are within max_join, but either
  // join would pass x = 19 above y = 5, through the notch: the chain stops there. The second
  // chain runs under the notch and on up the left arm: (10.5, 5) -> (9.5, 0) passes x = 10 at
  // y = 2.5, inside. So 9 and 19 lines.
  const std::vector<Region> u = {u_shape()};
  const auto pieces = clip_lines(u, 90, 1, 0.5);
  ASSERT_EQ(pieces.size(), 28u);
  const auto polylines = connect_lines(pieces, u, 100);
  ASSERT_EQ(polylines.size(), 2u);
  EXPECT_EQ(polylines[0].size(), 18u);
  EXPECT_EQ(polylines[1].size(), 38u);
  for (const auto& p : polylines) {
    for (std::size_t i = 1; i + 1 < p.size(); i += 2) {
      EXPECT_TRUE(segment_inside(u, p[i], p[i + 1]));
      for (int k = 0; k <= 2000; ++k) {
        const double t = k / 2000.0;
        ASSERT_FALSE(in_notch_interior({p[i][0] + t * (p[i + 1][0] - p[i][0]), p[i][1] + t * (p[i + 1][1] - p[i][1])}));
      }
    }
  }
}

TEST(ConnectLines, JoinsLongerThanMaxJoinAreNotMade) {
  const std::vector<Region> square = {square_region(0, 0, 10)};
  const auto pieces = clip_lines(square, 0, 1, 0.5);
  const auto polylines = connect_lines(pieces, square, 0.9);
  ASSERT_EQ(polylines.size(), pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    EXPECT_EQ(polylines[i], (std::vector<Vec2>{pieces[i][0], pieces[i][1]}));
  }
  EXPECT_TRUE(connect_lines({}, square, 1).empty());
}

TEST(ConnectLines, HoledSquareUsesEveryPieceOnce) {
  // Around a hole the chains split; every piece appears exactly once and every join is inside.
  const std::vector<Region> part = {{rectangle(0, 0, 10, 10), {reversed(rectangle(3, 3, 7, 7))}}};
  for (const double angle : {0.0, 30.0, 45.0, 90.0}) {
    const auto pieces = clip_lines(part, angle, 0.4, 0.1);
    const auto polylines = connect_lines(pieces, part, 0.9);
    std::size_t points = 0;
    double drawn = 0;
    for (const auto& p : polylines) {
      points += p.size();
      for (std::size_t i = 0; i + 1 < p.size(); i += 2) drawn += length(p[i], p[i + 1]);
      for (std::size_t i = 1; i + 1 < p.size(); i += 2) {
        EXPECT_LE(length(p[i], p[i + 1]), 0.9);
        EXPECT_TRUE(segment_inside(part, p[i], p[i + 1], 100)) << angle;
      }
    }
    EXPECT_EQ(points, 2 * pieces.size()) << angle;
    EXPECT_NEAR(drawn, total_length(pieces), 1e-9) << angle;
    EXPECT_LT(polylines.size(), pieces.size() / 4) << angle;  // mostly joined
  }
}

// ---------------------------------------------------------------------------------------------
// order_paths

Path closed_square(double x0, double y0, double side, double tag) {
  // Listed from the top-right vertex; segment i carries width tag + i and speed 10 (tag + i).
  Path p;
  p.feature = Feature::wall_outer;
  p.closed = true;
  p.points = {{x0 + side, y0 + side}, {x0, y0 + side}, {x0, y0}, {x0 + side, y0}};
  for (int i = 0; i < 4; ++i) p.width.push_back(tag + i), p.speed.push_back(10 * (tag + i));
  return p;
}

Path open_path(std::vector<Vec2> points) {
  Path p;
  p.feature = Feature::fill;
  p.points = std::move(points);
  for (std::size_t i = 0; i + 1 < p.points.size(); ++i) {
    p.width.push_back(1.0 + static_cast<double>(i)), p.speed.push_back(10.0 * (1.0 + static_cast<double>(i)));
  }
  return p;
}

// Per-segment values keyed by the segment's end points, to compare across rotations.
std::map<std::array<double, 4>, std::pair<double, double>> segment_values(const Path& p) {
  std::map<std::array<double, 4>, std::pair<double, double>> values;
  for (std::size_t i = 0; i < p.segment_count(); ++i) {
    const Vec2& a = p.points[i];
    const Vec2& b = p.points[(i + 1) % p.points.size()];
    values[{a[0], a[1], b[0], b[1]}] = {p.width[i], p.speed[i]};
  }
  return values;
}

TEST(OrderPaths, RowOfSquaresLeftToRightRotatedConsistently) {
  // Squares [2, 8]^2 + 20 i given as 2, 0, 1; from (-5, 1) the nearest vertex is (2, 2); a
  // closed path ends where it began, so next come (22, 2) (20 away) and (42, 2).
  std::vector<Path> paths = {closed_square(42, 2, 6, 300), closed_square(2, 2, 6, 100), closed_square(22, 2, 6, 200)};
  std::vector<decltype(segment_values(paths[0]))> before;
  for (const auto& p : paths) before.push_back(segment_values(p));
  const std::vector<Region> part = {square_region(0, 0, 10), square_region(20, 0, 10), square_region(40, 0, 10)};
  const Vec2 end = order_paths(paths, 0, {-5, 1}, part, TravelSettings{});
  ASSERT_EQ(paths.size(), 3u);
  const double starts[3] = {2, 22, 42};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(paths[i].points[0], (Vec2{starts[i], 2})) << i;
    EXPECT_EQ(paths[i].width[0], 100.0 * static_cast<double>(i + 1) + 2);  // the old segment 2 comes first
    EXPECT_EQ(segment_values(paths[i]), before[(i + 1) % 3]) << i;
    EXPECT_TRUE(paths[i].retract) << i;  // from outside, then between separate squares
    EXPECT_TRUE(paths[i].travel_via.empty());
  }
  EXPECT_EQ(end, (Vec2{42, 2}));
}

TEST(OrderPaths, OpenPathsReversedWithTheirArrays) {
  std::vector<Path> paths = {open_path({{100, 0}, {110, 0}}), open_path({{50, 0}, {40, 0}, {30, 0}})};
  const Vec2 end = order_paths(paths, 0, {29, 0}, {}, TravelSettings{});
  ASSERT_EQ(paths.size(), 2u);
  EXPECT_EQ(paths[0].points, (std::vector<Vec2>{{30, 0}, {40, 0}, {50, 0}}));
  EXPECT_EQ(paths[0].width, (std::vector<double>{2, 1}));
  EXPECT_EQ(paths[0].speed, (std::vector<double>{20, 10}));
  EXPECT_EQ(paths[1].points, (std::vector<Vec2>{{100, 0}, {110, 0}}));  // entered forwards
  EXPECT_EQ(paths[1].width, (std::vector<double>{1}));
  EXPECT_EQ(end, (Vec2{110, 0}));
  EXPECT_FALSE(paths[0].retract);  // no part: nothing to cross
}

TEST(OrderPaths, FixedFirstPathsKeepOrderAndStart) {
  std::vector<Path> paths = {closed_square(50, 50, 5, 1), closed_square(40, 40, 5, 2), closed_square(0, 0, 5, 3),
                             closed_square(10, 0, 5, 4)};
  const auto first = paths[0].points, second = paths[1].points;
  order_paths(paths, 2, {0, 0}, {}, TravelSettings{});
  EXPECT_EQ(paths[0].points, first);  // not rotated although (50, 50) is nearer (0, 0)
  EXPECT_EQ(paths[1].points, second);
  // From the second fixed path's end (45, 45): the square at (10, 0) is nearer than the one at (0, 0).
  EXPECT_EQ(paths[2].width[0], 4.0);
  EXPECT_EQ(paths[2].points[0], (Vec2{15, 5}));
  EXPECT_EQ(paths[3].width[0], 3.0);
  EXPECT_EQ(paths[3].points[0], (Vec2{5, 5}));
  EXPECT_EQ(order_paths(paths, 10, {1, 1}, {}, TravelSettings{}), paths.back().points[0]);
}

TEST(OrderPaths, TravelInsideAConvexPartNeedsNoRetraction) {
  const std::vector<Region> part = {square_region(0, 0, 100)};
  std::vector<Path> paths;
  for (int i = 0; i < 5; ++i) paths.push_back(closed_square(10 + 15 * i, 10 + 10 * (i % 3), 5, i));
  paths.push_back(open_path({{5, 90}, {95, 90}}));
  order_paths(paths, 0, {50, 50}, part, TravelSettings{});
  for (const auto& p : paths) {
    EXPECT_FALSE(p.retract);
    EXPECT_TRUE(p.travel_via.empty());
  }
}

TEST(OrderPaths, TravelBetweenSeparateSquaresRetracts) {
  const std::vector<Region> part = {square_region(0, 0, 10), square_region(20, 0, 10)};
  std::vector<Path> paths = {closed_square(22, 2, 6, 1)};
  order_paths(paths, 0, {5, 5}, part, TravelSettings{true});
  EXPECT_TRUE(paths[0].retract);
  EXPECT_TRUE(paths[0].travel_via.empty());
}

TEST(OrderPaths, TravelAcrossTheUNotchIsCombed) {
  // (5, 15) -> (25, 15) crosses the notch; the shorter way round the U goes under it:
  // (10, 15) (10, 5) (19, 5) (19, 15), 40 long against 20 straight (limit 70).
  const std::vector<Region> u = {u_shape()};
  std::vector<Path> paths = {open_path({{25, 15}, {25, 18}})};
  order_paths(paths, 0, {5, 15}, u, TravelSettings{true});
  EXPECT_FALSE(paths[0].retract);
  const auto& via = paths[0].travel_via;
  ASSERT_EQ(via.size(), 4u);
  const std::vector<Vec2> expected = {{10, 15}, {10, 5}, {19, 5}, {19, 15}};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(via[i][0], expected[i][0], 1e-9);
    EXPECT_NEAR(via[i][1], expected[i][1], 1e-9);
  }
  std::vector<Vec2> route = {{5, 15}};
  route.insert(route.end(), via.begin(), via.end());
  route.push_back(paths[0].points[0]);
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    EXPECT_TRUE(segment_inside(u, route[i], route[i + 1])) << i;
    for (int k = 0; k <= 1000; ++k) {
      const double t = k / 1000.0;
      EXPECT_FALSE(in_notch_interior({route[i][0] + t * (route[i + 1][0] - route[i][0]),
                                      route[i][1] + t * (route[i + 1][1] - route[i][1])}));
    }
  }

  std::vector<Path> plain = {open_path({{25, 15}, {25, 18}})};
  order_paths(plain, 0, {5, 15}, u, TravelSettings{false});
  EXPECT_TRUE(plain[0].retract);
  EXPECT_TRUE(plain[0].travel_via.empty());
}

TEST(OrderPaths, CombingGoesAroundAHole) {
  const std::vector<Region> part = {{rectangle(0, 0, 30, 30), {reversed(rectangle(10, 10, 20, 20))}}};
  std::vector<Path> paths = {open_path({{25, 15}, {25, 25}})};
  order_paths(paths, 0, {5, 15}, part, TravelSettings{true});
  EXPECT_FALSE(paths[0].retract);
  ASSERT_FALSE(paths[0].travel_via.empty());
  std::vector<Vec2> route = {{5, 15}};
  route.insert(route.end(), paths[0].travel_via.begin(), paths[0].travel_via.end());
  route.push_back({25, 15});
  double travelled = 0;
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    EXPECT_TRUE(segment_inside(part, route[i], route[i + 1])) << i;
    travelled += length(route[i], route[i + 1]);
  }
  EXPECT_NEAR(travelled, 5 + 5 + 10 + 5 + 5, 1e-9);  // half way round the hole
}

TEST(OrderPaths, CombingBetweenPointsOnTheBoundary) {
  // (5, 20) -> (25, 20) runs along the U's top edges and over the notch's mouth: both ends lie
  // on the boundary, the way round is down the notch's sides (50 long, limit 70).
  const std::vector<Region> u = {u_shape()};
  std::vector<Path> paths = {open_path({{25, 20}, {25, 15}})};
  order_paths(paths, 0, {5, 20}, u, TravelSettings{true});
  EXPECT_FALSE(paths[0].retract);
  EXPECT_EQ(paths[0].travel_via, (std::vector<Vec2>{{10, 20}, {10, 5}, {19, 5}, {19, 20}}));

  // Along an edge only: it touches the boundary but never leaves the part: no retraction, no detour.
  const std::vector<Region> square = {square_region(0, 0, 10)};
  std::vector<Path> along = {open_path({{0, 8}, {5, 8}})};
  order_paths(along, 0, {0, 2}, square, TravelSettings{true});
  EXPECT_FALSE(along[0].retract);
  EXPECT_TRUE(along[0].travel_via.empty());
  order_paths(along, 0, {0, 2}, square, TravelSettings{false});
  EXPECT_TRUE(along[0].retract);  // without combing, touching the outline counts as crossing it
}

TEST(OrderPaths, CombingThatWouldBeTooLongRetracts) {
  // Arms [0, 1] and [2, 3] joined at the bottom, 100 high: across the gap at the top is 2 mm,
  // round the bottom ~200 mm (> 3 x 2 + 10).
  const std::vector<Region> u = {{{{0, 0}, {3, 0}, {3, 100}, {2, 100}, {2, 1}, {1, 1}, {1, 100}, {0, 100}}, {}}};
  std::vector<Path> paths = {open_path({{2.5, 99}, {2.5, 98}})};
  order_paths(paths, 0, {0.5, 99}, u, TravelSettings{true});
  EXPECT_TRUE(paths[0].retract);
  EXPECT_TRUE(paths[0].travel_via.empty());
}

TEST(OrderPaths, NearestNeighbourMatchesAFullScan) {
  // The grid search against the definition: at every step scan every free path (lowest squared
  // distance, then lowest index, earliest vertex, forwards first). Integer coordinates make many
  // exact ties.
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coordinate(0, 40), size(1, 3), kind(0, 2);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Path> paths;
    for (int i = 0; i < 300; ++i) {
      const double x = coordinate(rng), y = coordinate(rng);
      if (kind(rng) == 0) {
        paths.push_back(closed_square(x, y, size(rng), i));
      } else {
        paths.push_back(open_path({{x, y}, {x + size(rng), y}, {x + size(rng), y + size(rng)}}));
      }
    }
    std::vector<Path> expected;
    {
      std::vector<Path> free = paths;
      Vec2 at{static_cast<double>(coordinate(rng)), -3};
      const Vec2 start = at;
      while (!free.empty()) {
        std::size_t best = 0, best_vertex = 0;
        double best_d = INFINITY;
        for (std::size_t k = 0; k < free.size(); ++k) {
          const Path& p = free[k];
          const std::size_t candidates = p.closed ? p.points.size() : 2;
          for (std::size_t v = 0; v < candidates; ++v) {
            const Vec2& q = p.closed ? p.points[v] : v == 0 ? p.points.front() : p.points.back();
            const double d = (q[0] - at[0]) * (q[0] - at[0]) + (q[1] - at[1]) * (q[1] - at[1]);
            if (d < best_d) best_d = d, best = k, best_vertex = v;
          }
        }
        Path p = free[best];
        free.erase(free.begin() + static_cast<std::ptrdiff_t>(best));
        if (p.closed) {
          std::rotate(p.points.begin(), p.points.begin() + static_cast<std::ptrdiff_t>(best_vertex), p.points.end());
        } else if (best_vertex == 1) {
          std::reverse(p.points.begin(), p.points.end());
        }
        at = p.closed ? p.points.front() : p.points.back();
        expected.push_back(p);
      }
      order_paths(paths, 0, start, {}, TravelSettings{});
    }
    ASSERT_EQ(paths.size(), expected.size());
    for (std::size_t i = 0; i < paths.size(); ++i) ASSERT_EQ(paths[i].points, expected[i].points) << trial << " " << i;
  }
}

TEST(OrderPaths, ThousandsOfPathsArePermutedAndShortenTravel) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coordinate(1, 99);
  std::vector<Path> paths;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 a{coordinate(rng), coordinate(rng)};
    if (i % 4 == 0) {
      paths.push_back(closed_square(std::min(a[0], 97.0), std::min(a[1], 97.0), 1, i));
    } else {
      paths.push_back(open_path({a, {a[0] + 0.5, a[1]}}));
    }
  }
  auto travel = [](const std::vector<Path>& ps) {
    double sum = 0;
    Vec2 at{0, 0};
    for (const auto& p : ps) {
      sum += length(at, p.points[0]);
      at = p.closed ? p.points[0] : p.points.back();
    }
    return sum;
  };
  const double unordered = travel(paths);
  const std::vector<Region> part = {square_region(0, 0, 100)};
  order_paths(paths, 0, {0, 0}, part, TravelSettings{});
  ASSERT_EQ(paths.size(), 2000u);
  EXPECT_LT(travel(paths), 0.1 * unordered);
  std::size_t closed = 0;
  for (const auto& p : paths) {
    closed += p.closed;
    EXPECT_FALSE(p.retract);
  }
  EXPECT_EQ(closed, 500u);
}

}  // namespace
}  // namespace hatch3d::toolpath
