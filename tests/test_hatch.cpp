// SPDX-License-Identifier: GPL-3.0-or-later
// Hatching offsets: eq. 1-3 with numbers worked by hand and the independent oracle of
// ../shared/oracles, each corner rule on its own, and whole layers of a real sample.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "hatch/hatch.h"
#include "polygon/polygon.h"
#include "mesh/mesh.h"
#include "pipeline/pipeline.h"
#include "preview/outlines.h"
#include "slice/slice.h"
#include "test_paths.h"
#include "texture/texture.h"
#include "tone/tone.h"

namespace hatch3d::hatch {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Shoelace about the first point: cross products from the origin would cancel to noise for
// slivers far from it.
double ring_area(const std::vector<Vec2>& p) {
  double twice = 0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    twice += (p[i][0] - p[0][0]) * (p[i + 1][1] - p[0][1]) - (p[i + 1][0] - p[0][0]) * (p[i][1] - p[0][1]);
  }
  return twice / 2;
}

double region_area(const std::vector<Region>& regions) {
  double a = 0;
  for (const Region& r : regions) {
    a += ring_area(r.outer);
    for (const auto& h : r.holes) a += ring_area(h);
  }
  return a;
}

// No two non-adjacent edges of any ring of the regions meet (exact).
bool rings_simple(const std::vector<Region>& regions) {
  std::vector<K::Segment_2> edges;
  std::vector<std::pair<std::size_t, std::size_t>> where;
  std::size_t ring = 0;
  auto add = [&](const std::vector<Vec2>& p) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2& a = p[i];
      const Vec2& b = p[(i + 1) % p.size()];
      edges.emplace_back(K::Point_2(a[0], a[1]), K::Point_2(b[0], b[1]));
      where.emplace_back(ring, i);
    }
    ++ring;
  };
  for (const Region& r : regions) {
    add(r.outer);
    for (const auto& h : r.holes) add(h);
  }
  std::vector<std::size_t> sizes(ring, 0);
  for (const auto& w : where) ++sizes[w.first];
  for (std::size_t i = 0; i < edges.size(); ++i) {
    for (std::size_t j = i + 1; j < edges.size(); ++j) {
      if (where[i].first == where[j].first) {
        const std::size_t n = sizes[where[i].first], d = (where[j].second + n - where[i].second) % n;
        if (d == 1 || d == n - 1) continue;
      }
      if (CGAL::do_intersect(edges[i], edges[j])) return false;
    }
  }
  return true;
}

slice::Loop square_loop(double side) {
  slice::Loop loop;
  for (const Vec2& p : {Vec2{0, 0}, Vec2{side, 0}, Vec2{side, side}, Vec2{0, side}}) {
    slice::OutlinePoint q;
    q.xy = p;
    loop.points.push_back(q);
    loop.segments.push_back({});
  }
  loop.area = side * side;
  return loop;
}

// Eq. 1, linear sag: C + a (2L - 1) s with C = 0.1, a = A h / 2 = 0.08 at h = 0.1 (A = 1.6).
TEST(HatchOffsets, VerticalByHand) {
  HatchSettings s;
  EXPECT_DOUBLE_EQ(vertical_offset(1.0, 0.1, Colour::white, s), 0.18);
  EXPECT_DOUBLE_EQ(vertical_offset(0.0, 0.1, Colour::white, s), 0.1 - 0.08);
  EXPECT_DOUBLE_EQ(vertical_offset(1.0, 0.1, Colour::black, s), 0.1 - 0.08);
  EXPECT_DOUBLE_EQ(vertical_offset(0.0, 0.1, Colour::black, s), 0.18);
  EXPECT_DOUBLE_EQ(vertical_offset(0.5, 0.1, Colour::white, s), 0.1);
  EXPECT_NEAR(vertical_offset(0.75, 0.1, Colour::white, s), 0.1 + 0.04, 1e-15);
  // The sag model is the material's: a layer twice as thick needs twice the overhang to hang
  // down over the whole of the layer below (a = A h / 2 = 0.16 mm at 0.2 mm).
  EXPECT_NEAR(vertical_offset(1.0, 0.2, Colour::white, s), 0.1 + 0.16, 1e-15);
  EXPECT_NEAR(vertical_offset(0.0, 0.2, Colour::white, s), 0.1 - 0.16, 1e-15);
  EXPECT_NEAR(vertical_offset(1.0, 0.05, Colour::black, s), 0.1 - 0.04, 1e-15);
  s.sag_ratio = 2.0;
  EXPECT_NEAR(vertical_offset(1.0, 0.1, Colour::white, s), 0.1 + 0.1, 1e-15);
  // A sag table: f(z) = 2 z for z <= 0.05, then 0.1 + 4 (z - 0.05).
  s.sag_table = {{0.05, 0.1}, {0.1, 0.3}};
  EXPECT_NEAR(vertical_offset(1.0, 0.1, Colour::white, s), 0.1 + 0.5 * 0.3, 1e-15);
  EXPECT_NEAR(vertical_offset(0.75, 0.1, Colour::white, s), 0.1 + 0.5 * 0.1, 1e-15);
}

