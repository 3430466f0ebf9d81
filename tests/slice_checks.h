// SPDX-License-Identifier: GPL-3.0-or-later
// Assertions about a LayerStack that every slicing test shares: loops well formed and simple
// (decided exactly, with CGAL's exact predicates), polygons oriented and nested, every point on
// the mesh edge it names and every segment inside the face it names, with that face's normal
// and the UVs interpolated in it. Computed from the mesh independently of the slicer.
#pragma once
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mesh/mesh.h"
#include "polygon/polygon.h"
#include "slice/slice.h"

namespace hatch3d::test {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using slice::kNone;

inline K::Point_2 point_2(const slice::OutlinePoint& p) { return {p.xy[0], p.xy[1]}; }

// Signed area by the shoelace formula about the loop's first point (no cancellation far from
// the origin): positive for counter-clockwise.
inline double signed_area(const slice::Loop& loop) {
  const auto& p = loop.points;
  if (p.size() < 3) return 0;
  const double x0 = p[0].xy[0], y0 = p[0].xy[1];
  double twice = 0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    twice += (p[i].xy[0] - x0) * (p[i + 1].xy[1] - y0) - (p[i + 1].xy[0] - x0) * (p[i].xy[1] - y0);
  }
  return twice / 2;
}

// The layer's area: the sum of its loops' signed areas (computed here, not read from the loops).
inline double layer_area(const slice::Layer& layer) {
  double a = 0;
  for (const auto& loop : layer.loops) a += signed_area(loop);
  return a;
}

inline std::size_t loop_count(const slice::LayerStack& s) {
  std::size_t n = 0;
  for (const auto& l : s.layers) n += l.loops.size();
  return n;
}

inline std::string xy_text(const slice::Vec2& p) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << p[0] << ", " << p[1] << ")";
  return s.str();
}

// >= 3 points, one segment per point, no two consecutive points equal (the last and the first
// included), finite coordinates, every segment's triangle a valid index, or kNone only for a
// segment that closes a gap of an open mesh.
inline ::testing::AssertionResult well_formed(const slice::Loop& loop, std::size_t triangles) {
  const std::size_t n = loop.points.size();
  if (n < 3) return ::testing::AssertionFailure() << "a loop of " << n << " points";
  if (loop.segments.size() != n) {
    return ::testing::AssertionFailure() << loop.segments.size() << " segments for " << n << " points";
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = loop.points[i].xy;
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) return ::testing::AssertionFailure() << "point " << i << " not finite";
    if (p == loop.points[(i + 1) % n].xy) {
      return ::testing::AssertionFailure() << "points " << i << " and " << (i + 1) % n << " of " << n << " are equal at "
                                           << xy_text(p);
    }
    const std::uint32_t t = loop.segments[i].triangle;
    if (t == kNone && !loop.closed_gap) {
      return ::testing::AssertionFailure() << "segment " << i << " has no triangle in a loop that closed no gap";
    }
    if (t != kNone && t >= triangles) {
      return ::testing::AssertionFailure() << "segment " << i << " names triangle " << t << " of " << triangles;
    }
  }
  return ::testing::AssertionSuccess();
}

