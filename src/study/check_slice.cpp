// SPDX-License-Identifier: GPL-3.0-or-later
// The slice's invariants: closed loops, no crossing segments, the volume of a closed mesh.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "study/study.h"

namespace hatch3d::study {
namespace {

std::string at(const slice::Layer& layer, std::size_t loop) {
  return "layer " + std::to_string(layer.index) + " loop " + std::to_string(loop);
}

// Whether the outline point lies on triangle t: at one of its corners, or on one of its edges
// (the halfedge is t's or its opposite's). Points made where outlines crossed lie on no edge.
bool on_triangle(const slice::OutlinePoint& p, std::uint32_t t, const mesh::TexturedMesh& m) {
  if (p.vertex == slice::kNone && p.halfedge == slice::kNone) return true;
  if (p.vertex != slice::kNone && t < m.triangles.size()) {
    for (const auto v : m.triangles[t])
      if (v == p.vertex) return true;
  }
  auto corner_of_t = [&](std::uint32_t v) {
    return t < m.triangles.size() && (m.triangles[t][0] == v || m.triangles[t][1] == v || m.triangles[t][2] == v);
  };
  if (p.halfedge != slice::kNone) {
    if (p.halfedge / 3 == t) return true;
    // A crossing at an end of its edge is at that vertex: on every triangle around it.
    if (p.halfedge / 3 < m.triangles.size() && (p.t == 0 || p.t == 1)) {
      const auto& tri = m.triangles[p.halfedge / 3];
      if (corner_of_t(tri[(p.halfedge % 3 + (p.t == 1 ? 1 : 0)) % 3])) return true;
    }
    if (p.halfedge < m.opposite_corner.size()) {
      const std::uint32_t o = m.opposite_corner[p.halfedge];
      if (o != mesh::kBorder && o / 3 == t) return true;
    }
  }
  return false;
}

// Whether xy lies (to rounding) where triangle t meets the plane z: zero-length segments are
// dropped by the slicer, so a segment may end at a point of the same coordinates on another edge.
bool near_cut(const slice::Vec2& xy, std::uint32_t t, double z, const mesh::TexturedMesh& m) {
  if (t >= m.triangles.size()) return false;
  const auto& tri = m.triangles[t];
  const double tol = 1e-9 * (1 + std::abs(xy[0]) + std::abs(xy[1]));
  for (int c = 0; c < 3; ++c) {
    const mesh::Vec3& a = m.positions[tri[c]];
    const mesh::Vec3& b = m.positions[tri[(c + 1) % 3]];
    if (a[2] == z && std::hypot(a[0] - xy[0], a[1] - xy[1]) <= tol) return true;
    if ((a[2] >= z) == (b[2] >= z)) continue;
    const double l = (z - a[2]) / (b[2] - a[2]);
    if (std::hypot(a[0] + l * (b[0] - a[0]) - xy[0], a[1] + l * (b[1] - a[1]) - xy[1]) <= tol) return true;
  }
  return false;
}

}  // namespace

std::optional<Broken> check_slice(const slice::LayerStack& stack, const mesh::TexturedMesh& m) {
  double volume = 0, thickest = 0;
  for (const slice::Layer& layer : stack.layers) {
    double area = 0;
    std::vector<std::vector<std::array<double, 2>>> rings;
    for (std::size_t l = 0; l < layer.loops.size(); ++l) {
      const slice::Loop& loop = layer.loops[l];
      const std::size_t n = loop.points.size();
      if (n < 3) return Broken{"loop-closed", at(layer, l) + ": " + std::to_string(n) + " points"};
      if (loop.segments.size() != n)
        return Broken{"loop-closed", at(layer, l) + ": " + std::to_string(n) + " points but " +
                                         std::to_string(loop.segments.size()) + " segments"};
      for (std::size_t i = 0; i < n; ++i) {
        const auto& p = loop.points[i].xy;
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
          return Broken{"finite", at(layer, l) + " point " + std::to_string(i) + " is not finite"};
      }
      // A loop joined across gaps is a chain of open outlines: only its own segments are checked.
      // In a resolved layer a loop may run on from one original loop into another where they share
      // a point: only unresolved layers are checked edge by edge.
      for (std::size_t i = 0; i < n && !loop.closed_gap && !layer.resolved; ++i) {
        const std::uint32_t t = loop.segments[i].triangle;
        if (t == slice::kNone) continue;  // a segment that closes a gap
        const bool begins = on_triangle(loop.points[i], t, m);
        const slice::OutlinePoint& end = loop.points[(i + 1) % n];
        if (!begins || !(on_triangle(end, t, m) || near_cut(end.xy, t, layer.z, m))) {
          const slice::OutlinePoint& p = loop.points[begins ? (i + 1) % n : i];
          auto id = [](std::uint32_t v) { return v == slice::kNone ? std::string("none") : std::to_string(v); };
          return Broken{"loop-closed", at(layer, l) + ": segment " + std::to_string(i) + " in triangle " +
                                           std::to_string(t) + " does not reach its " + (begins ? "end" : "start") +
                                           " (on halfedge " + id(p.halfedge) + ", vertex " + id(p.vertex) + ")" +
                                           (layer.resolved ? "; the layer's outlines were resolved" : "") +
                                           (loop.closed_gap ? "; a loop closed across a gap" : "")};
        }
      }
      if (!std::isfinite(loop.area)) return Broken{"finite", at(layer, l) + ": area is not finite"};
      area += loop.area;
      std::vector<std::array<double, 2>> ring;
      ring.reserve(n);
      for (const auto& p : loop.points) ring.push_back(p.xy);
      rings.push_back(std::move(ring));
    }
    if (const auto c = find_crossing(rings)) {
      auto seg = [&](std::size_t r, std::size_t i) {
        const auto& ring = rings[r];
        const auto& a = ring[i];
        const auto& b = ring[(i + 1) % ring.size()];
        char buf[160];
        std::snprintf(buf, sizeof buf, " (%.17g, %.17g)-(%.17g, %.17g)", a[0], a[1], b[0], b[1]);
        return std::string(buf);
      };
      return Broken{"segments-cross", "layer " + std::to_string(layer.index) + ": loop " + std::to_string(c->ring_a) +
                                          " segment " + std::to_string(c->segment_a) + seg(c->ring_a, c->segment_a) +
                                          " crosses loop " + std::to_string(c->ring_b) + " segment " +
                                          std::to_string(c->segment_b) + seg(c->ring_b, c->segment_b)};
    }
    const double thickness = layer.z_top - layer.z_bottom;
    thickest = std::max(thickest, thickness);
    volume += area * thickness;
  }
  const auto& r = m.report;
  if (r.closed && r.volume_mm3 && r.self_intersecting.has_value() && !*r.self_intersecting && !stack.layers.empty()) {
    const double v = *r.volume_mm3;
    const auto& [lo, hi] = r.bbox_mm;
    const double tolerance = kVolumeTolerance * std::abs(v) + (hi[0] - lo[0]) * (hi[1] - lo[1]) * thickest;
    if (!(std::abs(volume - v) <= tolerance)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "sum of layer area x thickness %.6g mm3, mesh volume %.6g mm3 (tolerance %.3g)",
                    volume, v, tolerance);
      return Broken{"volume", buf};
    }
  }
  return std::nullopt;
}

}  // namespace hatch3d::study