// Eq. 2: C + 1/2 (2L - 1) h |nz| / |n_xy| s, clamped at tan(80 deg).
TEST(HatchOffsets, DiagonalByHand) {
  HatchSettings s;
  const Vec3 up45{std::sqrt(0.5), 0, std::sqrt(0.5)};
  EXPECT_NEAR(diagonal_offset(1.0, 0.1, up45, Colour::white, s), 0.1 + 0.05, 1e-15);
  EXPECT_NEAR(diagonal_offset(0.0, 0.1, up45, Colour::white, s), 0.1 - 0.05, 1e-15);
  EXPECT_NEAR(diagonal_offset(1.0, 0.1, up45, Colour::black, s), 0.1 - 0.05, 1e-15);
  // Facing down, a white layer that should show more is widened as facing up: what shows of it
  // from below is its bottom band beyond the layer below (offsets.cpp works it through).
  const Vec3 down45{0, std::sqrt(0.5), -std::sqrt(0.5)};
  EXPECT_NEAR(diagonal_offset(1.0, 0.1, down45, Colour::white, s), 0.1 + 0.05, 1e-15);
  EXPECT_NEAR(diagonal_offset(1.0, 0.1, down45, Colour::black, s), 0.1 - 0.05, 1e-15);
  EXPECT_NEAR(diagonal_offset(0.0, 0.1, down45, Colour::white, s), 0.1 - 0.05, 1e-15);
  EXPECT_NEAR(diagonal_offset(1.0, 0.1, Vec3{0, 0, -1}, Colour::white, s), 0.1 + 0.05 * std::tan(80 * M_PI / 180), 1e-12);
  const Vec3 vertical{1, 0, 0};
  EXPECT_DOUBLE_EQ(diagonal_offset(1.0, 0.1, vertical, Colour::white, s), 0.1);
  const Vec3 nearly_flat{0.001, 0, 1};
  const double limit = std::tan(80 * M_PI / 180);
  EXPECT_NEAR(diagonal_offset(1.0, 0.1, nearly_flat, Colour::white, s), 0.1 + 0.05 * limit, 1e-12);
  EXPECT_NEAR(diagonal_offset(1.0, 0.1, Vec3{0, 0, 1}, Colour::white, s), 0.1 + 0.05 * limit, 1e-12);
}