// No two non-adjacent segments intersect (touching counts), and no two adjacent segments
// overlap beyond their shared point (a fold back), decided exactly: CGAL's do_intersect and
// has_on on Segment_2 of Epick are exact predicates on the double coordinates. A sweep over x
// keeps it near-linear; bounding boxes of doubles are exact, so the pruning loses nothing.
inline ::testing::AssertionResult simple(const slice::Loop& loop) {
  const std::size_t n = loop.points.size();
  if (n < 3) return ::testing::AssertionFailure() << "a loop of " << n << " points";
  std::vector<K::Segment_2> seg;
  seg.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const K::Point_2 a = point_2(loop.points[i]), b = point_2(loop.points[(i + 1) % n]);
    if (a == b) return ::testing::AssertionFailure() << "segment " << i << " has zero length";
    seg.emplace_back(a, b);
  }
  // Fold backs between consecutive segments i and i + 1.
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (seg[i].has_on(seg[j].target()) || seg[j].has_on(seg[i].source())) {
      return ::testing::AssertionFailure() << "the loop folds back on itself at point " << j << " "
                                           << xy_text(loop.points[j].xy);
    }
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto xmin = [&seg](std::size_t i) { return std::min(seg[i].source().x(), seg[i].target().x()); };
  auto xmax = [&seg](std::size_t i) { return std::max(seg[i].source().x(), seg[i].target().x()); };
  auto ymin = [&seg](std::size_t i) { return std::min(seg[i].source().y(), seg[i].target().y()); };
  auto ymax = [&seg](std::size_t i) { return std::max(seg[i].source().y(), seg[i].target().y()); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return xmin(a) < xmin(b); });
  std::vector<std::size_t> active;
  for (std::size_t i : order) {
    const double x = xmin(i);
    active.erase(std::remove_if(active.begin(), active.end(), [&](std::size_t a) { return xmax(a) < x; }), active.end());
    for (std::size_t j : active) {
      const std::size_t d = (i + n - j) % n;
      if (d == 1 || d == n - 1) continue;  // adjacent: checked above
      if (ymax(i) < ymin(j) || ymax(j) < ymin(i)) continue;
      if (CGAL::do_intersect(seg[i], seg[j])) {
        return ::testing::AssertionFailure() << "segments " << std::min(i, j) << " and " << std::max(i, j) << " of " << n
                                             << " intersect: " << xy_text(loop.points[i].xy) << " and "
                                             << xy_text(loop.points[j].xy);
      }
    }
    active.push_back(i);
  }
  return ::testing::AssertionSuccess();
}

// Every loop belongs to exactly one polygon, as its outer loop or as one of its holes; outer
// loops are counter-clockwise, holes clockwise (decided exactly by CGAL::orientation_2 on the
// simple loop), and a vertex of each hole lies strictly inside its outer loop (exact
// point-in-polygon, CGAL::bounded_side_2).
inline ::testing::AssertionResult polygons_consistent(const slice::Layer& layer) {
  std::vector<int> uses(layer.loops.size(), 0);
  auto points_of = [&layer](std::size_t loop) {
    std::vector<K::Point_2> p;
    for (const auto& q : layer.loops[loop].points) p.push_back(point_2(q));
    return p;
  };
  for (std::size_t k = 0; k < layer.polygons.size(); ++k) {
    const slice::Polygon& poly = layer.polygons[k];
    if (poly.outer >= layer.loops.size()) return ::testing::AssertionFailure() << "polygon " << k << ": no such outer loop";
    ++uses[poly.outer];
    const std::vector<K::Point_2> outer = points_of(poly.outer);
    if (outer.size() < 3) return ::testing::AssertionFailure() << "polygon " << k << ": outer loop too short";
    if (CGAL::orientation_2(outer.begin(), outer.end(), K()) != CGAL::COUNTERCLOCKWISE ||
        !(layer.loops[poly.outer].area > 0)) {
      return ::testing::AssertionFailure() << "polygon " << k << ": outer loop " << poly.outer
                                           << " is not counter-clockwise (area " << layer.loops[poly.outer].area << ")";
    }
    for (std::size_t hole : poly.holes) {
      if (hole >= layer.loops.size()) return ::testing::AssertionFailure() << "polygon " << k << ": no such hole";
      ++uses[hole];
      const std::vector<K::Point_2> h = points_of(hole);
      if (h.size() < 3) return ::testing::AssertionFailure() << "polygon " << k << ": hole too short";
      if (CGAL::orientation_2(h.begin(), h.end(), K()) != CGAL::CLOCKWISE || !(layer.loops[hole].area < 0)) {
        return ::testing::AssertionFailure() << "polygon " << k << ": hole " << hole << " is not clockwise (area "
                                             << layer.loops[hole].area << ")";
      }
      if (CGAL::bounded_side_2(outer.begin(), outer.end(), h[0], K()) != CGAL::ON_BOUNDED_SIDE) {
        return ::testing::AssertionFailure() << "polygon " << k << ": hole " << hole << " is not inside outer loop "
                                             << poly.outer;
      }
    }
  }
  for (std::size_t i = 0; i < uses.size(); ++i) {
    if (uses[i] != 1) return ::testing::AssertionFailure() << "loop " << i << " is in " << uses[i] << " polygons";
  }
  return ::testing::AssertionSuccess();
}

