// SPDX-License-Identifier: GPL-3.0-or-later
// Whether one region set holds another with no boundary contact (see geometry_boundary_index.h).
//
// Why the three conditions suffice: with no boundary point in common, each ring of either set
// lies wholly inside or wholly outside the other set's closure. If inner - outer had a point,
// that open set would have boundary points, each on inner's boundary (but every such ring lies
// inside outer, with a neighbourhood in outer: condition 2) or on outer's boundary inside inner
// (but every ring of outer lies outside inner: condition 3). Each condition is also necessary.
#include <algorithm>

#include "internal/geometry_boundary_index.h"
#include "polygon/polygon.h"

namespace hatch3d::toolpath::geometry {

bool covers_apart(const BoundaryIndex& outer_index, const std::vector<polygon::Region>& outer,
                  const std::vector<polygon::Region>& inner) {
  if (outer.empty() || inner.empty()) return false;
  auto rings_of = [](const std::vector<polygon::Region>& set, auto&& each) {
    for (const polygon::Region& r : set) {
      if (!each(r.outer)) return false;
      for (const auto& hole : r.holes)
        if (!each(hole)) return false;
    }
    return true;
  };
  // 2, the cheapest first: one vertex of every ring of inner lies inside outer.
  const bool inside = rings_of(inner, [&](const std::vector<Vec2>& ring) {
    if (ring.empty()) return true;
    const Location l = outer_index.locate(ring.front(), 0.0);
    return !l.on_boundary && l.region >= 0;
  });
  if (!inside) return false;
  // 3: one vertex of every ring of outer lies outside inner.
  const bool apart = rings_of(outer, [&](const std::vector<Vec2>& ring) {
    return ring.empty() || polygon::locate(inner, ring.front()) == polygon::Location::outside;
  });
  if (!apart) return false;
  // 1: no edge of inner meets an edge of outer. Runs of edges whose box has no outer edge
  // in its cells are cleared at once (most of them: inner lies walls inside its own outline).
  constexpr std::size_t kRun = 16;
  return rings_of(inner, [&](const std::vector<Vec2>& ring) {
    const std::size_t n = ring.size();
    for (std::size_t first = 0; first < n; first += kRun) {
      const std::size_t last = std::min(n, first + kRun);  // edges first .. last - 1
      Vec2 lo = ring[first], hi = ring[first];
      for (std::size_t i = first + 1; i <= last; ++i) {
        const Vec2& p = ring[i % n];
        lo = {std::min(lo[0], p[0]), std::min(lo[1], p[1])};
        hi = {std::max(hi[0], p[0]), std::max(hi[1], p[1])};
      }
      if (outer_index.none_near(lo, hi)) continue;
      for (std::size_t i = first; i < last; ++i)
        if (outer_index.meets(ring[i], ring[(i + 1) % n])) return false;
    }
    return true;
  });
}

}  // namespace hatch3d::toolpath::geometry