// Blend::seen by hand (DESIGN.md's symbols; A = 1.6, h = 0.1, C = 0.1): the white-minus-black
// offset D whose seen white share 1/2 + (D sin E + Z(D) cos E) / (2 (s sin E + h cos E)) is L.
TEST(SeenOffsets, ByHand) {
  HatchSettings s;
  const double h = 0.1;
  const Vec3 wall{1, 0, 0};
  // A vertical wall seen square on (from the side): eq. 1 exactly, D = (2L - 1) A h.
  EXPECT_NEAR(seen_offset(1.0, h, wall, Colour::white, s), 0.18, 1e-12);
  EXPECT_NEAR(seen_offset(0.0, h, wall, Colour::white, s), 0.02, 1e-12);
  EXPECT_NEAR(seen_offset(0.75, h, wall, Colour::black, s), 0.1 - 0.04, 1e-12);
  EXPECT_DOUBLE_EQ(seen_offset(0.5, h, wall, Colour::white, s), 0.1);  // no offset where nothing is asked
  // Seen from above a 45 degree slope: only the bands show, eq. 2 with k = 1, D = (2L - 1) s.
  const Vec3 up45{std::sqrt(0.5), 0, std::sqrt(0.5)};
  s.view_elevation_deg = 90;
  EXPECT_NEAR(seen_offset(1.0, h, up45, Colour::white, s), 0.1 + 0.05, 1e-12);
  EXPECT_NEAR(seen_offset(0.25, h, up45, Colour::black, s), 0.1 + 0.025, 1e-12);
  // The same wall made to be seen from 30 degrees above: the pushed-out layer's top shows too,
  // D = (2L - 1) h cos 30 / (sin 30 + cos 30 / A) (0.0832 mm at L = 1, half of eq. 1's).
  s.view_elevation_deg = 30;
  const double c30 = std::cos(M_PI / 6), s30 = 0.5;
  EXPECT_NEAR(seen_offset(1.0, h, wall, Colour::white, s), 0.1 + 0.5 * h * c30 / (s30 + c30 / 1.6), 1e-12);
  // 45 degrees, seen square on, facing up: beyond D = s the layer overhangs the one below and
  // sags: D = s + (h sqrt 2 sin 45 - s sin 45) / (sin 45 + cos 45 / A) = 0.1615 at L = 1.
  s.view_elevation_deg = std::numeric_limits<double>::quiet_NaN();
  const double up = 0.1 + (h * std::sqrt(2.0) - h * std::sqrt(0.5)) / (std::sqrt(0.5) + std::sqrt(0.5) / 1.6);
  EXPECT_NEAR(seen_offset(1.0, h, up45, Colour::white, s), 0.1 + 0.5 * up, 1e-12);
  // Facing down every layer overhangs the one below by s already, so pushing white out sags it
  // more and the black less: twice the sag's effect, and D = 0.1 at L = 1 (the black layer's
  // overhang just vanishes there).
  const Vec3 down45{std::sqrt(0.5), 0, -std::sqrt(0.5)};
  EXPECT_NEAR(seen_offset(1.0, h, down45, Colour::white, s), 0.1 + 0.05, 1e-12);
  // A sag table that is the linear model gives the same offsets.
  HatchSettings t = s;
  t.sag_table = {{0.05, 0.08}, {0.1, 0.16}};
  for (const Vec3& n : {wall, up45, down45, Vec3{0.2, 0, 0.98}})
    for (const double L : {0.0, 0.2, 0.5, 0.9, 1.0})
      EXPECT_NEAR(seen_offset(L, h, n, Colour::white, t), seen_offset(L, h, n, Colour::white, s), 1e-12) << L;
  // Without either mechanism there is nothing to lean on: the static offset only.
  s.vertical = s.diagonal = false;
  EXPECT_DOUBLE_EQ(seen_offset(1.0, h, up45, Colour::white, s), 0.1);
}

// A view with an azimuth is seen in each surface's own profile: a wall 60 degrees round from the
// eye, seen from 30 degrees up, is seen as from atan(sin 30 / (cos 30 cos 60)) = 49.1 degrees up
// in its profile; a wall facing away is not seen at all (no offset but C); a surface facing down
// seen from above shows only the sides the overhang above leaves.
TEST(SeenOffsets, ADirectionIsSeenInEachSurfacesProfile) {
  HatchSettings s, faced;
  s.view_azimuth_deg = 60;
  s.view_elevation_deg = 30;
  faced.view_elevation_deg = std::atan2(0.5, std::cos(M_PI / 6) * 0.5) * 180 / M_PI;
  const Vec3 front_wall{0, -1, 0};  // faces the eye at azimuth 0
  for (const double L : {0.0, 0.3, 0.8, 1.0})
    EXPECT_NEAR(seen_offset(L, 0.1, front_wall, Colour::white, s), seen_offset(L, 0.1, front_wall, Colour::white, faced), 1e-12);
  const Vec3 back_wall{0, 1, 0};
  s.view_azimuth_deg = 0;
  EXPECT_DOUBLE_EQ(seen_offset(1.0, 0.1, back_wall, Colour::white, s), 0.1);
  // Facing down 45 degrees, seen from 30 degrees above: P = h cos 30 - s sin 30 and the share
  // 1/2 + (D sin 30 + (z(s + D) - z(s - D)) cos 30) / (2 P); below full sag, z(s +- D) = (s +- D) / A.
  HatchSettings above;
  above.view_elevation_deg = 30;
  const double p = 0.1 * std::cos(M_PI / 6) - 0.1 * 0.5;
  const double slope = 0.5 + 2 / 1.6 * std::cos(M_PI / 6);  // d(2 P share)/dD while both layers overhang
  const Vec3 down45{std::sqrt(0.5), 0, -std::sqrt(0.5)};
  EXPECT_NEAR(seen_offset(0.6, 0.1, down45, Colour::white, above), 0.1 + 0.5 * (0.2 * p / slope), 1e-12);
}