// The mesh, seen independently of the slicer, to check what each point and segment claims.
// A point's `halfedge` is the corner k = 3t + c: the edge of triangle t from its corner c to
// corner c + 1 (slice.h, TexturedMesh::opposite_corner).
class Provenance {
 public:
  explicit Provenance(const mesh::TexturedMesh& m)
      : m_(m), opposite_(m.opposite_corner.size() == 3 * m.triangle_count() ? m.opposite_corner : mesh::opposite_corners(m)) {}

  // The edge a corner names: its start and end vertices.
  std::pair<std::uint32_t, std::uint32_t> edge(std::uint32_t k) const {
    const auto& tri = m_.triangles[k / 3];
    return {tri[k % 3], tri[(k % 3 + 1) % 3]};
  }
  bool on_border(std::uint32_t k) const { return opposite_[k] == mesh::kBorder; }

  // The point lies on its edge at its parameter, and on the plane: a vertex crossing is the
  // vertex itself (an end of the edge, t = 0 at its start or 1 at its end, at the plane's
  // height exactly), any other crossing is strictly inside an edge with one end below the
  // plane and the other above.
  ::testing::AssertionResult point(const slice::OutlinePoint& p, double plane) const {
    if (p.halfedge == kNone || p.halfedge >= 3 * m_.triangle_count()) {
      return ::testing::AssertionFailure() << "halfedge (corner) " << p.halfedge << " of " << 3 * m_.triangle_count();
    }
    const auto [s, v] = edge(p.halfedge);
    const auto &ps = m_.positions[s], &pv = m_.positions[v];
    if (!(p.t >= 0 && p.t <= 1)) return ::testing::AssertionFailure() << "t = " << p.t;
    if (p.vertex != kNone) {
      const bool at_end = (p.vertex == v && p.t == 1) || (p.vertex == s && p.t == 0);
      const auto& pos = m_.positions[p.vertex < m_.vertex_count() ? p.vertex : v];
      if (!at_end || p.vertex >= m_.vertex_count() || pos[2] != plane || p.xy[0] != pos[0] || p.xy[1] != pos[1]) {
        return ::testing::AssertionFailure() << "vertex crossing " << p.vertex << " on halfedge " << s << " -> " << v
                                             << " with t = " << p.t << " at " << xy_text(p.xy) << ": vertex z = "
                                             << (p.vertex < m_.vertex_count() ? m_.positions[p.vertex][2] : NAN)
                                             << ", plane " << plane;
      }
      return ::testing::AssertionSuccess();
    }
    if (!((ps[2] < plane && pv[2] > plane) || (pv[2] < plane && ps[2] > plane))) {
      return ::testing::AssertionFailure() << "edge " << s << " -> " << v << " (z " << ps[2] << " .. " << pv[2]
                                           << ") does not cross the plane " << plane << " strictly inside";
    }
    const double scale = std::max({1.0, std::abs(ps[0]), std::abs(ps[1]), std::abs(pv[0]), std::abs(pv[1])});
    const double tol = 1e-9 + 1e-14 * scale;
    for (int k = 0; k < 2; ++k) {
      const double expect = ps[k] + p.t * (pv[k] - ps[k]);
      if (std::abs(p.xy[k] - expect) > tol) {
        return ::testing::AssertionFailure() << "point " << xy_text(p.xy) << " is not at t = " << p.t << " on edge "
                                             << s << " -> " << v;
      }
    }
    const double z = ps[2] + p.t * (pv[2] - ps[2]);
    if (std::abs(z - plane) > 1e-9 + 1e-14 * std::abs(plane)) {
      return ::testing::AssertionFailure() << "point at t = " << p.t << " on edge " << s << " -> " << v << " has z " << z
                                           << ", plane " << plane;
    }
    return ::testing::AssertionSuccess();
  }

