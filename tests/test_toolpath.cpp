// SPDX-License-Identifier: GPL-3.0-or-later
// Layer plans on synthetic stacks whose answers can be worked out by hand: walls at their
// insets, skins where nothing covers, horizontal hatching widths and speeds from eq. 4-5,
// infill amounts, one tool per layer by colour, the prime tower first.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "core/error.h"
#include "hatched_prism.h"
#include "toolpath/toolpath.h"

namespace hatch3d::toolpath {
namespace {

constexpr double kPi = 3.14159265358979323846;

hatch::Region square(double cx, double cy, double side) {
  const double h = side / 2;
  return {{{cx - h, cy - h}, {cx + h, cy - h}, {cx + h, cy + h}, {cx - h, cy + h}}, {}};
}

using test::prism;

double ring_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 &u = p[i], &v = p[(i + 1) % p.size()];
    a += u[0] * v[1] - v[0] * u[1];
  }
  return a / 2;
}

double extruded_length(const LayerPlan& plan, Feature feature) {
  double length = 0;
  for (const Path& p : plan.paths) {
    if (p.feature != feature) continue;
    for (std::size_t k = 0; k < p.segment_count(); ++k) {
      const Vec2 &a = p.points[k], &b = p.points[(k + 1) % p.points.size()];
      if (p.width[k] > 0) length += std::hypot(b[0] - a[0], b[1] - a[1]);
    }
  }
  return length;
}

struct Joins {
  double total = 0, max = 0;
};

// Extruded length of the feature's segments that run along `angle_deg` (either way), and the
// lengths of the rest (the joins between lines).
std::pair<double, Joins> split_by_direction(const LayerPlan& plan, Feature feature, double angle_deg) {
  const double c = std::cos(angle_deg * kPi / 180), s = std::sin(angle_deg * kPi / 180);
  double along = 0;
  Joins joins;
  for (const Path& p : plan.paths) {
    if (p.feature != feature) continue;
    for (std::size_t k = 0; k < p.segment_count(); ++k) {
      const Vec2 &a = p.points[k], &b = p.points[(k + 1) % p.points.size()];
      const double dx = b[0] - a[0], dy = b[1] - a[1], length = std::hypot(dx, dy);
      if (length == 0 || p.width[k] == 0) continue;
      if (std::abs(dx * s - dy * c) <= 1e-9 * length) {
        along += length;
      } else {
        joins.total += length;
        joins.max = std::max(joins.max, length);
      }
    }
  }
  return {along, joins};
}

ToolpathSettings no_tower() {
  ToolpathSettings s;
  s.prime_tower = false;
  s.skirt_loops = 0;
  return s;
}

TEST(Toolpath, BeadAreaByHand) {
  // w >= h: pi (h/2)^2 + h (w - h); w < h: pi (w/2)^2.
  EXPECT_NEAR(bead_area(0.35, 0.1), kPi * 0.0025 + 0.1 * 0.25, 1e-15);
  EXPECT_NEAR(bead_area(0.05, 0.1), kPi * 0.000625, 1e-15);
  EXPECT_NEAR(bead_area(0.1, 0.1), kPi * 0.0025, 1e-15);  // both branches agree at w = h
  EXPECT_EQ(bead_area(0, 0.1), 0.0);
}