TEST(SeenOffsets, AreMonotoneSymmetricAndBounded) {
  HatchSettings s;
  for (const double view : {std::numeric_limits<double>::quiet_NaN(), 0.0, 35.0, 90.0, -60.0}) {
    s.view_elevation_deg = view;
    s.view_azimuth_deg = view == 35.0 ? 45.0 : std::numeric_limits<double>::quiet_NaN();
    for (int a = -90; a <= 90; a += 5) {
      const double r = a * M_PI / 180;
      const Vec3 n{std::cos(r), 0, std::sin(r)};
      double previous = -1;
      for (int i = 0; i <= 20; ++i) {
        const double L = i / 20.0;
        const double w = seen_offset(L, 0.1, n, Colour::white, s), b = seen_offset(L, 0.1, n, Colour::black, s);
        EXPECT_NEAR(w - 0.1, 0.1 - b, 1e-12) << "white and black move apart alike";
        EXPECT_GE(w, previous - 1e-12) << "more white asked, white further out (" << a << " deg, view " << view << ")";
        previous = w;
        EXPECT_LE(std::abs(w - 0.1), 0.5 * (2 * (0.1 * std::tan(80 * M_PI / 180) + 0.1) + 0.16) + 1e-12);
        EXPECT_NEAR(seen_offset(1 - L, 0.1, n, Colour::white, s) - 0.1, 0.1 - w, 1e-12) << "L and 1 - L mirror";
      }
    }
  }
}

TEST(HatchOffsets, CombinedIsVerticalPlusWeightedDiagonal) {
  HatchSettings s;
  s.blend = Blend::sum;
  const Vec3 up45{std::sqrt(0.5), 0, std::sqrt(0.5)};
  // C + (dv - C) + k (dd - C) = 0.1 + 0.08 + 0.95 * 0.05 at L = 1 on a white layer.
  EXPECT_NEAR(hatch_offset(1.0, 0.1, up45, Colour::white, s), 0.1 + 0.08 + 0.95 * 0.05, 1e-15);
  s.diagonal = false;
  EXPECT_NEAR(hatch_offset(1.0, 0.1, up45, Colour::white, s), 0.18, 1e-15);
  s.diagonal = true;
  s.vertical = false;
  EXPECT_NEAR(hatch_offset(1.0, 0.1, up45, Colour::white, s), 0.1 + 0.95 * 0.05, 1e-15);
}

TEST(HatchOffsets, LayerParity) {
  HatchSettings s;
  EXPECT_EQ(layer_colour(0, s), Colour::black);
  EXPECT_EQ(layer_colour(1, s), Colour::white);
  s.even_layers_black = false;
  EXPECT_EQ(layer_colour(0, s), Colour::white);
}

// Eq. 3: DESIGN.md's worked example, checked by hand both ways.
TEST(CornerOffset, WorkedExample) {
  const Vec2 d = corner_offset({0, 0}, {100, 50}, {200, 0}, 80, 50);
  EXPECT_NEAR(d[0], 33.54, 0.01);
  EXPECT_NEAR(d[1], -72.67, 0.01);
  // The moved point lies 80 from line AB and 50 from line BC, right of the travel A -> B -> C.
  const Vec2 p{100 + d[0], 50 + d[1]};
  auto distance_right = [](const Vec2& a, const Vec2& b, const Vec2& q) {
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    return ((q[0] - a[0]) * dy - (q[1] - a[1]) * dx) / std::hypot(dx, dy);
  };
  EXPECT_NEAR(distance_right({0, 0}, {100, 50}, p), 80, 1e-9);
  EXPECT_NEAR(distance_right({100, 50}, {200, 0}, p), 50, 1e-9);
}

