// SPDX-License-Identifier: GPL-3.0-or-later
// The face-walking slicer. For each plane, a face crosses it when its lowest vertex is below
// (z < plane) and its highest above (z >= plane); such a face has exactly one halfedge going
// above -> below (where the outline enters it) and one going below -> above (where it leaves),
// and the outline continues in the face across the leaving edge. All of this is decided by
// comparing doubles, exactly: no epsilon. Crossing points are computed once per undirected
// edge (from its lower-numbered vertex), so both faces of an edge agree bit for bit.
// (SliceOptions::arithmetic = floating_point swaps the walk for the studies' floating-point
// baseline, floating_chains.h, and resolves every layer in floating point.)
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <memory>
#include <chrono>
#include <cmath>
#include <sstream>

#include <CGAL/Box_intersection_d/Box_with_handle_d.h>
#include <CGAL/box_intersection_d.h>

#include "core/error.h"
#include "polygon/polygon.h"
#include "internal/floating_chains.h"
#include "slice/slice.h"

namespace hatch3d::slice {
namespace {

// Corner k = 3t + c of triangle t names the halfedge from its corner c to corner c + 1.
struct Context {
  const mesh::TexturedMesh& mesh;
  const std::vector<std::uint32_t>& opposite;  // mesh::TexturedMesh::opposite_corner
  std::uint32_t source(std::uint32_t k) const { return mesh.triangles[k / 3][k % 3]; }
  std::uint32_t target(std::uint32_t k) const { return mesh.triangles[k / 3][(k % 3 + 1) % 3]; }
};

using detail::Chain;
// Computed where a segment needs it rather than stored (detail::unit_normal): a per-triangle
// array was 24 MB at a million triangles, and each triangle is met once or twice per layer.
using detail::unit_normal;

// Where the plane at height z crosses the edge of halfedge k (one end above, one below).
OutlinePoint crossing(const Context& c, std::uint32_t k, double z) {
  const std::uint32_t s = c.source(k), t = c.target(k);
  const std::uint32_t a = std::min(s, t), b = std::max(s, t);
  const mesh::Vec3& pa = c.mesh.positions[a];
  const mesh::Vec3& pb = c.mesh.positions[b];
  OutlinePoint p;
  p.halfedge = k;
  if (pa[2] == z || pb[2] == z) {  // only the upper end can lie on the plane
    const std::uint32_t v = pa[2] == z ? a : b;
    const mesh::Vec3& q = c.mesh.positions[v];
    p.xy = {q[0], q[1]};
    p.vertex = v;
    p.t = v == t ? 1.0 : 0.0;
    return p;
  }
  const double lambda = (z - pa[2]) / (pb[2] - pa[2]);
  p.xy = {pa[0] + lambda * (pb[0] - pa[0]), pa[1] + lambda * (pb[1] - pa[1])};
  p.t = s == a ? lambda : 1.0 - lambda;
  return p;
}

// UV of a point on halfedge k, inside k's triangle: between its source and target corners' UVs.
mesh::Vec2 uv_at(const Context& c, std::uint32_t k, double t) {
  const auto& uv = c.mesh.corner_uv[k / 3];
  const mesh::Vec2& from = uv[k % 3];
  const mesh::Vec2& to = uv[(k % 3 + 1) % 3];
  return {from[0] + t * (to[0] - from[0]), from[1] + t * (to[1] - from[1])};
}

bool above(const Context& c, std::uint32_t v, double z) { return c.mesh.positions[v][2] >= z; }

// The halfedge of triangle f going from above to below (entering) or below to above (leaving).
std::uint32_t find_halfedge(const Context& c, std::uint32_t f, double z, bool entering) {
  for (std::uint32_t k = 3 * f; k < 3 * f + 3; ++k) {
    const bool source_above = above(c, c.source(k), z), target_above = above(c, c.target(k), z);
    if (source_above != target_above && source_above == entering) return k;
  }
  return kNone;
}

// Walks from face f entered through h until the walk returns to f (closed) or leaves the
// surface through a border edge (open: then the chain ends with its exit point).
Chain walk(const Context& c, std::uint32_t f, std::uint32_t h, double z, std::vector<std::uint32_t>& stamp,
           std::uint32_t layer) {
  Chain chain;
  const std::uint32_t start = f;
  OutlinePoint entry = crossing(c, h, z);
  while (true) {
    stamp[f] = layer;
    const std::uint32_t out = find_halfedge(c, f, z, /*entering=*/false);
    if (out == kNone) return chain;  // not crossing: cannot happen on a valid mesh; ends safely
    const OutlinePoint exit = crossing(c, out, z);
    OutlineSegment s;
    s.triangle = f;
    s.uv_begin = uv_at(c, h, entry.t);
    s.uv_end = uv_at(c, out, exit.t);
    s.has_uv = c.mesh.has_uv[f] != 0;
    s.normal = unit_normal(c.mesh, f);
    chain.points.push_back(entry);
    chain.segments.push_back(s);
    const std::uint32_t next = c.opposite[out];
    if (next == mesh::kBorder) {
      chain.points.push_back(exit);
      return chain;
    }
    f = next / 3;
    h = next;
    if (f == start) {
      chain.closed = true;
      return chain;
    }
    if (stamp[f] == layer) return chain;  // cannot happen on a valid mesh; ends the chain safely
    entry = crossing(c, h, z);  // the same point as `exit`, bit for bit: computed per edge
  }
}

// Drops zero-length segments (a vertex on the plane gives several in a row). Segment i runs
// from point i to point i + 1; a closed chain's last segment ends at point 0.
void drop_zero_length(Chain& chain) {
  const std::size_t n = chain.points.size();
  const std::size_t segments = chain.segments.size();
  std::vector<OutlinePoint> points;
  std::vector<OutlineSegment> kept;
  for (std::size_t i = 0; i < segments; ++i) {
    const OutlinePoint& a = chain.points[i];
    const OutlinePoint& b = chain.points[(i + 1) % n];
    if (a.xy == b.xy) continue;
    points.push_back(a);
    kept.push_back(chain.segments[i]);
  }
  if (!chain.closed && !kept.empty()) points.push_back(chain.points.back());
  chain.points = std::move(points);
  chain.segments = std::move(kept);
}

// A loop's points as the geometry kernel's ring.
std::vector<Vec2> xy_of(const std::vector<OutlinePoint>& points) {
  std::vector<Vec2> xy;
  xy.reserve(points.size());
  for (const OutlinePoint& p : points) xy.push_back(p.xy);
  return xy;
}

double signed_area(const std::vector<OutlinePoint>& points) { return polygon::signed_area(xy_of(points)); }

double distance(const Vec2& a, const Vec2& b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }

// Joins open chains end to start across gaps no wider than max_gap, nearest first; a chain
// whose end meets its own start becomes a loop. What cannot be joined is reported.
void close_gaps(std::vector<Chain>& open, double max_gap, Layer& layer) {
  while (!open.empty()) {
    double best = max_gap;
    std::size_t bi = open.size(), bj = open.size();
    for (std::size_t i = 0; i < open.size(); ++i) {
      for (std::size_t j = 0; j < open.size(); ++j) {
        const double d = distance(open[i].points.back().xy, open[j].points.front().xy);
        if (d <= best && (i == j ? open[i].points.size() >= 3 : true)) {
          best = d;
          bi = i;
          bj = j;
        }
      }
    }
    if (bi == open.size()) break;
    Chain& a = open[bi];
    OutlineSegment gap;  // from a's end to the next start: lies in no face (triangle kNone)
    gap.uv_begin = a.segments.back().uv_end;
    if (bi == bj) {
      Loop loop;
      if (a.points.back().xy == a.points.front().xy) {
        a.points.pop_back();  // the ends meet exactly: the last segment already ends at the start
      } else {
        gap.uv_end = a.segments.front().uv_begin;
        a.segments.push_back(gap);
      }
      loop.area = signed_area(a.points);
      loop.points = std::move(a.points);
      loop.segments = std::move(a.segments);
      loop.closed_gap = true;
      layer.loops.push_back(std::move(loop));
      open.erase(open.begin() + static_cast<std::ptrdiff_t>(bi));
      continue;
    }
    Chain& b = open[bj];
    gap.uv_end = b.segments.front().uv_begin;
    if (a.points.back().xy == b.points.front().xy) {
      a.points.pop_back();  // the ends meet exactly: b's first segment starts where a ended
    } else {
      a.segments.push_back(gap);  // from a's last point to b's first point
    }
    a.points.insert(a.points.end(), b.points.begin(), b.points.end());
    a.segments.insert(a.segments.end(), b.segments.begin(), b.segments.end());
    open.erase(open.begin() + static_cast<std::ptrdiff_t>(bj));
  }
  for (const Chain& c : open) {
    layer.skipped.push_back({c.points.size(), distance(c.points.back().xy, c.points.front().xy)});
  }
}

// Do any two segments of the layer's loops meet, other than consecutive segments of one loop
// at their shared point? Decided exactly (the geometry kernel's segments_meet and folds_back),
// after a box filter.
bool loops_meet(const Layer& layer) {
  struct Ref {
    std::uint32_t loop, segment;
  };
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, Ref>;
  std::vector<Box> boxes;
  for (std::uint32_t l = 0; l < layer.loops.size(); ++l) {
    const auto& pts = layer.loops[l].points;
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      const Vec2& a = pts[i].xy;
      const Vec2& b = pts[(i + 1) % pts.size()].xy;
      double lo[2] = {std::min(a[0], b[0]), std::min(a[1], b[1])};
      double hi[2] = {std::max(a[0], b[0]), std::max(a[1], b[1])};
      boxes.emplace_back(lo, hi, Ref{l, i});
    }
  }
  bool meet = false;
  auto point = [&layer](std::uint32_t loop, std::uint32_t i) -> const Vec2& {
    const auto& pts = layer.loops[loop].points;
    return pts[i % pts.size()].xy;
  };
  auto check = [&](const Box& x, const Box& y) {
    if (meet) return;
    const Ref &a = x.info(), &b = y.info();
    if (a.loop == b.loop) {
      const std::uint32_t n = static_cast<std::uint32_t>(layer.loops[a.loop].points.size());
      const std::uint32_t d = (a.segment + n - b.segment) % n;
      if (d == 1 || d == n - 1) {
        // Neighbours share a point; they meet elsewhere only when the outline folds back.
        // Exact: collinear pieces run opposite ways when their ends compare the other way round.
        const std::uint32_t first = d == 1 ? b.segment : a.segment;
        const Vec2 &p = point(a.loop, first), &q = point(a.loop, first + 1), &r = point(a.loop, first + 2);
        if (polygon::orientation(p, q, r) == 0 && polygon::compare_xy(p, q) != polygon::compare_xy(q, r)) meet = true;
        return;
      }
    }
    if (polygon::segments_meet(point(a.loop, a.segment), point(a.loop, a.segment + 1), point(b.loop, b.segment),
                               point(b.loop, b.segment + 1))) {
      meet = true;
    }
  };
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), check);
  return meet;
}

