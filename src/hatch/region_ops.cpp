// SPDX-License-Identifier: GPL-3.0-or-later
// Resolved rings into regions with holes, and region arithmetic (intersection of several sets,
// difference) through the exact winding-number resolution of the polygon stage.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>

#include "hatch/displace.h"
#include "polygon/polygon.h"

namespace hatch3d::hatch {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Exact winding number of a ring around p (CGAL's orientation predicate).
int winding(const std::vector<Vec2>& ring, const Vec2& p) {
  int w = 0;
  const K::Point_2 q(p[0], p[1]);
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    if (a[1] <= p[1] && b[1] > p[1]) {
      if (CGAL::orientation(K::Point_2(a[0], a[1]), K::Point_2(b[0], b[1]), q) == CGAL::LEFT_TURN) ++w;
    } else if (b[1] <= p[1] && a[1] > p[1]) {
      if (CGAL::orientation(K::Point_2(a[0], a[1]), K::Point_2(b[0], b[1]), q) == CGAL::RIGHT_TURN) --w;
    }
  }
  return w;
}

// Resolved rings (simple, non-crossing, inside on the left) into regions: each clockwise ring
// is a hole of the smallest counter-clockwise ring around it.
}  // namespace

std::vector<Region> nest_rings(const std::vector<polygon::Ring>& rings) {
  std::vector<std::size_t> outers;
  std::vector<double> area(rings.size());
  for (std::size_t i = 0; i < rings.size(); ++i) {
    area[i] = polygon::signed_area(rings[i]);
    if (area[i] > 0) outers.push_back(i);
  }
  std::sort(outers.begin(), outers.end(), [&area](std::size_t a, std::size_t b) { return area[a] < area[b]; });
  // Bounding boxes first: a hole lies inside its outer, so its box lies inside the outer's
  // (exact comparisons). Without this a layer of many islands tested every hole against all.
  struct Box {
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    explicit Box(const std::vector<Vec2>& points) {
      for (const Vec2& p : points) {
        x0 = std::min(x0, p[0]), y0 = std::min(y0, p[1]);
        x1 = std::max(x1, p[0]), y1 = std::max(y1, p[1]);
      }
    }
    bool contains(const Box& b) const { return x0 <= b.x0 && y0 <= b.y0 && b.x1 <= x1 && b.y1 <= y1; }
  };
  std::vector<Region> regions(outers.size());
  std::vector<Box> outer_box;
  outer_box.reserve(outers.size());
  for (std::size_t k = 0; k < outers.size(); ++k) {
    regions[k].outer = rings[outers[k]].points;
    outer_box.emplace_back(regions[k].outer);
  }
  for (std::size_t i = 0; i < rings.size(); ++i) {
    if (area[i] > 0) continue;
    const Box hole_box(rings[i].points);
    for (std::size_t k = 0; k < outers.size(); ++k) {
      if (!outer_box[k].contains(hole_box)) continue;
      // A vertex of the hole that is not on the outer decides (rings do not cross).
      int w = 0;
      for (const Vec2& p : rings[i].points) {
        w = winding(regions[k].outer, p);
        if (w != 0) break;
      }
      if (w != 0) {
        regions[k].holes.push_back(rings[i].points);
        break;
      }
    }
  }
  return regions;
}

namespace {

void add_rings(const std::vector<Region>& regions, bool reverse, std::vector<polygon::Ring>& rings) {
  auto add = [&](const std::vector<Vec2>& points) {
    if (points.size() < 3) return;
    polygon::Ring ring;
    ring.points = points;
    if (reverse) std::reverse(ring.points.begin(), ring.points.end());
    ring.ids.assign(points.size(), 0);
    rings.push_back(std::move(ring));
  };
  for (const Region& r : regions) {
    add(r.outer);
    for (const auto& hole : r.holes) add(hole);
  }
}

bool same(const std::vector<Region>& a, const std::vector<Region>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].outer != b[i].outer || a[i].holes != b[i].holes) return false;
  }
  return true;
}

}  // namespace

// Identical sets are common (the layers of a prism printed without hatching) and are the
// resolver's hardest case (every edge overlaps another): they are answered without it.
std::vector<Region> covered_by_all(const std::vector<const std::vector<Region>*>& sets) {
  if (sets.empty()) return {};
  std::vector<const std::vector<Region>*> distinct;
  for (const auto* set : sets) {
    if (set->empty()) return {};
    bool repeated = false;
    for (const auto* d : distinct) repeated = repeated || same(*d, *set);
    if (!repeated) distinct.push_back(set);
  }
  if (distinct.size() == 1) return *distinct.front();
  std::vector<polygon::Ring> rings;
  for (const auto* set : distinct) add_rings(*set, false, rings);
  return nest_rings(polygon::resolve_winding_at_least(rings, static_cast<int>(distinct.size())));
}

std::vector<Region> subtract_regions(const std::vector<Region>& a, const std::vector<Region>& b) {
  if (a.empty() || b.empty()) return a;
  if (same(a, b)) return {};
  std::vector<polygon::Ring> rings;
  add_rings(a, false, rings);
  add_rings(b, true, rings);
  return nest_rings(polygon::resolve_positive_winding(rings));
}

std::vector<Region> unite_regions(const std::vector<Region>& a, const std::vector<Region>& b) {
  if (b.empty() || same(a, b)) return a;
  if (a.empty()) return b;
  std::vector<polygon::Ring> rings;
  add_rings(a, false, rings);
  add_rings(b, false, rings);
  return nest_rings(polygon::resolve_positive_winding(rings));
}

}  // namespace hatch3d::hatch