// The 18 independent check values of ../shared/oracles/eq3_corner_offsets.tsv.
TEST(CornerOffset, MatchesTheOracle) {
  const std::string path = test::shared_data("../oracles/eq3_corner_offsets.tsv");
  HATCH3D_REQUIRE_SHARED(path);
  std::ifstream in(path);
  std::size_t cases = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("ax", 0) == 0) continue;
    std::istringstream row(line);
    double ax, ay, bx, by, cx, cy, dab, dbc, ex, ey;
    row >> ax >> ay >> bx >> by >> cx >> cy >> dab >> dbc >> ex >> ey;
    const Vec2 d = corner_offset({ax, ay}, {bx, by}, {cx, cy}, dab, dbc);
    EXPECT_NEAR(d[0], ex, 2.5) << line;
    EXPECT_NEAR(d[1], ey, 2.5) << line;
    ++cases;
  }
  EXPECT_EQ(cases, 18u);
}

// Collinear neighbours: the average of the two normal offsets.
TEST(CornerRules, CollinearCornerAverages) {
  // A square with an extra vertex in the middle of its bottom edge, whose two halves have
  // offsets 0.1 and 0.3: the middle vertex moves by 0.2 straight down.
  slice::Loop loop = square_loop(10);
  slice::OutlinePoint mid;
  mid.xy = {5, 0};
  loop.points.insert(loop.points.begin() + 1, mid);
  loop.segments.push_back({});
  HatchSettings s;
  s.sampling_mm = 100;  // no samples: only corners
  DisplaceStats stats;
  const auto d = displace_loop(loop, [](std::size_t i, double) { return i == 0 ? 0.1 : (i == 1 ? 0.3 : 0.1); }, s, stats);
  bool found = false;
  for (const Vec2& p : d.points) found |= std::abs(p[0] - 5) < 1e-12 && std::abs(p[1] + 0.2) < 1e-12;
  EXPECT_TRUE(found);
}

// Inward offsets at convex corners: the corner shortcuts and the samples it passes are dropped;
// the resolved outline is exactly the inset square.
TEST(CornerRules, ShortcutCornerDropsSamples) {
  HatchSettings s;
  DisplaceStats stats;
  const auto d = displace_loop(square_loop(10), [](std::size_t, double) { return -1.0; }, s, stats);
  EXPECT_EQ(stats.shortcut_corners, 4u);
  EXPECT_EQ(stats.bevelled_corners, 0u);
  EXPECT_GE(stats.dropped_samples, 4u * 2u * 9u);  // 0.1 mm steps within 1 mm of each corner, both sides
  EXPECT_NEAR(ring_area(d.points), 64.0, 1e-9);
}

// Outward offsets at a square's corners: the miter (d sqrt 2) exceeds b = 1.1 times d, so each
// corner is bevelled where the miter would leave 1.1 d: a cut triangle of legs d (1 - sqrt 0.21).
TEST(CornerRules, SharpOutwardCornerIsBevelled) {
  HatchSettings s;
  DisplaceStats stats;
  const auto d = displace_loop(square_loop(10), [](std::size_t, double) { return 1.0; }, s, stats);
  EXPECT_EQ(stats.bevelled_corners, 4u);
  EXPECT_EQ(stats.shortcut_corners, 0u);
  const double leg = 1 - std::sqrt(0.21);
  EXPECT_NEAR(ring_area(d.points), 144.0 - 4 * 0.5 * leg * leg, 1e-9);
  // With a bevel ratio above sqrt 2 the miter stays.
  s.bevel_ratio = 1.5;
  DisplaceStats miter;
  const auto m = displace_loop(square_loop(10), [](std::size_t, double) { return 1.0; }, s, miter);
  EXPECT_EQ(miter.bevelled_corners, 0u);
  EXPECT_NEAR(ring_area(m.points), 144.0, 1e-9);
}

// Samples every 0.1 mm with the leftover carried across vertices: a 10.05 mm square has
// 402 samples (floor(40.2 / 0.1) give or take one at the very end), not 4 * 100.
TEST(CornerRules, SamplingCarriesLeftoverAcrossVertices) {
  HatchSettings s;
  DisplaceStats stats;
  displace_loop(square_loop(10.05), [](std::size_t, double) { return 0.0; }, s, stats);
  EXPECT_NEAR(double(stats.samples), 40.2 / 0.1 - 1, 1.0);
}