// With no two loops meeting, a loop bounds the positive-winding region only when the winding
// number just inside it and just outside it differ in being positive (a shell inside another
// shell of the same orientation does not). Exact: winding numbers at a loop's vertex, which
// lies on no other loop.
void drop_interior_loops(Layer& layer) {
  std::vector<std::vector<Vec2>> rings;
  for (const Loop& loop : layer.loops) rings.push_back(xy_of(loop.points));
  std::vector<std::uint8_t> boundary(layer.loops.size(), 0);
  for (std::size_t i = 0; i < layer.loops.size(); ++i) {
    const Vec2& p = layer.loops[i].points.front().xy;
    int outside = 0;
    for (std::size_t j = 0; j < layer.loops.size(); ++j)
      if (j != i) outside += polygon::winding_number(rings[j], p);
    const int inside = outside + (layer.loops[i].area > 0 ? 1 : -1);
    boundary[i] = (inside > 0) != (outside > 0);
  }
  std::vector<Loop> kept;
  for (std::size_t i = 0; i < layer.loops.size(); ++i)
    if (boundary[i]) kept.push_back(std::move(layer.loops[i]));
  layer.loops = std::move(kept);
}

// Loops that cross or overlap (intersecting shells, a scan in pieces, a self-intersecting mesh)
// are replaced by the boundary of their positive-winding region. Edges keep the provenance of
// the segment they lie on; points where outlines cross get halfedge kNone.
void resolve_crossing_loops(Layer& layer, Arithmetic arithmetic) {
  std::vector<polygon::Ring> rings;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> origin;  // ring edge id -> (loop, segment)
  for (std::uint32_t l = 0; l < layer.loops.size(); ++l) {
    polygon::Ring ring;
    for (std::uint32_t i = 0; i < layer.loops[l].points.size(); ++i) {
      ring.points.push_back(layer.loops[l].points[i].xy);
      ring.ids.push_back(static_cast<std::uint32_t>(origin.size()));
      origin.emplace_back(l, i);
    }
    rings.push_back(std::move(ring));
  }
  std::vector<Loop> loops;
  for (const polygon::Ring& ring : polygon::resolve_positive_winding(rings, nullptr, arithmetic)) {
    Loop loop;
    const std::size_t n = ring.points.size();
    for (std::size_t i = 0; i < n; ++i) {
      const auto [l, s] = origin[ring.ids[i]];
      const Loop& from = layer.loops[l];
      const Vec2& a = from.points[s].xy;
      const Vec2& b = from.points[(s + 1) % from.points.size()].xy;
      const Vec2& p = ring.points[i];
      const Vec2& q = ring.points[(i + 1) % n];
      OutlinePoint point;
      if (p == a) {
        point = from.points[s];
      } else if (p == b) {
        point = from.points[(s + 1) % from.points.size()];
      } else {
        // Not an end of the segment it starts: perhaps an end of the one it closes (where a
        // fold or a shared piece was cut away, at a vertex on the plane); else where two
        // outlines cross, inside a face, on no mesh edge.
        const auto [pl, ps] = origin[ring.ids[(i + n - 1) % n]];
        const Loop& before = layer.loops[pl];
        const std::size_t m = before.points.size();
        if (before.points[ps].xy == p) {
          point = before.points[ps];
        } else if (before.points[(ps + 1) % m].xy == p) {
          point = before.points[(ps + 1) % m];
        } else {
          point.xy = p;
        }
      }
      auto along = [&a, &b](const Vec2& x) {
        const double dx = b[0] - a[0], dy = b[1] - a[1];
        return ((x[0] - a[0]) * dx + (x[1] - a[1]) * dy) / (dx * dx + dy * dy);
      };
      OutlineSegment segment = from.segments[s];
      const OutlineSegment& source = from.segments[s];
      const double t0 = along(p), t1 = along(q);
      segment.uv_begin = {source.uv_begin[0] + t0 * (source.uv_end[0] - source.uv_begin[0]),
                          source.uv_begin[1] + t0 * (source.uv_end[1] - source.uv_begin[1])};
      segment.uv_end = {source.uv_begin[0] + t1 * (source.uv_end[0] - source.uv_begin[0]),
                        source.uv_begin[1] + t1 * (source.uv_end[1] - source.uv_begin[1])};
      loop.closed_gap = loop.closed_gap || from.closed_gap;
      loop.points.push_back(point);
      loop.segments.push_back(segment);
    }
    loop.area = signed_area(loop.points);
    loops.push_back(std::move(loop));
  }
  layer.loops = std::move(loops);
}