  // Segment i of the loop lies in its triangle: the triangle spans the plane, both endpoints
  // (at the plane's height) lie on the triangle's plane and inside it (barycentric coordinates);
  // the normal is the triangle's unit outward normal; the UVs are its corner UVs interpolated at
  // the endpoints; the outside (the normal's horizontal part) is on the right of the direction
  // of travel. A segment that closes a gap joins two points on border edges.
  ::testing::AssertionResult segment(const slice::Loop& loop, std::size_t i, double plane) const {
    const std::size_t n = loop.points.size();
    const slice::OutlinePoint& a = loop.points[i];
    const slice::OutlinePoint& b = loop.points[(i + 1) % n];
    const slice::OutlineSegment& seg = loop.segments[i];
    if (seg.triangle == kNone) {
      for (const auto* p : {&a, &b}) {
        if (p->halfedge == kNone) continue;  // where it crosses another outline (a resolved layer)
        if (p->halfedge >= 3 * m_.triangle_count() || !on_border(p->halfedge)) {
          return ::testing::AssertionFailure() << "gap-closing segment " << i << " starts or ends off the mesh border";
        }
      }
      return ::testing::AssertionSuccess();
    }
    if (seg.triangle >= m_.triangle_count()) return ::testing::AssertionFailure() << "triangle " << seg.triangle;
    const auto& tri = m_.triangles[seg.triangle];
    const mesh::Vec3 &c0 = m_.positions[tri[0]], &c1 = m_.positions[tri[1]], &c2 = m_.positions[tri[2]];
    const double zmin = std::min({c0[2], c1[2], c2[2]}), zmax = std::max({c0[2], c1[2], c2[2]});
    if (!(zmin < plane && plane <= zmax)) {
      return ::testing::AssertionFailure() << "segment " << i << ": triangle " << seg.triangle << " spans z " << zmin
                                           << " .. " << zmax << ", not the plane " << plane;
    }
    const mesh::Vec3 e1{c1[0] - c0[0], c1[1] - c0[1], c1[2] - c0[2]}, e2{c2[0] - c0[0], c2[1] - c0[1], c2[2] - c0[2]};
    auto dot = [](const mesh::Vec3& u, const mesh::Vec3& w) { return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]; };
    mesh::Vec3 normal{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const double length = std::sqrt(dot(normal, normal));
    if (!(length > 0)) return ::testing::AssertionFailure() << "segment " << i << " lies in a zero-area triangle";
    for (double& c : normal) c /= length;
    const double unit = std::sqrt(dot(seg.normal, seg.normal));
    if (std::abs(unit - 1) > 1e-12) return ::testing::AssertionFailure() << "segment " << i << ": |normal| = " << unit;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(seg.normal[k] - normal[k]) > 1e-9) {
        return ::testing::AssertionFailure() << "segment " << i << ": normal (" << seg.normal[0] << ", " << seg.normal[1]
                                             << ", " << seg.normal[2] << ") is not triangle " << seg.triangle << "'s ("
                                             << normal[0] << ", " << normal[1] << ", " << normal[2] << ")";
      }
    }
    if (seg.has_uv != (m_.has_uv[seg.triangle] != 0)) {
      return ::testing::AssertionFailure() << "segment " << i << ": has_uv differs from the triangle's";
    }
    const double scale = std::max({1.0, std::abs(c0[0]), std::abs(c0[1]), std::abs(c0[2])});
    const double d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2), det = d11 * d22 - d12 * d12;
    for (int end = 0; end < 2; ++end) {
      const slice::OutlinePoint& p = end == 0 ? a : b;
      const mesh::Vec3 q{p.xy[0] - c0[0], p.xy[1] - c0[1], plane - c0[2]};
      const double distance = dot(normal, q);
      if (std::abs(distance) > 1e-9 * scale) {
        return ::testing::AssertionFailure() << "segment " << i << ": end " << end << " lies " << distance
                                             << " mm off triangle " << seg.triangle << "'s plane";
      }
      const double q1 = dot(q, e1), q2 = dot(q, e2);
      const double w1 = (d22 * q1 - d12 * q2) / det, w2 = (d11 * q2 - d12 * q1) / det, w0 = 1 - w1 - w2;
      // A point where two outlines cross was rounded to double once: allow for that rounding,
      // amplified in thin triangles.
      const double tolerance = p.halfedge == kNone ? 1e-6 : 1e-9;
      if (std::min({w0, w1, w2}) < -tolerance) {
        return ::testing::AssertionFailure() << "segment " << i << ": end " << end << " " << xy_text(p.xy)
                                             << " lies outside triangle " << seg.triangle << " (barycentric " << w0 << ", "
                                             << w1 << ", " << w2 << ")";
      }
      if (seg.has_uv) {
        const auto& cuv = m_.corner_uv[seg.triangle];
        const mesh::Vec2 uv{w0 * cuv[0][0] + w1 * cuv[1][0] + w2 * cuv[2][0], w0 * cuv[0][1] + w1 * cuv[1][1] + w2 * cuv[2][1]};
        const mesh::Vec2& got = end == 0 ? seg.uv_begin : seg.uv_end;
        if (std::abs(got[0] - uv[0]) > 1e-9 || std::abs(got[1] - uv[1]) > 1e-9) {
          return ::testing::AssertionFailure() << "segment " << i << ": UV at end " << end << " is " << xy_text(got)
                                               << ", the triangle's corners interpolate to " << xy_text(uv);
        }
      }
    }
    // Travel: the segment is horizontal in the triangle, so it is perpendicular to the normal's
    // horizontal part, and the outside is on its right (material on the left). Tolerances are
    // absolute (coordinates are rounded once): a segment of 1e-14 mm has no direction to check.
    const double dx = b.xy[0] - a.xy[0], dy = b.xy[1] - a.xy[1];
    const double len = std::hypot(dx, dy);
    const double along = normal[0] * dx + normal[1] * dy;
    const double right = normal[0] * dy - normal[1] * dx;
    const double tol = 1e-12 * scale;
    if (std::abs(along) > 1e-6 * len + tol || right < -tol) {
      return ::testing::AssertionFailure() << "segment " << i << " from " << xy_text(a.xy) << " to " << xy_text(b.xy)
                                           << " does not run with the outside on its right (normal " << normal[0] << ", "
                                           << normal[1] << ", " << normal[2] << ")";
    }
    return ::testing::AssertionSuccess();
  }

 private:
  const mesh::TexturedMesh& m_;
  std::vector<std::uint32_t> opposite_;
};