// An inset deeper than the outline is wide turns the loop inside out: it is dropped, and counted.
// (Constant offsets of regions are polygon::offset: tests/test_geometry.cpp.)
TEST(CornerRules, CollapsedInsetIsDropped) {
  HatchSettings s;
  DisplaceStats stats;
  slice::Loop small = square_loop(1);
  EXPECT_TRUE(displace_loop(small, [](std::size_t, double) { return -0.6; }, s, stats).points.empty());
  EXPECT_EQ(stats.collapsed_loops, 1u);
}

// The plaque sample: its front face carries the camera image. Vertical faces get only eq. 1
// (nz = 0), so every offset lies in [C - a, C + a]; every resolved region is simple.
TEST(HatchLayers, PlaqueOffsetsStayInTheirBounds) {
  const auto m = mesh::load_mesh(test::project_data("samples/plaque/plaque.obj"));
  const auto tones = texture::prepare_tones(m);
  slice::SliceOptions so;
  const auto stack = slice::slice_mesh(m, so);
  HatchSettings s;
  const auto layers = hatch_layers(stack, pipeline::outline_tone(m, tones), s);
  ASSERT_EQ(layers.size(), stack.layers.size());
  double lo = 1, hi = -1;
  for (const auto& layer : layers) {
    EXPECT_EQ(layer.colour, layer_colour(layer.index, s));
    if (layer.stats.offsets_seen == 0) continue;
    lo = std::min(lo, layer.stats.min_offset);
    hi = std::max(hi, layer.stats.max_offset);
  }
  EXPECT_GE(lo, 0.1 - 0.08 - 1e-12);
  EXPECT_LE(hi, 0.1 + 0.08 + 1e-12);
  EXPECT_LT(lo, 0.05);  // the photo has dark and light parts
  EXPECT_GT(hi, 0.15);
  for (std::size_t k = 0; k < layers.size(); k += 37) {
    SCOPED_TRACE(k);
    ASSERT_EQ(layers[k].regions.size(), 1u);
    EXPECT_TRUE(rings_simple(layers[k].regions));
    // The hatched section differs from the 35 x 5 mm section by less than the offset bounds.
    const double area = region_area(layers[k].regions);
    EXPECT_GT(area, (35 + 2 * 0.02) * (5 + 2 * 0.02) - 0.5);
    EXPECT_LT(area, (35 + 2 * 0.18) * (5 + 2 * 0.18) + 0.5);
  }
}

// A uniformly light sphere must show its light layers on both hemispheres: every white layer
// sticks out beyond its black neighbours (and the other way round for a dark one). With eq. 2's
// signed nz the lower hemisphere came out inverted wherever the diagonal term outweighed the
// vertical one (the issue measured 27 of 399 pairs on a light sphere, all below the equator).
TEST(HatchLayers, UniformSpheresKeepTheirLayerOrderOnBothHemispheres) {
  const auto m = mesh::load_mesh(test::project_data("samples/sphere/sphere.obj"));
  const auto stack = slice::slice_mesh(m, slice::SliceOptions{});
  ASSERT_GT(stack.layers.size(), 250u);
  const double equator = 0.5 * (m.report.bbox_mm[0][2] + m.report.bbox_mm[1][2]);
  const tone::ToneMap map;  // the default filaments, luminance model
  struct Case {
    const char* name;
    double share;
  };
  for (const Case c : {Case{"light, luminance", map.white_share(0.78)}, Case{"dark, luminance", map.white_share(0.22)},
                       Case{"light, paper", 0.78}, Case{"dark, paper", 0.22}}) {
    SCOPED_TRACE(c.name);
    ASSERT_NE(c.share, 0.5);
    const bool light = c.share > 0.5;
    HatchSettings s;
    const auto layers =
        hatch_layers(stack, [&](const slice::OutlineSegment&, double) { return c.share; }, s);
    std::size_t below = 0, above = 0;
    for (std::size_t i = 0; i + 1 < layers.size(); ++i) {
      const HatchedLayer& a = layers[i];
      const HatchedLayer& b = layers[i + 1];
      if (a.stats.offsets_seen == 0 || b.stats.offsets_seen == 0) continue;
      const HatchedLayer& white = a.colour == Colour::white ? a : b;
      const HatchedLayer& black = a.colour == Colour::white ? b : a;
      ASSERT_NE(white.colour, black.colour);
      SCOPED_TRACE("layers " + std::to_string(a.index) + ", " + std::to_string(b.index) + " at z " + std::to_string(a.z));
      if (light) EXPECT_GT(white.stats.min_offset, black.stats.max_offset);
      else EXPECT_GT(black.stats.min_offset, white.stats.max_offset);
      ++(a.z < equator ? below : above);
    }
    EXPECT_GT(below, 120u);
    EXPECT_GT(above, 120u);
  }
}