// Outer loops are the counter-clockwise ones; each clockwise loop is a hole of the smallest
// outer loop around it (the geometry kernel's nest, exact).
void nest(Layer& layer) {
  std::vector<std::vector<Vec2>> rings;
  std::vector<const std::vector<Vec2>*> refs;
  rings.reserve(layer.loops.size());
  for (const Loop& loop : layer.loops) rings.push_back(xy_of(loop.points));
  for (const auto& r : rings) refs.push_back(&r);
  layer.polygons.clear();
  for (const polygon::Nest& n : polygon::nest(refs)) layer.polygons.push_back({n.outer, n.holes});
}

}  // namespace

// What every range of layers shares: the planes and the faces of each layer.
struct Slicer::Impl {
  Impl(const mesh::TexturedMesh& mesh, const SliceOptions& o, std::vector<std::uint32_t> adjacency)
      : m(mesh), options(o), computed(std::move(adjacency)), c{mesh, computed.empty() ? mesh.opposite_corner : computed} {}

  const mesh::TexturedMesh& m;
  SliceOptions options;
  std::vector<std::uint32_t> computed;  // adjacency, when the mesh came without it
  Context c;
  std::vector<Layer> planes;
  std::vector<std::uint32_t> bucket;   // faces by the layers whose plane they cross (compressed rows)
  std::vector<std::size_t> offset;
  bool known_simple = false;
  std::vector<std::pair<std::string, double>> timings_s;
};

