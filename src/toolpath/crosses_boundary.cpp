// SPDX-License-Identifier: GPL-3.0-or-later
// Whether a straight travel meets any boundary of the regions: crossing, touching a vertex or
// running along an edge all count (the nozzle would pass over the outline). Exact: the geometry
// kernel's segments_meet (polygon.h), so a travel grazing a vertex is never misjudged by rounding.
//
// One query scans every edge (a box test first); callers with many queries on one region set
// build a geometry::BoundaryIndex instead, as connect_lines and order_paths do.
#include "polygon/polygon.h"
#include "toolpath/toolpath.h"

namespace hatch3d::toolpath {

bool crosses_boundary(const std::vector<polygon::Region>& regions, const Vec2& a, const Vec2& b) {
  auto ring_meets = [&](const std::vector<Vec2>& ring) {
    const std::size_t n = ring.size();
    if (n < 2) return false;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& c = ring[i];
      const Vec2& d = ring[(i + 1) % n];
      if (c == d || polygon::boxes_disjoint(a, b, c, d)) continue;
      if (polygon::segments_meet(a, b, c, d)) return true;
    }
    return false;
  };
  for (const polygon::Region& region : regions) {
    if (ring_meets(region.outer)) return true;
    for (const auto& hole : region.holes) {
      if (ring_meets(hole)) return true;
    }
  }
  return false;
}

}  // namespace hatch3d::toolpath