TEST(HatchOffsets, AbsurdSettingsAreRefused) {
  HatchSettings s;
  s.bevel_ratio = 0.9;
  EXPECT_THROW(validate(s), InputError);
  s = HatchSettings{};
  s.sampling_mm = 0;
  EXPECT_THROW(validate(s), InputError);
  s = HatchSettings{};
  s.max_slope_deg = 90;
  EXPECT_THROW(validate(s), InputError);
}

}  // namespace
}  // namespace hatch3d::hatch

#include <filesystem>
#include <set>

namespace hatch3d::hatch {
namespace {

// Every model of ../shared/data that loads and slices, scaled to 10 mm high, hatched on every
// layer: the resolved regions are simple, holes lie in their outers (exact checks). The broken
// files of degenerate/ are only counted (the resolution splits boundaries at repeated vertices,
// so none is expected; the count is printed).
TEST(HatchLayers, EverySharedModelHatchesCleanly) {
  const std::string root = test::shared_data("");
  HATCH3D_REQUIRE_SHARED(root);
  const std::vector<std::string> files = test::shared_mesh_files();
  std::size_t hatched = 0, layers_checked = 0, degenerate_unclean = 0;
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    mesh::LoadOptions fast;
    fast.check_self_intersections = false;
    double height = 0;
    try {
      const auto probe = mesh::load_mesh(path, fast);
      height = probe.report.bbox_mm[1][2] - probe.report.bbox_mm[0][2];
    } catch (const InputError&) {
      continue;
    }
    if (!(height > 0)) continue;
    mesh::LoadOptions o;
    o.scale = 10.0 / height;
    const auto m = mesh::load_mesh(path, o);
    const auto tones = texture::prepare_tones(m);
    const auto stack = slice::slice_mesh(m);
    HatchSettings s;
    const auto layers = hatch_layers(stack, pipeline::outline_tone(m, tones), s);
    const bool broken_file = path.find("/degenerate/") != std::string::npos;
    for (const auto& layer : layers) {
      if (layer.regions.empty()) continue;
      ++layers_checked;
      if (!rings_simple(layer.regions)) {
        if (broken_file) {
          ++degenerate_unclean;
          continue;
        }
        ADD_FAILURE() << "layer " << layer.index << " has a ring that is not simple";
        break;
      }
      for (const Region& r : layer.regions) {
        EXPECT_GT(ring_area(r.outer), 0);
        for (const auto& h : r.holes) EXPECT_LT(ring_area(h), 0);
      }
    }
    ++hatched;
  }
  EXPECT_GT(hatched, 35u);
  std::printf("  %zu models hatched, %zu layers checked, %zu layers of degenerate/ files not simple\n", hatched,
              layers_checked, degenerate_unclean);
}

}  // namespace
}  // namespace hatch3d::hatch