TEST(Toolpath, WallsAtTheirInsets) {
  const auto plans = plan_toolpaths(prism({square(0, 0, 20)}, 20), nullptr, no_tower());
  ASSERT_EQ(plans.size(), 20u);
  const LayerPlan& p = plans[10];
  std::vector<double> outer, inner;
  for (const Path& path : p.paths) {
    if (path.feature == Feature::wall_outer) outer.push_back(std::abs(ring_area(path.points)));
    if (path.feature == Feature::wall_inner) inner.push_back(std::abs(ring_area(path.points)));
    for (std::size_t k = 0; k < path.segment_count(); ++k) {
      EXPECT_TRUE(std::isfinite(path.width[k]) && std::isfinite(path.speed[k]));
      EXPECT_GT(path.speed[k], 0);
    }
  }
  ASSERT_EQ(outer.size(), 1u);
  ASSERT_EQ(inner.size(), 1u);
  // Centre lines half a line and one and a half lines inside the outline (square corners stay square).
  EXPECT_NEAR(outer[0], (20 - 0.35) * (20 - 0.35), 1e-6);
  EXPECT_NEAR(inner[0], (20 - 3 * 0.35) * (20 - 3 * 0.35), 1e-6);
  for (const Path& path : p.paths) {
    if (path.feature == Feature::wall_outer) {
      EXPECT_DOUBLE_EQ(path.speed[0], 15.0);  // the paper's outer wall speed
    }
  }
}

TEST(Toolpath, SkinOnlyNearTopAndBottomInfillBetween) {
  const auto plans = plan_toolpaths(prism({square(0, 0, 20)}, 40), nullptr, no_tower());
  // 0.6 mm of skin = 6 layers at each end; the middle layers are infill only.
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const bool skin_expected = i < 6 || i >= 34;
    EXPECT_EQ(extruded_length(plans[i], Feature::skin) + extruded_length(plans[i], Feature::top_skin) > 0, skin_expected)
        << "layer " << i;
    EXPECT_EQ(extruded_length(plans[i], Feature::fill) > 0, !skin_expected) << "layer " << i;
  }
  // Dense skin fills the inner area: length x line width ~ area inside the walls.
  // Line ends lie 0.85 of a line inside the inner wall's centre line (0.5 + 1 lines in): they
  // overlap the wall by 15 % of a line.
  const double side = 20 - 2 * (0.5 + 1 + 0.85) * 0.35, inner = side * side;
  // Dense skin: the pieces along the skin direction, times the line width, fill that area; the
  // joins between neighbouring lines run along the border and are at most 2 spacings long.
  const auto [skin_lines, skin_joins] = split_by_direction(plans[36], Feature::skin, 45);
  EXPECT_NEAR(skin_lines * 0.35, inner, 0.01 * inner);
  EXPECT_LE(skin_joins.max, 2 * 0.35 + 1e-9);
  // 10 % lines infill: lines 3.5 mm apart.
  const auto [fill_lines, fill_joins] = split_by_direction(plans[20], Feature::fill, 45);
  EXPECT_NEAR(fill_lines * 0.35, 0.1 * inner, 0.02 * inner);
  EXPECT_LE(fill_joins.max, 2 * 3.5 + 1e-9);
}

TEST(Toolpath, HorizontalHatchingWidthsAndSpeedsFromLightness) {
  ToolpathSettings s = no_tower();
  s.max_deviation = 0;  // the samples themselves (simplified, the equal ones of a flat tone merge)
  const double L = 0.25;
  const SkinLightness grey = [L](double, double, double, bool) { return std::optional<double>(L); };
  const auto plans = plan_toolpaths(prism({square(0, 0, 20)}, 12), grey, s);
  for (const std::size_t i : {std::size_t{0}, std::size_t{11}}) {  // bottom (black) and top (white) layers
    const LayerPlan& p = plans[i];
    const bool white = p.colour == hatch::Colour::white;
    const double w = (white ? L : 1 - L) * s.hatch_line_distance;  // eq. 4
    const double v = std::clamp(s.hatch_flow / bead_area(w, 0.1), s.min_speed, s.max_speed);  // eq. 5
    std::size_t hatched = 0;
    for (const Path& path : p.paths) {
      if (path.feature != Feature::skin && path.feature != Feature::top_skin) continue;
      // The top's hatched skin is a feature of its own (viewers' "Top solid infill"), the bottom's is skin.
      EXPECT_EQ(path.feature, i == 11 ? Feature::top_skin : Feature::skin) << "layer " << i;
      for (std::size_t k = 0; k < path.segment_count(); ++k) {
        if (std::abs(path.width[k] - w) > 1e-12) continue;
        ++hatched;
        EXPECT_NEAR(path.speed[k], v, 1e-9);
        const Vec2 &a = path.points[k], &b = path.points[k + 1];
        EXPECT_LE(std::hypot(b[0] - a[0], b[1] - a[1]), s.hatch_sampling + 1e-9);
      }
    }
    EXPECT_GT(hatched, 100u) << "layer " << i;
    EXPECT_EQ(p.stats.hatched_skin_segments, hatched) << "layer " << i;
  }
  // The layers next to the hatched ones are dense skin (lines one line width apart), not hatched.
  EXPECT_EQ(plans[1].stats.hatched_skin_segments, 0u);
  EXPECT_EQ(plans[10].stats.hatched_skin_segments, 0u);
  EXPECT_GT(extruded_length(plans[10], Feature::skin), 0);
}

