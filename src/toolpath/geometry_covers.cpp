// SPDX-License-Identifier: GPL-3.0-or-later
// Whether one region set holds another with no boundary contact (see geometry_boundary_index.h).
//
// Why the three conditions suffice: with no boundary point in common, each ring of either set
// lies wholly inside or wholly outside the other set's closure. If inner - outer had a point,
// that open set would have boundary points, each on inner's boundary (but every such ring lies
// inside outer, with a neighbourhood in outer: condition 2) or on outer's boundary inside inner
// (but every ring of outer lies outside inner: condition 3). Each condition is also necessary.
#include <algorithm>
#include <cmath>

#include "internal/geometry_boundary_index.h"
#include "polygon/polygon.h"

namespace hatch3d::toolpath::geometry {

namespace {

template <class F>
bool all_rings(const std::vector<polygon::Region>& set, F&& each) {
  for (const polygon::Region& r : set) {
    if (!each(r.outer)) return false;
    for (const auto& hole : r.holes)
      if (!each(hole)) return false;
  }
  return true;
}

}  // namespace

InnerRuns inner_runs(const std::vector<polygon::Region>& inner) {
  InnerRuns out;
  out.lo = {INFINITY, INFINITY}, out.hi = {-INFINITY, -INFINITY};
  for (const polygon::Region& r : inner) {
    for (const Vec2& p : r.outer) {
      out.lo = {std::min(out.lo[0], p[0]), std::min(out.lo[1], p[1])};
      out.hi = {std::max(out.hi[0], p[0]), std::max(out.hi[1], p[1])};
    }
  }
  all_rings(inner, [&](const std::vector<Vec2>& ring) {
    const std::size_t n = ring.size();
    for (std::size_t first = 0; first < n; first += InnerRuns::kRun) {
      const std::size_t last = std::min(n, first + InnerRuns::kRun);  // edges first .. last - 1
      InnerRuns::Run run{ring[first], ring[first], &ring, static_cast<std::uint32_t>(first),
                         static_cast<std::uint32_t>(last)};
      for (std::size_t i = first + 1; i <= last; ++i) {
        const Vec2& p = ring[i % n];
        run.lo = {std::min(run.lo[0], p[0]), std::min(run.lo[1], p[1])};
        run.hi = {std::max(run.hi[0], p[0]), std::max(run.hi[1], p[1])};
      }
      out.runs.push_back(run);
    }
    return true;
  });
  return out;
}

bool covers_apart(const BoundaryIndex& outer_index, const std::vector<polygon::Region>& outer,
                  const std::vector<polygon::Region>& inner) {
  return covers_apart(outer_index, outer, inner, inner_runs(inner));
}

bool covers_apart(const BoundaryIndex& outer_index, const std::vector<polygon::Region>& outer,
                  const std::vector<polygon::Region>& inner, const InnerRuns& runs) {
  if (outer.empty() || inner.empty()) return false;
  // 2, the cheapest first: one vertex of every ring of inner lies inside outer.
  const bool inside = all_rings(inner, [&](const std::vector<Vec2>& ring) {
    if (ring.empty()) return true;
    const Location l = outer_index.locate(ring.front(), 0.0);
    return !l.on_boundary && l.region >= 0;
  });
  if (!inside) return false;
  // 3: one vertex of every ring of outer lies outside inner. With condition 1 a ring lies wholly
  // on one side, so any vertex will do: one outside inner's bounding box needs no location.
  const Vec2 &lo = runs.lo, &hi = runs.hi;
  const bool apart = all_rings(outer, [&](const std::vector<Vec2>& ring) {
    for (const Vec2& p : ring)
      if (p[0] < lo[0] || p[0] > hi[0] || p[1] < lo[1] || p[1] > hi[1]) return true;
    return ring.empty() || polygon::locate(inner, ring.front()) == polygon::Location::outside;
  });
  if (!apart) return false;
  // 1: no edge of inner meets an edge of outer. The outer edges near a run of inner edges are
  // gathered once for the run (by their boxes); mostly there are none (inner lies walls inside
  // its own outline), else each edge of the run is decided against them.
  std::vector<std::array<Vec2, 2>> near;
  for (const InnerRuns::Run& run : runs.runs) {
    outer_index.edges_near(run.lo, run.hi, near);
    const std::vector<Vec2>& ring = *run.ring;
    const std::size_t n = ring.size();
    for (std::size_t i = run.first; i < run.last && !near.empty(); ++i) {
      const Vec2 &a = ring[i], &b = ring[(i + 1) % n];
      for (const auto& e : near)
        if (!polygon::boxes_disjoint(a, b, e[0], e[1]) && polygon::segments_meet(a, b, e[0], e[1])) return false;
    }
  }
  return true;
}

}  // namespace hatch3d::toolpath::geometry