namespace hatch3d::hatch {
namespace {

// ../shared/oracles/eq3_near_collinear.tsv: where eq. 3's miter grows without bound the corner
// moves by the average of the two normal offsets, as the reference implementation does.
TEST(CornerRules, NearlyStraightCornersAverageLikeTheReference) {
  const std::string path = test::shared_data("../oracles/eq3_near_collinear.tsv");
  HATCH3D_REQUIRE_SHARED(path);
  std::ifstream in(path);
  std::size_t cases = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("ax", 0) == 0) continue;
    std::istringstream row(line);
    double ax, ay, bx, by, cx, cy, dab, dbc, rx, ry;
    row >> ax >> ay >> bx >> by >> cx >> cy >> dab >> dbc >> rx >> ry;
    // The triangle A, B, C (either orientation) with B's two segments offset by d_ab and d_bc.
    slice::Loop loop;
    for (const Vec2& p : {Vec2{ax, ay}, Vec2{bx, by}, Vec2{cx, cy}}) {
      slice::OutlinePoint q;
      q.xy = p;
      loop.points.push_back(q);
      loop.segments.push_back({});
    }
    HatchSettings s;
    s.sampling_mm = 1000;  // corners only
    DisplaceStats stats;
    const auto d = displace_loop(loop, [&](std::size_t i, double) { return i == 0 ? dab : (i == 1 ? dbc : 0.0); }, s, stats);
    // The first point labelled with segment 1 is B's corner.
    std::size_t k = 0;
    while (k < d.points.size() && d.segment[k] != 1) ++k;
    ASSERT_LT(k, d.points.size()) << line;
    EXPECT_TRUE(std::isfinite(d.points[k][0]) && std::isfinite(d.points[k][1])) << line;
    EXPECT_NEAR(d.points[k][0] - bx, rx, 2.5) << line;
    EXPECT_NEAR(d.points[k][1] - by, ry, 2.5) << line;
    ++cases;
  }
  EXPECT_EQ(cases, 9u);
}

}  // namespace
}  // namespace hatch3d::hatch

namespace hatch3d::hatch {
namespace {

constexpr double kTestPi = 3.14159265358979323846;

// Eq. 3 split into miter and slide has no cancellation: two normals that differ by rounding
// give the plain normal offset, not a corner thrown along the outline.
TEST(CornerShift, NearlyEqualNormalsGiveTheNormalOffset) {
  const Vec2 n{0.6, -0.8};
  const Vec2 m{0.6 + 1e-16, -0.8};
  const CornerShift s = corner_shift(n, m, -0.175, -0.175);
  EXPECT_NEAR(s.miter[0], -0.175 * 0.6, 1e-12);
  EXPECT_NEAR(s.miter[1], 0.175 * 0.8, 1e-12);
  EXPECT_EQ(s.slide[0], 0.0);
  EXPECT_EQ(s.slide[1], 0.0);
  // Different offsets slide along the outline, by 2 h / angle for a small angle.
  const double angle = 1e-3;
  const Vec2 r{std::cos(angle), std::sin(angle)};
  const CornerShift t = corner_shift({1, 0}, r, 0.18, 0.02);
  EXPECT_NEAR(std::hypot(t.slide[0], t.slide[1]), 2 * 0.08 / angle, 1e-3 * 2 * 0.08 / angle);
  EXPECT_NEAR(std::hypot(t.miter[0], t.miter[1]), 0.1, 1e-6);
}

// A fine circle (0.13 mm segments) whose offsets jump between 0.18 and 0.02 mm in blocks, as at
// the edges of a texture's stripes: eq. 3 would slide those nearly straight corners by up to
// 2 h / angle = 20 mm; the corner takes the mean offset instead, and no point leaves the band
// between the two offsets.
TEST(CornerRules, OffsetJumpsOnAFineOutlineMakeNoSpikes) {
  const double R = 20;
  const int N = 1000;
  slice::Loop loop;
  for (int i = 0; i < N; ++i) {
    slice::OutlinePoint q;
    q.xy = {R * std::cos(2 * kTestPi * i / N), R * std::sin(2 * kTestPi * i / N)};
    loop.points.push_back(q);
    loop.segments.push_back({});
  }
  HatchSettings s;
  DisplaceStats stats;
  const auto d = displace_loop(loop, [](std::size_t i, double) { return (i / 37) % 2 ? 0.18 : 0.02; }, s, stats);
  ASSERT_FALSE(d.points.empty());
  const double apothem = R * std::cos(kTestPi / N);
  for (const Vec2& p : d.points) {
    const double r = std::hypot(p[0], p[1]);
    EXPECT_GE(r, apothem + 0.02 - 1e-9);
    EXPECT_LE(r, R + 0.18 * s.bevel_ratio + 1e-9);
  }
  EXPECT_GT(stats.mean_offset_corners, 0u);
  // The resolved outline keeps to the band too: one ring, no loose islands.
  std::vector<polygon::Ring> rings(1);
  rings[0].points = d.points;
  rings[0].ids = d.segment;
  const auto resolved = polygon::resolve_positive_winding(rings, nullptr);
  EXPECT_EQ(resolved.size(), 1u);
}

}  // namespace
}  // namespace hatch3d::hatch
