// SPDX-License-Identifier: GPL-3.0-or-later
// The skin rule (toolpath/internal/areas.h) on stacks whose outlines change from layer to layer:
// a point of a layer's inner area is skin unless every layer within the skin thickness above,
// and every one below, covers it. The areas the stage gives are checked against Clipper (an
// independent integer engine) computing inner - (L1 n ... n Lk) for each side directly.
#include <gtest/gtest.h>

#include <clipper.hpp>

#include <cmath>

#include "hatched_prism.h"
#include "toolpath/internal/areas.h"
#include "toolpath/toolpath.h"

namespace hatch3d::toolpath {
namespace {

using test::stack;
constexpr double kPi = 3.14159265358979323846;
constexpr double kScale = 1 << 20;  // Clipper's integer units per mm

std::vector<Vec2> circle(double cx, double cy, double r, int sides, bool clockwise = false) {
  std::vector<Vec2> ring;
  for (int k = 0; k < sides; ++k) {
    const double t = 2 * kPi * (clockwise ? -k : k) / sides;
    ring.push_back({cx + r * std::cos(t), cy + r * std::sin(t)});
  }
  return ring;
}

ClipperLib::Paths paths_of(const std::vector<polygon::Region>& regions) {
  ClipperLib::Paths out;
  auto add = [&](const std::vector<Vec2>& ring) {
    ClipperLib::Path p;
    for (const Vec2& v : ring) p.emplace_back(std::llround(v[0] * kScale), std::llround(v[1] * kScale));
    out.push_back(p);
  };
  for (const auto& r : regions) {
    add(r.outer);
    for (const auto& h : r.holes) add(h);
  }
  return out;
}

ClipperLib::Paths clip(const ClipperLib::Paths& a, const ClipperLib::Paths& b, ClipperLib::ClipType type) {
  ClipperLib::Clipper c;
  c.AddPaths(a, ClipperLib::ptSubject, true);
  c.AddPaths(b, ClipperLib::ptClip, true);
  ClipperLib::Paths out;
  c.Execute(type, out, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return out;
}

double area_of(const ClipperLib::Paths& paths) {
  double a = 0;
  for (const auto& p : paths) a += ClipperLib::Area(p);
  return a / (kScale * kScale);
}

double area_of(const std::vector<polygon::Region>& regions) { return area_of(paths_of(regions)); }

double perimeter_of(const std::vector<polygon::Region>& regions) {
  double sum = 0;
  auto add = [&](const std::vector<Vec2>& ring) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2 &a = ring[i], &b = ring[(i + 1) % ring.size()];
      sum += std::hypot(b[0] - a[0], b[1] - a[1]);
    }
  };
  for (const auto& r : regions) {
    add(r.outer);
    for (const auto& h : r.holes) add(h);
  }
  return sum;
}

// Per layer: the skin the rule asks for (Clipper), against the stage's skin, hatched top and
// hatched bottom (disjoint by construction, so their areas add up).
void expect_skin_by_the_rule(const std::vector<hatch::HatchedLayer>& layers, const ToolpathSettings& s, const char* name) {
  const std::vector<LayerAreas> areas = layer_areas(layers, s);
  const std::size_t n = layers.size();
  const std::size_t up = static_cast<std::size_t>(std::ceil(s.top_skin_thickness / 0.1 - 1e-9));
  const std::size_t down = static_cast<std::size_t>(std::ceil(s.bottom_skin_thickness / 0.1 - 1e-9));
  std::size_t layers_with_skin = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const LayerAreas& a = areas[i];
    if (a.inner.empty()) continue;
    const ClipperLib::Paths inner = paths_of(a.inner);
    // inner - (L1 n ... n Lk): all of inner where the stack has fewer than k layers that side.
    auto exposed = [&](std::size_t count, bool above) {
      if (above ? i + count >= n : i < count) return inner;
      ClipperLib::Paths common = paths_of(layers[above ? i + 1 : i - 1].regions);
      for (std::size_t j = 2; j <= count; ++j) common = clip(common, paths_of(layers[above ? i + j : i - j].regions), ClipperLib::ctIntersection);
      return clip(inner, common, ClipperLib::ctDifference);
    };
    const ClipperLib::Paths top = exposed(up, true), bottom = exposed(down, false);
    const double expected = area_of(clip(top, bottom, ClipperLib::ctUnion));
    const double got = area_of(a.skin) + area_of(a.hatched_top) + area_of(a.hatched_bottom);
    // Clipper rounds every vertex and crossing to its grid: about a perimeter's worth of half units.
    double perimeters = perimeter_of(a.inner);
    for (std::size_t j = (i >= down ? i - down : 0); j <= std::min(n - 1, i + up); ++j) perimeters += perimeter_of(layers[j].regions);
    EXPECT_NEAR(got, expected, 4 * perimeters / kScale + 1e-9) << name << ", layer " << i;
    layers_with_skin += expected > 1e-3;
  }
  // The stacks are made so that most layers have some skin (else the check above proves little).
  EXPECT_GT(layers_with_skin, n / 2) << name;
}

ToolpathSettings thick_skins() {
  ToolpathSettings s;
  s.prime_tower = false;
  s.skirt_loops = 0;
  s.top_skin_thickness = 1.0;  // 10 layers above
  s.bottom_skin_thickness = 0.7;
  return s;
}

// A dome: each layer's outline holds the next one's. The skin of a layer is set by the
// outline k layers up alone, which a rule keeping only the nearest outline, or the outermost
// one, gets wrong.
TEST(SkinRule, ADomeIsSkinnedByItsTopmostOutlineWithinTheThickness) {
  const auto layers = stack(40, [](std::size_t i) {
    return std::vector<hatch::Region>{{circle(0, 0, 12 - 0.22 * static_cast<double>(i), 96), {}}};
  });
  expect_skin_by_the_rule(layers, thick_skins(), "dome");
}

// Outlines that sway from side to side as they shrink: neighbours cross (neither holds the
// other), layers two apart are nested. Several outlines then decide a layer's skin together.
TEST(SkinRule, SwayingOutlinesThatCrossEachOtherAreSkinnedByAllOfThem) {
  const auto layers = stack(40, [](std::size_t i) {
    const double x = i % 2 == 0 ? 0.35 : -0.35, y = 0.2 * std::sin(0.9 * static_cast<double>(i));
    return std::vector<hatch::Region>{{circle(x, y, 11 - 0.12 * static_cast<double>(i), 80), {}}};
  });
  expect_skin_by_the_rule(layers, thick_skins(), "sway");
}

// A bulge and a waist (outlines that grow, then shrink, then grow), a hole that widens and a
// second island that comes and goes: nestings both ways, holes and islands in the tests.
TEST(SkinRule, BulgesHolesAndIslandsAreSkinnedByTheRule) {
  const auto layers = stack(48, [](std::size_t i) {
    const double t = static_cast<double>(i);
    const double r = 10 + 2.5 * std::sin(0.3 * t), hole = 2 + 0.09 * t;
    std::vector<hatch::Region> regions{{circle(0, 0, r, 90), {circle(0.3 * std::cos(0.5 * t), 0, hole, 40, true)}}};
    if (i % 16 < 9) regions.push_back({circle(20 + 0.1 * t, 0, 3 + 0.15 * static_cast<double>(i % 16), 48), {}});
    return regions;
  });
  expect_skin_by_the_rule(layers, thick_skins(), "bulge");
}

}  // namespace
}  // namespace hatch3d::toolpath