Slicer::Slicer(const mesh::TexturedMesh& m, const SliceOptions& options) {
  using clock = std::chrono::steady_clock;
  auto last = clock::now();
  double z_max = -INFINITY;
  for (const auto& p : m.positions) z_max = std::max(z_max, p[2]);
  std::vector<Layer> planes = layer_planes(m.positions.empty() ? 0.0 : z_max, options);  // validates the options
  // load_mesh fills the adjacency; a mesh made by hand gets it here.
  std::vector<std::uint32_t> computed;
  if (m.opposite_corner.size() != 3 * m.triangles.size()) computed = mesh::opposite_corners(m);
  impl_ = std::make_unique<Impl>(m, options, std::move(computed));
  Impl& d = *impl_;
  d.planes = std::move(planes);
  auto mark = [&d, &last](const char* step) {
    const auto now = clock::now();
    d.timings_s.emplace_back(step, std::chrono::duration<double>(now - last).count());
    last = now;
  };

  // Faces by the layers whose plane they cross: zmin < plane <= zmax (compressed rows).
  std::vector<double> z(d.planes.size());
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = d.planes[k].z;
  std::vector<std::uint32_t> first(m.triangles.size()), last_layer(m.triangles.size());
  d.offset.assign(z.size() + 1, 0);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    double lo = INFINITY, hi = -INFINITY;
    for (auto v : m.triangles[t]) {
      lo = std::min(lo, m.positions[v][2]);
      hi = std::max(hi, m.positions[v][2]);
    }
    first[t] = static_cast<std::uint32_t>(std::upper_bound(z.begin(), z.end(), lo) - z.begin());
    last_layer[t] = static_cast<std::uint32_t>(std::upper_bound(z.begin(), z.end(), hi) - z.begin());
    for (std::uint32_t k = first[t]; k < last_layer[t]; ++k) ++d.offset[k + 1];
  }
  for (std::size_t k = 0; k < z.size(); ++k) d.offset[k + 1] += d.offset[k];
  d.bucket.resize(d.offset.back());
  {
    std::vector<std::size_t> fill(d.offset.begin(), d.offset.end() - 1);
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      for (std::uint32_t k = first[t]; k < last_layer[t]; ++k) d.bucket[fill[k]++] = static_cast<std::uint32_t>(t);
  }
  mark("buckets");
  // A mesh the loader found free of self-intersections has outlines that never cross.
  d.known_simple = m.report.self_intersecting == std::optional<bool>(false);
}