TEST(Toolpath, SpeedsBeyondTheMachineLimitsAreClampedAndCounted) {
  ToolpathSettings s = no_tower();
  s.max_speed = 30;
  // White top layer, L = 0.05: w = 0.035 mm, A = pi w^2/4 ~ 0.00096 mm^2, v = c / A ~ 909 mm/s > 30.
  const SkinLightness dark = [](double, double, double, bool) { return std::optional<double>(0.05); };
  const auto plans = plan_toolpaths(prism({square(0, 0, 10)}, 12), dark, s);
  const LayerPlan& top = plans[11];
  ASSERT_EQ(top.colour, hatch::Colour::white);
  EXPECT_GT(top.stats.clamped_segments, 0u);
  EXPECT_EQ(top.stats.clamped_segments, top.stats.hatched_skin_segments);
  for (const Path& path : top.paths)
    for (double v : path.speed) EXPECT_LE(v, 30.0);
}

TEST(Toolpath, OneToolPerLayerByColourAndTheTowerFirst) {
  ToolpathSettings s;
  s.prime_tower_x = 30;
  s.prime_tower_y = 0;
  s.black_extruder = 1;
  s.white_extruder = 0;
  const auto plans = plan_toolpaths(prism({square(0, 0, 10)}, 8), nullptr, s);
  for (const LayerPlan& p : plans) {
    EXPECT_EQ(p.extruder, p.colour == hatch::Colour::black ? 1 : 0);
    ASSERT_FALSE(p.paths.empty());
    EXPECT_EQ(p.paths.front().feature, Feature::prime_tower) << "layer " << p.index;
    EXPECT_NEAR(p.z, 0.1 * static_cast<double>(p.index + 1), 1e-12);
    // Tower inside its square.
    for (const Path& path : p.paths) {
      if (path.feature != Feature::prime_tower) continue;
      for (const Vec2& q : path.points) {
        EXPECT_LE(std::abs(q[0] - 30), 7.5);
        EXPECT_LE(std::abs(q[1]), 7.5);
      }
    }
  }
  std::size_t skirt_layers = 0;
  for (const LayerPlan& p : plans) skirt_layers += extruded_length(p, Feature::skirt) > 0 ? 1 : 0;
  EXPECT_EQ(skirt_layers, 1u);
  EXPECT_GT(extruded_length(plans[0], Feature::skirt), 2 * (10 + 15 + 30));
}

TEST(Toolpath, EveryPathStaysInsideTheOutline) {
  // An L shape with a hole: nothing may be printed outside the outline.
  hatch::Region l{{{0, 0}, {20, 0}, {20, 8}, {8, 8}, {8, 20}, {0, 20}}, {{{2, 2}, {2, 5}, {5, 5}, {5, 2}}}};
  const auto plans = plan_toolpaths(prism({l}, 14), nullptr, no_tower());
  for (const LayerPlan& p : plans)
    for (const Path& path : p.paths)
      for (const Vec2& q : path.points) {
        const bool in_l = (q[0] >= 0 && q[0] <= 20 && q[1] >= 0 && q[1] <= 8) || (q[0] >= 0 && q[0] <= 8 && q[1] >= 0 && q[1] <= 20);
        const bool in_hole = q[0] > 2 && q[0] < 5 && q[1] > 2 && q[1] < 5;
        EXPECT_TRUE(in_l && !in_hole) << "layer " << p.index << " (" << q[0] << ", " << q[1] << ")";
      }
}

