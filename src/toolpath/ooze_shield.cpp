// SPDX-License-Identifier: GPL-3.0-or-later
// Ooze shields as support functions: a convex shape K is h_K(u) = max over K of x·u, sampled
// in kDirections directions. Growing by r adds r, the hull of a union is the maximum, so the
// top-down rule "contain this layer grown by d, and the shield above shrunk by h·tan(angle)"
// (the shield above then stands on this one, overhanging at most the angle) is a maximum per
// direction. The ring is the intersection of the half-planes x·u <= h(u), taken as the hull of
// consecutive lines' crossings (a redundant half-plane can only make it larger).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "toolpath/toolpath.h"

namespace hatch3d::toolpath {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
constexpr std::size_t kDirections = 256;  // 1.4 degrees apart: at 50 mm the ring is 0.4 mm out at most

std::array<Vec2, kDirections> directions() {
  std::array<Vec2, kDirections> u{};
  for (std::size_t i = 0; i < kDirections; ++i) {
    const double a = 2 * M_PI * static_cast<double>(i) / kDirections;
    u[i] = {std::cos(a), std::sin(a)};
  }
  return u;
}

}  // namespace

std::vector<Vec2> convex_hull(const std::vector<Vec2>& points) {
  std::vector<K::Point_2> in, out;
  in.reserve(points.size());
  for (const Vec2& p : points) in.emplace_back(p[0], p[1]);
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));  // counter-clockwise, exact predicates
  std::vector<Vec2> hull;
  hull.reserve(out.size());
  for (const auto& p : out) hull.push_back({p.x(), p.y()});
  return hull;
}

OozeShields ooze_shields(const std::vector<std::vector<Vec2>>& layer_points,
                                            const std::vector<double>& layer_heights, const ToolpathSettings& settings) {
  const std::size_t n = layer_points.size();
  if (layer_heights.size() != n) throw std::invalid_argument("ooze_shields: one height per layer");
  static const std::array<Vec2, kDirections> u = directions();
  const double d = settings.ooze_shield_distance;
  const double slope = std::tan(settings.ooze_shield_angle_deg * M_PI / 180);
  std::vector<std::vector<Vec2>> rings(n);
  std::array<double, kDirections> above{};
  bool have_above = false;
  for (std::size_t i = n; i-- > 0;) {
    std::array<double, kDirections> h;
    h.fill(-INFINITY);
    for (const Vec2& p : convex_hull(layer_points[i])) {
      for (std::size_t k = 0; k < kDirections; ++k) h[k] = std::max(h[k], p[0] * u[k][0] + p[1] * u[k][1] + d);
    }
    const bool here = !layer_points[i].empty();
    if (have_above) {
      // The shield above rests on this layer's: its wall leans in by at most h·tan(angle).
      const double shrink = layer_heights[i + 1] * slope;
      for (std::size_t k = 0; k < kDirections; ++k) h[k] = std::max(h[k], above[k] - shrink);
    }
    if (!here && !have_above) continue;  // nothing at or above this layer yet
    above = h;
    have_above = true;
    std::vector<Vec2> corners;
    corners.reserve(kDirections);
    for (std::size_t k = 0; k < kDirections; ++k) {
      const Vec2& a = u[k];
      const Vec2& b = u[(k + 1) % kDirections];
      const double det = a[0] * b[1] - a[1] * b[0];
      corners.push_back({(h[k] * b[1] - a[1] * h[(k + 1) % kDirections]) / det,
                         (a[0] * h[(k + 1) % kDirections] - h[k] * b[0]) / det});
    }
    rings[i] = convex_hull(corners);
  }
  return rings;
}

}  // namespace hatch3d::toolpath