Slicer::~Slicer() = default;

std::size_t Slicer::layer_count() const { return impl_->planes.size(); }

const std::vector<Layer>& Slicer::planes() const { return impl_->planes; }

const std::vector<std::pair<std::string, double>>& Slicer::timings_s() const { return impl_->timings_s; }

std::vector<Layer> Slicer::slice(std::size_t begin, std::size_t end) const {
  const Impl& d = *impl_;
  const mesh::TexturedMesh& m = d.m;
  const Context& c = d.c;
  end = std::min(end, d.planes.size());
  begin = std::min(begin, end);
  std::vector<Layer> layers(d.planes.begin() + static_cast<std::ptrdiff_t>(begin),
                            d.planes.begin() + static_cast<std::ptrdiff_t>(end));
  tbb::enumerable_thread_specific<std::vector<std::uint32_t>> stamps(
      [&m]() { return std::vector<std::uint32_t>(m.triangles.size(), kNone); });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<std::uint32_t>& stamp = stamps.local();
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      Layer& layer = layers[k - begin];
      const double z = layer.z;
      const auto layer_id = static_cast<std::uint32_t>(k);
      std::vector<Chain> open;
      std::vector<Chain> chains;
      const bool floating = d.options.arithmetic == Arithmetic::floating_point;
      if (floating) detail::floating_chains(m, d.bucket.data() + d.offset[k], d.offset[k + 1] - d.offset[k], z, chains, open);
      // Open chains first: they start where the outline enters the surface through a border.
      for (int pass = 0; pass < 2 && !floating; ++pass) {
        for (std::size_t i = d.offset[k]; i < d.offset[k + 1]; ++i) {
          const std::uint32_t f = d.bucket[i];
          if (stamp[f] == layer_id) continue;
          const std::uint32_t in = find_halfedge(c, f, z, /*entering=*/true);
          if (in == kNone) continue;
          if (pass == 0 && c.opposite[in] != mesh::kBorder) continue;
          Chain chain = walk(c, f, in, z, stamp, layer_id);
          drop_zero_length(chain);
          if (chain.closed) {
            if (chain.points.size() >= 3) chains.push_back(std::move(chain));
          } else if (chain.points.size() >= 2) {
            open.push_back(std::move(chain));
          }
        }
      }
      for (Chain& chain : chains) {
        Loop loop;
        loop.area = signed_area(chain.points);
        loop.points = std::move(chain.points);
        loop.segments = std::move(chain.segments);
        layer.loops.push_back(std::move(loop));
      }
      close_gaps(open, d.options.max_gap_mm, layer);
      // Outlines can only meet where the mesh intersects itself, across a joined gap, or at a
      // mesh vertex on the plane: a crossing strictly inside an edge lies on that edge's two
      // faces' segments alone, consecutive in one chain. At a vertex on the plane chains may
      // touch, and along an edge lying in the plane with both its faces below (a ridge) the
      // outline runs both ways: straight back in one loop (a fold of zero width) or in two
      // loops in opposite directions. These are resolved like crossings (where folds and
      // opposite pieces cancel), so a layer with a vertex on its plane is always checked.
      bool gap = false, vertex_on_plane = false;
      for (const Loop& loop : layer.loops) {
        gap = gap || loop.closed_gap;
        for (const OutlinePoint& p : loop.points) vertex_on_plane = vertex_on_plane || p.vertex != kNone;
      }
      const bool may_cross = !d.known_simple || gap || vertex_on_plane;
      if (floating && !layer.loops.empty()) {
        // The baseline trusts nothing it joined: every layer through its (floating) resolution.
        resolve_crossing_loops(layer, Arithmetic::floating_point);
        layer.resolved = true;
      } else if (may_cross && !layer.loops.empty() && loops_meet(layer)) {
        resolve_crossing_loops(layer, Arithmetic::exact);
        layer.resolved = true;
      } else if (layer.loops.size() > 1) {
        drop_interior_loops(layer);
      } else if (layer.loops.size() == 1 && layer.loops[0].area < 0) {
        layer.loops.clear();  // a lone clockwise loop bounds nothing of positive winding
      }
      nest(layer);
    }
  });
  return layers;
}