// A regular n-gon of circumradius r, counter-clockwise, with one more vertex on every edge at
// parameter t: the outline of a faceted cylinder sliced at some height, whose side quads are
// split by diagonals that the plane crosses at a point moving with the height.
hatch::Region faceted_circle(double r, std::size_t n, double t) {
  hatch::Region c;
  auto corner = [&](std::size_t k) {
    const double a = 2 * kPi * static_cast<double>(k % n) / static_cast<double>(n);
    return Vec2{r * std::cos(a), r * std::sin(a)};
  };
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 p = corner(k), q = corner(k + 1);
    c.outer.push_back(p);
    c.outer.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
  }
  return c;
}

TEST(Toolpath, OutlinesOnTheSameFacetsAreSkinnedByTheRule) {
  // Each layer's outline runs along the same 360 facets as its neighbours' but with its own
  // vertices on them (as the slices of an STL cylinder do): nearly every edge overlaps edges of
  // the other layers. The skin rule once intersected the six layers above (and below) in one
  // resolution, the polygon resolver's slowest case (a sweep: the 250 layers of
  // prusa_cylinder.stl, 20 s of toolpaths); now it is a union of differences of the layer's
  // inner area, which lies walls inside and meets none of them: the same set, 14 times faster
  // (measured once by hand; speed is for benchmarks, not for a unit test).
  std::vector<hatch::HatchedLayer> layers = prism({}, 40);
  for (std::size_t i = 0; i < layers.size(); ++i)
    layers[i].regions = {faceted_circle(14, 360, static_cast<double>(i + 1) / static_cast<double>(layers.size() + 2))};
  const auto plans = plan_toolpaths(layers, nullptr, no_tower());
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const bool skin_expected = i < 6 || i >= 34;
    EXPECT_EQ(extruded_length(plans[i], Feature::skin) + extruded_length(plans[i], Feature::top_skin) > 0, skin_expected)
        << "layer " << i;
    EXPECT_EQ(extruded_length(plans[i], Feature::fill) > 0, !skin_expected) << "layer " << i;
  }
  // Under the top (hatched) layer, dense skin fills the inner area.
  const double r = 14 * std::cos(kPi / 360) - (0.5 + 1 + 0.85) * 0.35;
  EXPECT_NEAR(extruded_length(plans[37], Feature::skin) * 0.35, kPi * r * r, 0.02 * kPi * r * r);
}

// Signed distance from q to the boundary of a convex counter-clockwise ring: positive inside.
double inside_distance(const std::vector<Vec2>& ring, const Vec2& q) {
  double d = INFINITY;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Vec2 &a = ring[k], &b = ring[(k + 1) % ring.size()];
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    d = std::min(d, ((b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])) / len);
  }
  return d;
}