// What is wrong with the layer's loops as the boundary of a region (empty if nothing): rings
// simple, none crossing or sharing a segment with another, properly nested (polygon.h's exact
// boundary_problem on the loops' points).
inline std::string boundary_problem(const slice::Layer& layer) {
  std::vector<polygon::Ring> rings;
  for (const auto& loop : layer.loops) {
    polygon::Ring ring;
    for (const auto& p : loop.points) {
      ring.points.push_back(p.xy);
      ring.ids.push_back(static_cast<std::uint32_t>(ring.ids.size()));
    }
    rings.push_back(std::move(ring));
  }
  return polygon::boundary_problem(rings);
}

// The section's area at `plane` computed without chaining: each triangle's cut (a vertex is
// above when z >= plane, as the slicer decides) as a segment from where it crosses the
// triangle's edge going above -> below to where it crosses the edge going below -> above, summed
// by the shoelace formula about `origin`. Folds and opposite coincident segments cancel: the
// integral of the winding number, which is the area for a closed mesh without self-intersections.
inline double cut_area(const mesh::TexturedMesh& m, double plane, const slice::Vec2& origin = {0, 0}) {
  double twice = 0;
  for (const auto& t : m.triangles) {
    slice::Vec2 entry{}, exit{};
    int found = 0;
    for (int c = 0; c < 3; ++c) {
      const mesh::Vec3& a = m.positions[t[c]];
      const mesh::Vec3& b = m.positions[t[(c + 1) % 3]];
      const bool above_a = a[2] >= plane, above_b = b[2] >= plane;
      if (above_a == above_b) continue;
      const mesh::Vec3& lo = above_a ? b : a;
      const mesh::Vec3& hi = above_a ? a : b;
      slice::Vec2 p;
      if (hi[2] == plane) {
        p = {hi[0], hi[1]};
      } else {
        const double s = (plane - lo[2]) / (hi[2] - lo[2]);
        p = {lo[0] + s * (hi[0] - lo[0]), lo[1] + s * (hi[1] - lo[1])};
      }
      (above_a ? entry : exit) = p;
      ++found;
    }
    if (found != 2) continue;
    twice += (entry[0] - origin[0]) * (exit[1] - origin[1]) - (exit[0] - origin[0]) * (entry[1] - origin[1]);
  }
  return twice / 2;
}