void add_to_report(const Layer& layer, SliceReport& r) {
  ++r.layers;
  r.loops += layer.loops.size();
  for (const Loop& loop : layer.loops) {
    r.points += loop.points.size();
    r.closed_gaps += loop.closed_gap ? 1 : 0;
    for (const OutlinePoint& p : loop.points) r.vertices_on_planes += p.vertex != kNone ? 1 : 0;
  }
  r.skipped_open += layer.skipped.size();
  r.resolved_layers += layer.resolved ? 1 : 0;
  for (const OpenOutline& s : layer.skipped) {
    r.skipped.push_back({layer.index, layer.z, s.points, s.gap_mm});
    if (r.diagnostics.size() < 100) {
      r.diagnostics.push_back("layer " + std::to_string(layer.index) + " (z " + std::to_string(layer.z) +
                              " mm): open outline of " + std::to_string(s.points) + " points with a gap of " +
                              std::to_string(s.gap_mm) + " mm skipped");
    }
  }
}

std::vector<std::string> warning_summary(const SliceReport& r) {
  std::vector<std::string> out;
  if (r.skipped.empty()) return out;
  const SkippedOutline* widest = &r.skipped[0];
  std::size_t layers = 0, first = r.skipped[0].layer, last = first, previous = static_cast<std::size_t>(-1);
  for (const SkippedOutline& s : r.skipped) {
    if (s.gap_mm > widest->gap_mm) widest = &s;
    if (s.layer != previous) ++layers;
    previous = s.layer;
    first = std::min(first, s.layer), last = std::max(last, s.layer);
  }
  const auto mm = [](double v) {
    std::ostringstream t;
    t << std::round(v * 1000) / 1000;
    return t.str();
  };
  std::ostringstream line;
  line << r.skipped.size() << " open outline" << (r.skipped.size() == 1 ? "" : "s") << " skipped on " << layers << " layer"
       << (layers == 1 ? "" : "s");
  if (layers > 1) line << " (" << first << " to " << last << ")";
  line << ", the widest gap " << mm(widest->gap_mm) << " mm (layer " << widest->layer << ", z " << mm(widest->z) << " mm, "
       << widest->points << " points): the surface has holes there; gaps up to max_gap are closed, wider ones are "
       << "left out";
  out.push_back(line.str());
  return out;
}

LayerStack slice_mesh(const mesh::TexturedMesh& m, const SliceOptions& options) {
  const Slicer slicer(m, options);
  if (options.progress) options.progress("slicing", 0.2);
  LayerStack stack;
  const auto start = std::chrono::steady_clock::now();
  stack.layers = slicer.slice(0, slicer.layer_count());
  stack.report.timings_s = slicer.timings_s();
  stack.report.timings_s.emplace_back("walk and nest",
                                      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  for (const Layer& layer : stack.layers) add_to_report(layer, stack.report);
  if (options.progress) options.progress("done", 1.0);
  return stack;
}

}  // namespace hatch3d::slice