TEST(Toolpath, OozeShieldHoldsEveryLayerAndStandsOnItself) {
  // A sphere of radius 10 as circles every 0.1 mm: the shield of each layer keeps its distance
  // from that layer's outline, and leans in no more than the angle allows from the one below.
  ToolpathSettings s;
  s.ooze_shield = true;
  s.ooze_shield_distance = 2;
  s.ooze_shield_angle_deg = 60;
  const std::size_t n = 200;
  std::vector<std::vector<Vec2>> points(n + 20);  // 20 empty layers on top: no shield there
  std::vector<double> heights(n + 20, 0.1);
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 0.1 * (static_cast<double>(i) + 0.5) - 10;
    const double r = std::sqrt(100 - z * z);
    for (int k = 0; k < 90; ++k) points[i].push_back({3 + r * std::cos(2 * kPi * k / 90), -1 + r * std::sin(2 * kPi * k / 90)});
  }
  const OozeShields shields = ooze_shields(points, heights, s);
  ASSERT_EQ(shields.size(), n + 20);
  const double lean = 0.1 * std::tan(60 * kPi / 180);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_GE(shields[i].size(), 3u) << i;
    EXPECT_GT(ring_area(shields[i]), 0) << "counter-clockwise";
    double nearest = INFINITY;
    for (const Vec2& p : points[i]) nearest = std::min(nearest, inside_distance(shields[i], p));
    EXPECT_GE(nearest, 2 - 1e-9) << "layer " << i;
    if (i + 1 < n) {
      double out = 0;  // how far the shield above sticks out of this one
      for (const Vec2& q : shields[i + 1]) out = std::max(out, -inside_distance(shields[i], q));
      EXPECT_LE(out, lean * 1.001 + 1e-9) << "layer " << i;
    }
  }
  // Below the equator the shield leans out from the small bottom circles toward the equator's
  // size, not wider: the bottom layer's shield is far smaller than a cylinder around the sphere.
  const double bottom_area = ring_area(shields[0]), equator_area = ring_area(shields[n / 2]);
  EXPECT_LT(bottom_area, 0.9 * equator_area);
  for (std::size_t i = n; i < n + 20; ++i) EXPECT_TRUE(shields[i].empty()) << i;
}

TEST(Toolpath, OozeShieldIsPrintedOnEveryLayerAroundThePart) {
  ToolpathSettings s = no_tower();
  s.ooze_shield = true;
  s.ooze_shield_distance = 3;
  s.skirt_loops = 1;
  s.skirt_distance = 2;
  const auto plans = plan_toolpaths(prism({square(0, 0, 10)}, 6), nullptr, s);
  for (const LayerPlan& p : plans) {
    const Path* shield = nullptr;
    for (const Path& path : p.paths)
      if (path.feature == Feature::ooze_shield) {
        EXPECT_EQ(shield, nullptr) << "one shield per layer";
        EXPECT_TRUE(path.closed);
        shield = &path;
      }
    ASSERT_NE(shield, nullptr) << "layer " << p.index;
    for (const Path& path : p.paths) {
      if (path.feature == Feature::skirt || path.feature == Feature::ooze_shield) continue;
      for (const Vec2& q : path.points) EXPECT_GE(inside_distance(shield->points, q), 3 - 1e-9) << "layer " << p.index;
    }
  }
  // The first layer's skirt goes around the shield (a square of 10 grown by 3: 248.3 mm^2), 2 mm
  // out plus half a line: 10^2 + 4·10·5.175 + π·5.175^2 = 391 mm^2.
  double skirt = 0;
  for (const Path& path : plans[0].paths)
    if (path.feature == Feature::skirt) skirt = std::max(skirt, ring_area(path.points));
  EXPECT_NEAR(skirt, 100 + 40 * 5.175 + kPi * 5.175 * 5.175, 2.0);
}

TEST(Toolpath, AbsurdSettingsAreRefused) {
  ToolpathSettings s;
  s.line_width = -1;
  EXPECT_THROW(plan_toolpaths(prism({square(0, 0, 10)}, 2), nullptr, s), InputError);
  s = ToolpathSettings();
  s.min_speed = 200;
  EXPECT_THROW(plan_toolpaths(prism({square(0, 0, 10)}, 2), nullptr, s), InputError);
  s = ToolpathSettings();
  s.infill_density = 1.5;
  EXPECT_THROW(plan_toolpaths(prism({square(0, 0, 10)}, 2), nullptr, s), InputError);
}

}  // namespace
}  // namespace hatch3d::toolpath
