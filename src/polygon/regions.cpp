// SPDX-License-Identifier: GPL-3.0-or-later
// Region arithmetic (polygon.h): Union, Intersect and Difference through the positive-winding
// resolution, and the constant offset that walls, skins and skirts are made of. The Boolean
// operations' inputs are resolved sets, whose rings are simple: none is checked against itself.
#include <algorithm>
#include <cmath>

#include "internal/resolve_simple_rings.h"
#include "polygon/polygon.h"

namespace hatch3d::polygon {
namespace {

void add_rings(const Regions& regions, bool reverse, std::vector<Ring>& rings) {
  auto add = [&](const std::vector<Vec2>& points) {
    if (points.size() < 3) return;
    Ring ring;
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

bool same(const Regions& a, const Regions& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].outer != b[i].outer || a[i].holes != b[i].holes) return false;
  }
  return true;
}

}  // namespace

// Identical sets are common (the layers of a prism printed without hatching) and are the
// resolver's hardest case (every edge overlaps another): they are answered without it.
Regions intersect(const std::vector<const Regions*>& sets) {
  if (sets.empty()) return {};
  std::vector<const Regions*> distinct;
  for (const auto* set : sets) {
    if (set->empty()) return {};
    bool repeated = false;
    for (const auto* d : distinct) repeated = repeated || same(*d, *set);
    if (!repeated) distinct.push_back(set);
  }
  if (distinct.size() == 1) return *distinct.front();
  std::vector<Ring> rings;
  for (const auto* set : distinct) add_rings(*set, false, rings);
  return to_regions(detail::resolve_simple_rings(rings, static_cast<int>(distinct.size())));
}

Regions intersect(const Regions& a, const Regions& b) { return intersect(std::vector<const Regions*>{&a, &b}); }

Regions subtract(const Regions& a, const Regions& b) {
  if (a.empty() || b.empty()) return a;
  if (same(a, b)) return {};
  std::vector<Ring> rings;
  add_rings(a, false, rings);
  add_rings(b, true, rings);
  return to_regions(detail::resolve_simple_rings(rings, 1));
}

Regions unite(const Regions& a, const Regions& b) {
  if (b.empty() || same(a, b)) return a;
  if (a.empty()) return b;
  std::vector<Ring> rings;
  add_rings(a, false, rings);
  add_rings(b, false, rings);
  return to_regions(detail::resolve_simple_rings(rings, 1));
}

// ---- Offset: every edge moved by d along its outward (right-hand) normal, corners joined.