struct CheckOptions {
  bool polygons = true;    // outer/hole orientation and nesting
  bool provenance = true;  // points on their edges, segments in their faces
  std::size_t max_failures = 12;
};

// Everything a well-behaved LayerStack promises, on every layer and loop.
inline void expect_clean(const slice::LayerStack& stack, const mesh::TexturedMesh& m, CheckOptions o = {}) {
  std::size_t failures = 0;
  auto fail = [&](std::size_t layer, std::size_t loop, const std::string& what) {
    if (failures++ < o.max_failures) {
      ADD_FAILURE() << "layer " << layer << " (z = " << stack.layers[layer].z << ") loop " << loop << ": " << what;
    }
  };
  std::unique_ptr<Provenance> prov;
  if (o.provenance) prov = std::make_unique<Provenance>(m);
  std::size_t loops = 0, points = 0, skipped = 0, gap_loops = 0;
  for (std::size_t k = 0; k < stack.layers.size(); ++k) {
    const slice::Layer& layer = stack.layers[k];
    EXPECT_EQ(layer.index, k);
    EXPECT_LE(layer.z_bottom, layer.z);
    EXPECT_LE(layer.z, layer.z_top);
    if (k > 0) {
      EXPECT_EQ(layer.z_bottom, stack.layers[k - 1].z_top) << "layer " << k;
    }
    loops += layer.loops.size();
    skipped += layer.skipped.size();
    bool all_well_formed = true;
    for (std::size_t i = 0; i < layer.loops.size(); ++i) {
      const slice::Loop& loop = layer.loops[i];
      points += loop.points.size();
      gap_loops += loop.closed_gap ? 1 : 0;
      const auto ok = well_formed(loop, m.triangle_count());
      if (!ok) {
        all_well_formed = false;
        fail(k, i, ok.message());
        continue;
      }
      if (const auto s = simple(loop); !s) fail(k, i, s.message());
      const double area = signed_area(loop);
      if (!(std::abs(loop.area - area) <= 1e-9 * std::abs(area) + 1e-10)) {
        std::ostringstream msg;
        msg.precision(17);
        msg << "area " << loop.area << ", the points enclose " << area;
        fail(k, i, msg.str());
      }
      if (prov) {
        for (std::size_t j = 0; j < loop.points.size(); ++j) {
          // Where the outlines of overlapping shells cross (a resolved layer) a point lies on no
          // mesh edge; it must still lie on both segments it joins (checked by simplicity above).
          if (layer.resolved && loop.points[j].halfedge == kNone) continue;
          if (const auto r = prov->point(loop.points[j], layer.z); !r) fail(k, i, "point " + std::to_string(j) + ": " + r.message());
          // After a union, a gap segment may coincide with (and share the ends of) another edge.
          if (layer.resolved && loop.segments[j].triangle == kNone) continue;
          if (const auto r = prov->segment(loop, j, layer.z); !r) fail(k, i, r.message());
        }
      }
    }
    if (o.polygons && all_well_formed) {
      if (const auto p = polygons_consistent(layer); !p) fail(k, 0, p.message());
    }
  }
  if (failures > o.max_failures) ADD_FAILURE() << failures - o.max_failures << " more failures not shown";
  const slice::SliceReport& r = stack.report;
  EXPECT_EQ(r.layers, stack.layers.size());
  EXPECT_EQ(r.loops, loops);
  EXPECT_EQ(r.points, points);
  EXPECT_EQ(r.skipped_open, skipped);
  EXPECT_GE(r.closed_gaps, gap_loops);
  EXPECT_EQ(r.closed_gaps > 0, gap_loops > 0);
}

}  // namespace hatch3d::test