namespace {

// A miter longer than this many times the offset is a nearly straight corner (or one folding
// back): the corner takes the offset along the longer edge's normal instead.
constexpr double kMaxMiter = 10.0;

// mm: far below the machine's 1 um, far above the rounding of coordinates of a few metres.
// Closer points merge: the resolution leaves such pieces where it rounds a crossing, and their
// direction is rounding noise, no geometry to offset along.
constexpr double kMergeDistance = 1e-6;

// Points are added along edges every this many mm (the leftover carried across vertices). They
// lie on the offset edge and change no area; they are kept because walls were made this way
// when insets used the hatching engine, and a print should not change by a refactoring.
constexpr double kStep = 10.0;

struct Edge {
  Vec2 from, direction, normal;  // unit direction; outward (right-hand) unit normal
  double length = 0;
  double drop_start = 0, drop_end = 0;  // lengths at either end whose points an inward corner drops
};

// One ring offset by d; empty if it collapses (an inset deeper than the ring is wide).
std::vector<Vec2> offset_ring(const std::vector<Vec2>& input, double d, double bevel_ratio) {
  std::vector<Vec2> points;
  points.reserve(input.size());
  for (const Vec2& q : input) {
    if (!points.empty() && closer_than(points.back(), q, kMergeDistance)) continue;
    points.push_back(q);
  }
  while (points.size() > 1 && closer_than(points.front(), points.back(), kMergeDistance)) points.pop_back();
  const std::size_t n = points.size();
  if (n < 3) return {};
  std::vector<Edge> edge(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = points[i];
    const Vec2& b = points[(i + 1) % n];
    Edge& e = edge[i];
    e.from = a;
    e.length = std::hypot(b[0] - a[0], b[1] - a[1]);
    if (e.length > 0) e.direction = {(b[0] - a[0]) / e.length, (b[1] - a[1]) / e.length};
    e.normal = {e.direction[1], -e.direction[0]};
  }
  const double magnitude = std::abs(d);
  // Each vertex's corner points (one to three), vertex by vertex in one array: corner i is
  // corners[corner_begin[i] .. corner_begin[i + 1]).
  std::vector<Vec2> corners;
  corners.reserve(n + n / 2);
  std::vector<std::uint32_t> corner_begin(n + 1);
  const double bevel_run = std::sqrt(bevel_ratio * bevel_ratio - 1);
  for (std::size_t i = 0; i < n; ++i) {
    corner_begin[i] = static_cast<std::uint32_t>(corners.size());
    const std::size_t p = (i + n - 1) % n;
    const Vec2& b = points[i];
    const Edge &in = edge[p], &out = edge[i];
    const bool collinear = in.length == 0 || out.length == 0 || orientation(points[p], b, points[(i + 1) % n]) == 0;
    // The miter d (n_in + n_out) / (1 + n_in . n_out).
    Vec2 shift{0, 0};
    if (!collinear) {
      const double c = in.normal[0] * out.normal[0] + in.normal[1] * out.normal[1];
      shift = {d * (in.normal[0] + out.normal[0]) / (1 + c) + 0.0, d * (in.normal[1] + out.normal[1]) / (1 + c) + 0.0};
    }
    const double reach = std::hypot(shift[0], shift[1]);
    if (collinear || !(reach <= kMaxMiter * magnitude)) {
      // Straight on (or folding back): along the normal of the longer edge.
      const Vec2& nrm = out.length >= in.length ? out.normal : in.normal;
      corners.push_back({b[0] + d * nrm[0], b[1] + d * nrm[1]});
      continue;
    }
    const double back = -(shift[0] * in.direction[0] + shift[1] * in.direction[1]);
    const double ahead = shift[0] * out.direction[0] + shift[1] * out.direction[1];
    if (back > in.length || ahead > out.length) {
      // An inward corner whose miter passes a whole edge: end of one offset edge, the corner,
      // start of the next. The loop this makes winds the other way, and the resolution cuts it
      // exactly, however many short edges the offset swallows.
      corners.push_back({b[0] + d * in.normal[0], b[1] + d * in.normal[1]});
      corners.push_back(b);
      corners.push_back({b[0] + d * out.normal[0], b[1] + d * out.normal[1]});
    } else if (back > 0 || ahead > 0) {
      // Inward corner: the points along the edges that the moved corner passes are dropped.
      edge[p].drop_end = std::max(edge[p].drop_end, back);
      edge[i].drop_start = std::max(edge[i].drop_start, ahead);
      corners.push_back({b[0] + shift[0], b[1] + shift[1]});
    } else if (reach > bevel_ratio * magnitude) {
      // Sharp outward corner: cut where the miter would leave bevel_ratio times the offset.
      corners.push_back({b[0] + d * in.normal[0] + magnitude * bevel_run * in.direction[0],
                         b[1] + d * in.normal[1] + magnitude * bevel_run * in.direction[1]});
      corners.push_back({b[0] + d * out.normal[0] - magnitude * bevel_run * out.direction[0],
                         b[1] + d * out.normal[1] - magnitude * bevel_run * out.direction[1]});
    } else {
      corners.push_back({b[0] + shift[0], b[1] + shift[1]});
    }
  }
  corner_begin[n] = static_cast<std::uint32_t>(corners.size());
  std::vector<Vec2> out;
  std::vector<std::uint32_t> along;  // per output point: the edge whose offset its outgoing edge follows
  out.reserve(corners.size() + 8), along.reserve(corners.size() + 8);
  double next = kStep;  // arc length of the next point, measured from the current vertex
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = corner_begin[i]; k < corner_begin[i + 1]; ++k) {
      out.push_back(corners[k]);
      along.push_back(static_cast<std::uint32_t>(i));
    }
    const Edge& e = edge[i];
    for (; next < e.length; next += kStep) {
      if (next < e.drop_start || next > e.length - e.drop_end) continue;
      out.push_back({e.from[0] + next * e.direction[0] + d * e.normal[0], e.from[1] + next * e.direction[1] + d * e.normal[1]});
      along.push_back(static_cast<std::uint32_t>(i));
    }
    next -= e.length;
  }
  // An inset deeper than the ring is wide turns the whole ring over: a scaled point reflection
  // keeps its orientation, so the winding rule alone would keep it. Every edge then runs
  // against the edge it came from; such a ring bounds nothing.
  std::size_t forward = 0, backward = 0;
  for (std::size_t j = 0; j < out.size(); ++j) {
    const std::size_t k = (j + 1) % out.size();
    const Edge& e = edge[along[j]];
    const double ahead = (out[k][0] - out[j][0]) * e.direction[0] + (out[k][1] - out[j][1]) * e.direction[1];
    (ahead > 0 ? forward : backward) += ahead != 0 ? 1 : 0;
  }
  if (forward == 0 && backward > 0) return {};
  return out;
}

}  // namespace

Regions offset(const Regions& regions, double distance, double bevel_ratio) {
  std::vector<Ring> rings;
  auto add = [&](const std::vector<Vec2>& ring) {
    Ring r;
    r.points = offset_ring(ring, distance, bevel_ratio);
    if (r.points.size() < 3) return;
    r.ids.assign(r.points.size(), 0);
    rings.push_back(std::move(r));
  };
  for (const Region& r : regions) {
    add(r.outer);
    for (const auto& hole : r.holes) add(hole);
  }
  return to_regions(resolve_positive_winding(rings));
}

}  // namespace hatch3d::polygon
