// SPDX-License-Identifier: GPL-3.0-or-later
// The positive-winding rule, exactly, with no arrangement: a box filter finds the edges that can
// meet, exact predicates decide which do, and only the rings that meet something are cut into
// a planar graph.
//
//  1. Boxes: per ring a tree over runs of 8 consecutive edges (a ring's edges follow each other
//     in space, so the runs' boxes are small), traversed against itself and against the trees
//     of the rings whose boxes overlap its own (CGAL's box_intersection_d on ring boxes). Each
//     pair of edges whose boxes overlap is decided with the kernel's exact orientation
//     (polygon.h: one filter with a proven bound, exact arithmetic behind it): no meeting, a proper crossing (a new vertex), a ring
//     vertex lying on the other edge, or a collinear overlap. Consecutive edges meet beyond
//     their shared vertex only when the ring folds back.
//  2. Rings are grouped into clusters connected by meetings. A ring that meets nothing (not even
//     itself) is simple and lies in one face of all the others: it bounds the positive region
//     iff the winding just inside and just outside it differ in being > 0. The winding outside
//     is the sum of the other rings' exact winding numbers at one of its vertices (only rings
//     whose boxes contain it).
//  3. The rings that meet something are cut at their meeting points (sorted along each edge by
//     exact parameters: interval filter, GMP rationals when it fails); equal points become one
//     vertex, coincident pieces one edge whose contribution is the sum of theirs (+1 each in its
//     own direction). Around vertices of degree > 2 the pieces are sorted by exact direction
//     (where just two edges cross, one orientation gives the order).
//  4. Each cluster is connected, so winding numbers spread over it through its faces from one
//     known face: the face to the left of the lexicographically smallest vertex is the
//     cluster's outside, whose winding is that of the other rings at that vertex.
//  5. The boundary is traced along halfedges with a positive face on the left and a non-positive
//     one on the right, turning through inside faces (so inside is always on the left: outers
//     counter-clockwise, holes clockwise), and split where it passes a vertex twice, so every
//     ring is simple. Crossing points are rounded once, to the nearest double (long double with
//     an error bound; GMP rationals when the bound cannot tell).
#include <CGAL/Gmpq.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/arithmetic.h"
#include "polygon/polygon.h"
#include "internal/resolve_simple_rings.h"

namespace hatch3d::polygon {
namespace {

using Exact = CGAL::Gmpq;
using Interval = CGAL::Interval_nt_advanced;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr int kUnset = std::numeric_limits<int>::min();

int sign(const Exact& x) { return CGAL::sign(x); }

// The floating-point baseline (Arithmetic::floating_point): orientations by
// floating_orientation (core/arithmetic.h), and the same tolerance for directions.
// Directions count as parallel when the second's tip lies within the tolerance of the first's line.
int sign_cross_floating(const Vec2& a1, const Vec2& b1, const Vec2& a2, const Vec2& b2) {
  const double ux = b1[0] - a1[0], uy = b1[1] - a1[1];
  const double det = ux * (b2[1] - a2[1]) - uy * (b2[0] - a2[0]);
  const double tolerance = kFloatingEpsilonMm * std::hypot(ux, uy);
  return det > tolerance ? 1 : (det < -tolerance ? -1 : 0);
}

struct EdgeBox {
  using NT = double;
  using ID = std::uint32_t;
  double lo[2], hi[2];
  std::uint32_t index;
  static int dimension() { return 2; }
  double min_coord(int d) const { return lo[d]; }
  double max_coord(int d) const { return hi[d]; }
  std::uint32_t id() const { return index; }
};

EdgeBox edge_box(const Vec2& a, const Vec2& b, std::uint32_t index) {
  return {{std::min(a[0], b[0]), std::min(a[1], b[1])}, {std::max(a[0], b[0]), std::max(a[1], b[1])}, index};
}

// A point inside an edge where something meets it: a ring vertex of another edge, or the
// crossing with another edge. Its parameter t along the edge (0 at the start, 1 at the end)
// is kept as an interval [lo, hi] for sorting; the exact value is computed when that fails.
struct Event {
  std::uint32_t edge, vertex, other;  // other: the crossing edge, or kNone for a ring vertex
  double lo = 0, hi = 0;
};

struct DisjointSets {
  std::vector<std::uint32_t> parent;
  std::uint32_t add() {
    parent.push_back(static_cast<std::uint32_t>(parent.size()));
    return parent.back();
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {  // the smaller index stays the root
    a = find(a);
    b = find(b);
    if (a < b) parent[b] = a;
    else if (b < a) parent[a] = b;
  }
};

// All the working memory of one resolution. One instance per thread is reused from call to
// call: its vectors keep their capacity, so a call on an input no bigger than an earlier one
// allocates nothing but its result (fresh pages cost more than the arithmetic here).
class Resolver {
 public:
  // rings_simple: every input ring is known to be simple (each is a ring of a resolved set), so
  // none is checked against itself; pairs of rings are all checked.
  std::vector<Ring> run(const std::vector<Ring>& rings, int min_winding, Arithmetic arithmetic, ResolveStats& stats,
                        bool rings_simple = false) {
    min_winding_ = min_winding;
    arithmetic_ = arithmetic;
    rings_simple_ = rings_simple;
    reset();
    load(rings);
    std::vector<Ring> out;
    if (pts_.empty()) return out;
    find_meetings();
    stats.crossings = meetings_;
    for (std::uint32_t e = 0; e < involved_.size(); ++e) stats.resolved_edges += involved_[e] != 0;
    for (std::uint32_t r = 0; r < ring_count(); ++r) stats.crossing_rings += crossing_ring_[r];
    outside_windings();
    // Rings that meet nothing: kept whole or dropped.
    for (std::uint32_t r = 0; r < ring_count(); ++r) {
      if (crossing_ring_[r]) continue;
      const int outside = outside_[clusters_.find(r)], inside = outside + ring_orientation(r);
      if ((inside >= min_winding_) == (outside >= min_winding_)) continue;
      Ring ring;
      ring.points.assign(pts_.begin() + begin_[r], pts_.begin() + begin_[r + 1]);
      ring.ids.assign(ids_.begin() + begin_[r], ids_.begin() + begin_[r + 1]);
      out.push_back(std::move(ring));
    }
    if (meetings_ > 0) resolve_clusters(out);
    return out;
  }

  // Memory (about 200 bytes a point) is kept for the next call only up to this many points.
  static constexpr std::size_t kKeep = std::size_t{1} << 18;
  std::size_t points() const { return pts_.size(); }

 private:
  int min_winding_ = 1;
  Arithmetic arithmetic_ = Arithmetic::exact;
  bool rings_simple_ = false;
  bool floating() const { return arithmetic_ == Arithmetic::floating_point; }
  int orient(const Vec2& p, const Vec2& q, const Vec2& r) const {
    return floating() ? floating_orientation(p, q, r) : orientation(p, q, r);
  }
  // orient() as a function object, for the kernel's winding_step.
  auto orienter() const {
    return [this](const Vec2& p, const Vec2& q, const Vec2& r) { return orient(p, q, r); };
  }
  int sign_cross(const Vec2& a1, const Vec2& b1, const Vec2& a2, const Vec2& b2) const {
    return floating() ? sign_cross_floating(a1, b1, a2, b2) : cross_sign(a1, b1, a2, b2);
  }
  // Input, without zero-length edges: ring r has points begin_[r] .. begin_[r + 1] - 1; edge i
  // runs from point i to point next_[i] and carries ids_[i].
  std::vector<Vec2> pts_;
  std::vector<std::uint32_t> ids_, next_, ring_of_, begin_{0};
  // Meetings. Per edge: kMeets if it meets another edge, kOverlaps too if it shares a segment with one
  // (only then can its pieces coincide with others'). Per ring: whether it meets anything.
  static constexpr std::uint8_t kMeets = 1, kOverlaps = 2;
  std::vector<std::uint8_t> involved_, crossing_ring_;
  std::vector<Event> events_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> crossing_edges_;  // per crossing vertex - N
  DisjointSets vertices_, clusters_;
  std::size_t meetings_ = 0;

  void reset() {
    pts_.clear();
    ids_.clear();
    begin_.assign(1, 0);
    events_.clear();
    crossing_edges_.clear();
    meetings_ = 0;
    boxes_.clear();
    nodes_.clear();
    root_.clear();
    ring_boxes_.clear();
    pieces_.clear();
    cuts_.clear();
    vertex_root_.clear();
  }

  std::uint32_t ring_count() const { return static_cast<std::uint32_t>(begin_.size() - 1); }
  std::uint32_t point_count() const { return static_cast<std::uint32_t>(pts_.size()); }

  void load(const std::vector<Ring>& rings) {
    std::size_t total = 0;
    for (const Ring& r : rings) total += r.points.size();
    pts_.reserve(total);
    ids_.reserve(total);
    for (const Ring& ring : rings) {
      const std::size_t n = ring.points.size(), first = pts_.size();
      for (std::size_t i = 0; i < n; ++i) {
        if (ring.points[i] == ring.points[(i + 1) % n]) continue;  // zero-length edge i
        pts_.push_back(ring.points[i]);
        ids_.push_back(i < ring.ids.size() ? ring.ids[i] : 0);
      }
      if (pts_.size() - first < 3) {  // a point or a segment there and back: winding 0 everywhere
        pts_.resize(first);
        ids_.resize(first);
        continue;
      }
      begin_.push_back(static_cast<std::uint32_t>(pts_.size()));
    }
    const std::uint32_t n = point_count();
    next_.resize(n);
    ring_of_.resize(n);
    for (std::uint32_t r = 0; r < ring_count(); ++r) {
      for (std::uint32_t i = begin_[r]; i < begin_[r + 1]; ++i) {
        next_[i] = i + 1 == begin_[r + 1] ? begin_[r] : i + 1;
        ring_of_[i] = r;
      }
    }
    involved_.assign(n, 0);
    crossing_ring_.assign(ring_count(), 0);
    vertices_.parent.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) vertices_.parent[i] = i;
    clusters_.parent.resize(ring_count());
    for (std::uint32_t r = 0; r < ring_count(); ++r) clusters_.parent[r] = r;
  }

  // ---- 1. Which edges meet, and where.

  // Boxes: one per edge, and per ring a tree over runs of consecutive edges (a ring's edges
  // follow each other in space, so the runs' boxes are small).
  struct Node {
    EdgeBox box;
    std::uint32_t first, last, left, right;  // edges first .. last - 1; left == kNone: a leaf
  };
  static constexpr std::uint32_t kLeaf = 8;
  std::vector<EdgeBox> boxes_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> root_;  // per ring
  std::vector<EdgeBox> ring_boxes_;  // per ring, its tree's root box
  std::vector<EdgeBox> scratch_boxes_, point_boxes_;

  static bool overlap(const EdgeBox& x, const EdgeBox& y) {
    return x.lo[0] <= y.hi[0] && y.lo[0] <= x.hi[0] && x.lo[1] <= y.hi[1] && y.lo[1] <= x.hi[1];
  }

  std::uint32_t build(std::uint32_t first, std::uint32_t last) {
    const std::uint32_t index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    Node node{boxes_[first], first, last, kNone, kNone};
    if (last - first <= kLeaf) {
      for (std::uint32_t e = first + 1; e < last; ++e) {
        for (int d = 0; d < 2; ++d) {
          node.box.lo[d] = std::min(node.box.lo[d], boxes_[e].lo[d]);
          node.box.hi[d] = std::max(node.box.hi[d], boxes_[e].hi[d]);
        }
      }
    } else {
      node.left = build(first, first + (last - first) / 2);
      node.right = build(first + (last - first) / 2, last);
      const EdgeBox &l = nodes_[node.left].box, &r = nodes_[node.right].box;
      for (int d = 0; d < 2; ++d) {
        node.box.lo[d] = std::min(l.lo[d], r.lo[d]);
        node.box.hi[d] = std::max(l.hi[d], r.hi[d]);
      }
    }
    nodes_[index] = node;
    return index;
  }

  void self(std::uint32_t n) {
    const Node& node = nodes_[n];
    if (node.left == kNone) {
      for (std::uint32_t e = node.first; e < node.last; ++e)
        for (std::uint32_t f = e + 1; f < node.last; ++f)
          if (overlap(boxes_[e], boxes_[f])) decide(e, f);
      return;
    }
    self(node.left);
    self(node.right);
    cross(node.left, node.right);
  }

  void cross(std::uint32_t m, std::uint32_t n) {
    const Node &a = nodes_[m], &b = nodes_[n];
    if (!overlap(a.box, b.box)) return;
    const bool leaf_a = a.left == kNone, leaf_b = b.left == kNone;
    if (leaf_a && leaf_b) {
      for (std::uint32_t e = a.first; e < a.last; ++e) {
        if (!overlap(boxes_[e], b.box)) continue;
        for (std::uint32_t f = b.first; f < b.last; ++f)
          if (overlap(boxes_[e], boxes_[f])) decide(e, f);
      }
      return;
    }
    const double size_a = (a.box.hi[0] - a.box.lo[0]) + (a.box.hi[1] - a.box.lo[1]);
    const double size_b = (b.box.hi[0] - b.box.lo[0]) + (b.box.hi[1] - b.box.lo[1]);
    if (leaf_b || (!leaf_a && size_a >= size_b)) {
      cross(a.left, n);
      cross(nodes_[m].right, n);
    } else {
      cross(m, b.left);
      cross(m, nodes_[n].right);
    }
  }

  void find_meetings() {
    boxes_.reserve(pts_.size());
    for (std::uint32_t e = 0; e < point_count(); ++e) boxes_.push_back(edge_box(pts_[e], pts_[next_[e]], e));
    nodes_.reserve(2 * (pts_.size() / kLeaf + ring_count()));
    for (std::uint32_t r = 0; r < ring_count(); ++r) {
      root_.push_back(build(begin_[r], begin_[r + 1]));
      ring_boxes_.push_back(nodes_[root_.back()].box);
      ring_boxes_.back().index = r;
    }
    // A simple ring meets itself only where consecutive edges share their vertex, which self()
    // would confirm edge pair by edge pair (a third of a Boolean operation's time).
    if (!rings_simple_)
      for (std::uint32_t r = 0; r < ring_count(); ++r) self(root_[r]);
    if (ring_count() > 1) {
      scratch_boxes_.assign(ring_boxes_.begin(), ring_boxes_.end());  // box_intersection_d reorders
      CGAL::box_self_intersection_d(scratch_boxes_.begin(), scratch_boxes_.end(),
                                    [this](const EdgeBox& x, const EdgeBox& y) { cross(root_[x.index], root_[y.index]); });
    }
    if (meetings_ == 0) return;
    parameters();
    sort_events();
  }

  void meet(std::uint32_t e, std::uint32_t f) {
    ++meetings_;
    involved_[e] |= kMeets;
    involved_[f] |= kMeets;
    crossing_ring_[ring_of_[e]] = crossing_ring_[ring_of_[f]] = 1;
    clusters_.unite(ring_of_[e], ring_of_[f]);
  }

  // Ring vertex q lies on edge e (possibly at one of its ends).
  void vertex_on(std::uint32_t e, std::uint32_t q) {
    if (pts_[q] == pts_[e]) {
      vertices_.unite(q, e);
    } else if (pts_[q] == pts_[next_[e]]) {
      vertices_.unite(q, next_[e]);
    } else {
      events_.push_back({e, q, kNone});
    }
  }

  void decide(std::uint32_t e, std::uint32_t f) {
    if (next_[e] == f) return consecutive(e, f);
    if (next_[f] == e) return consecutive(f, e);
    const Vec2 &a = pts_[e], &b = pts_[next_[e]], &c = pts_[f], &d = pts_[next_[f]];
    const int o1 = orient(a, b, c), o2 = orient(a, b, d);
    if (o1 * o2 > 0) return;
    const int o3 = orient(c, d, a), o4 = orient(c, d, b);
    if (o3 * o4 > 0) return;
    if (o1 == 0 && o2 == 0) return collinear(e, f);
    // One common point: an end of one edge lying on the other, or a proper crossing.
    if (o1 == 0) {
      vertex_on(e, f);
    } else if (o2 == 0) {
      vertex_on(e, next_[f]);
    } else if (o3 == 0) {
      vertex_on(f, e);
    } else if (o4 == 0) {
      vertex_on(f, next_[e]);
    } else {
      const std::uint32_t x = vertices_.add();
      crossing_edges_.emplace_back(e, f);
      events_.push_back({e, x, f});
      events_.push_back({f, x, e});
    }
    meet(e, f);
  }

  // Edge e ends where edge f starts: they meet elsewhere only if the ring folds back.
  void consecutive(std::uint32_t e, std::uint32_t f) {
    if (next_[f] == e) return;  // a two-edge ring (dropped on load): cannot happen
    const std::uint32_t ia = e, ib = f, id = next_[f];
    const Vec2 &a = pts_[ia], &b = pts_[ib], &d = pts_[id];
    if (orient(a, b, d) != 0 || compare_xy(a, b) != compare_xy(d, b)) return;
    if (a == d) {
      vertices_.unite(ia, id);
    } else if (strictly_between(a, d, b)) {
      events_.push_back({e, id, kNone});
    } else {
      events_.push_back({f, ia, kNone});
    }
    involved_[e] |= kOverlaps;
    involved_[f] |= kOverlaps;
    meet(e, f);
  }

  void collinear(std::uint32_t e, std::uint32_t f) {
    const std::size_t before = events_.size();
    const std::uint32_t ends_e[2] = {e, next_[e]}, ends_f[2] = {f, next_[f]};
    int shared_ends = 0;
    for (const std::uint32_t q : ends_f) {
      if (strictly_between(pts_[ends_e[0]], pts_[q], pts_[ends_e[1]])) {
        events_.push_back({e, q, kNone});
      } else if (pts_[q] == pts_[ends_e[0]] || pts_[q] == pts_[ends_e[1]]) {
        vertex_on(e, q);
        ++shared_ends;
      }
    }
    for (const std::uint32_t q : ends_e) {
      if (strictly_between(pts_[ends_f[0]], pts_[q], pts_[ends_f[1]])) events_.push_back({f, q, kNone});
    }
    if (events_.size() > before || shared_ends == 2) {  // a common segment
      involved_[e] |= kOverlaps;
      involved_[f] |= kOverlaps;
    }
    if (shared_ends > 0 || events_.size() > before) meet(e, f);
  }

  // Interval enclosures of every event's parameter (one rounding-mode switch for all).
  void parameters() {
    if (floating()) {  // one double per parameter, compared as it is
      for (Event& ev : events_) ev.lo = ev.hi = floating_parameter(ev);
      return;
    }
    CGAL::Protect_FPU_rounding<true> upward;
    for (Event& ev : events_) {
      const Vec2 &a = pts_[ev.edge], &b = pts_[next_[ev.edge]];
      Interval t;
      if (ev.other == kNone) {
        const int axis = a[0] != b[0] ? 0 : 1;
        const Vec2& q = pts_[ev.vertex];
        t = (Interval(q[axis]) - a[axis]) / (Interval(b[axis]) - a[axis]);
      } else {
        const Vec2 &c = pts_[ev.other], &d = pts_[next_[ev.other]];
        const Interval dx = Interval(d[0]) - c[0], dy = Interval(d[1]) - c[1];
        const Interval num = (Interval(c[0]) - a[0]) * dy - (Interval(c[1]) - a[1]) * dx;
        const Interval den = (Interval(b[0]) - a[0]) * dy - (Interval(b[1]) - a[1]) * dx;
        t = num / den;
      }
      ev.lo = t.inf();
      ev.hi = t.sup();
    }
  }

  double floating_parameter(const Event& ev) const {
    const Vec2 &a = pts_[ev.edge], &b = pts_[next_[ev.edge]];
    if (ev.other == kNone) {
      const int axis = a[0] != b[0] ? 0 : 1;
      return (pts_[ev.vertex][axis] - a[axis]) / (b[axis] - a[axis]);
    }
    const Vec2 &c = pts_[ev.other], &d = pts_[next_[ev.other]];
    const double dx = d[0] - c[0], dy = d[1] - c[1];
    return ((c[0] - a[0]) * dy - (c[1] - a[1]) * dx) / ((b[0] - a[0]) * dy - (b[1] - a[1]) * dx);
  }

  Exact exact_parameter(const Event& ev) const {
    const Vec2 &a = pts_[ev.edge], &b = pts_[next_[ev.edge]];
    if (ev.other == kNone) {
      const int axis = a[0] != b[0] ? 0 : 1;
      return (Exact(pts_[ev.vertex][axis]) - Exact(a[axis])) / (Exact(b[axis]) - Exact(a[axis]));
    }
    const Vec2 &c = pts_[ev.other], &d = pts_[next_[ev.other]];
    const Exact dx = Exact(d[0]) - Exact(c[0]), dy = Exact(d[1]) - Exact(c[1]);
    const Exact num = (Exact(c[0]) - Exact(a[0])) * dy - (Exact(c[1]) - Exact(a[1])) * dx;
    const Exact den = (Exact(b[0]) - Exact(a[0])) * dy - (Exact(b[1]) - Exact(a[1])) * dx;
    return num / den;
  }

  int compare_events(const Event& x, const Event& y) const {
    if (x.hi < y.lo) return -1;
    if (y.hi < x.lo) return 1;
    if (x.lo == x.hi && y.lo == y.hi) return 0;
    if (x.other == kNone && y.other == kNone) {
      // Two vertices on the same edge (collinear overlaps, repeated points): their order along
      // it is the order of one coordinate, exactly, with no division.
      const Vec2 &a = pts_[x.edge], &b = pts_[next_[x.edge]];
      const int axis = a[0] != b[0] ? 0 : 1;
      const double qx = pts_[x.vertex][axis], qy = pts_[y.vertex][axis];
      const int order = qx < qy ? -1 : (qy < qx ? 1 : 0);
      return b[axis] > a[axis] ? order : -order;
    }
    const Exact d = exact_parameter(x) - exact_parameter(y);
    return sign(d);
  }

  // Events grouped by edge (counting sort), each edge's sorted along it; equal points unite.
  std::vector<std::uint32_t> event_begin_, fill_;
  std::vector<Event> sorted_events_;
  void sort_events() {
    event_begin_.assign(pts_.size() + 1, 0);
    for (const Event& ev : events_) ++event_begin_[ev.edge + 1];
    for (std::size_t e = 0; e < pts_.size(); ++e) event_begin_[e + 1] += event_begin_[e];
    sorted_events_.resize(events_.size());
    fill_.assign(event_begin_.begin(), event_begin_.end() - 1);
    for (const Event& ev : events_) sorted_events_[fill_[ev.edge]++] = ev;
    events_.swap(sorted_events_);
    for (std::size_t e = 0; e < pts_.size(); ++e) {
      auto first = events_.begin() + event_begin_[e], last = events_.begin() + event_begin_[e + 1];
      if (last - first < 2) continue;
      std::sort(first, last, [this](const Event& x, const Event& y) { return compare_events(x, y) < 0; });
      for (auto it = first + 1; it != last; ++it) {
        if (compare_events(*(it - 1), *it) == 0) vertices_.unite((it - 1)->vertex, it->vertex);
      }
    }
  }

  // ---- 2. Winding numbers of the other clusters at one vertex of each ring's cluster.

  int ring_winding(std::uint32_t r, const Vec2& p) const {
    int w = 0;
    for (std::uint32_t i = begin_[r]; i < begin_[r + 1]; ++i) w += winding_step(pts_[i], pts_[next_[i]], p, orienter());
    return w;
  }

  // Orientation (+1 counter-clockwise) of a simple ring, at its lexicographically smallest vertex.
  int ring_orientation(std::uint32_t r) const {
    std::uint32_t m = begin_[r];
    for (std::uint32_t i = begin_[r] + 1; i < begin_[r + 1]; ++i)
      if (compare_xy(pts_[i], pts_[m]) < 0) m = i;
    const std::uint32_t prev = m == begin_[r] ? begin_[r + 1] - 1 : m - 1;
    return orient(pts_[prev], pts_[m], pts_[next_[m]]);
  }

  // Per cluster (by root): its lexicographically smallest point, and the winding number there
  // of the rings of all other clusters (they do not meet it: the winding just outside it).
  std::vector<std::uint32_t> cluster_min_, roots_;
  std::vector<int> outside_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> tests_;  // (ring, cluster)

  void outside_windings() {
    const std::uint32_t rings = ring_count();
    cluster_min_.assign(rings, kNone);
    outside_.assign(rings, 0);
    roots_.clear();
    for (std::uint32_t r = 0; r < rings; ++r) {
      const std::uint32_t c = clusters_.find(r);
      if (c == r) roots_.push_back(r);
      for (std::uint32_t i = begin_[r]; i < begin_[r + 1]; ++i)
        if (cluster_min_[c] == kNone || compare_xy(pts_[i], pts_[cluster_min_[c]]) < 0) cluster_min_[c] = i;
    }
    if (roots_.size() < 2) return;
    point_boxes_.clear();
    for (const std::uint32_t c : roots_) {
      const Vec2& p = pts_[cluster_min_[c]];
      point_boxes_.push_back({{p[0], p[1]}, {p[0], p[1]}, rings + c});
    }
    tests_.clear();
    scratch_boxes_.assign(ring_boxes_.begin(), ring_boxes_.end());
    CGAL::box_intersection_d(scratch_boxes_.begin(), scratch_boxes_.end(), point_boxes_.begin(), point_boxes_.end(),
                             [&](const EdgeBox& ring, const EdgeBox& point) {
                               const std::uint32_t c = point.index - rings;
                               if (clusters_.find(ring.index) != c) tests_.emplace_back(ring.index, c);
                             });
    // Ring by ring; a ring asked about many points gets an index of its edges by y (buckets).
    std::sort(tests_.begin(), tests_.end());
    for (std::size_t i = 0; i < tests_.size();) {
      const std::uint32_t r = tests_[i].first;
      std::size_t j = i;
      while (j < tests_.size() && tests_[j].first == r) ++j;
      if (j - i < 16 || !bucketed_windings(r, i, j)) {
        for (std::size_t k = i; k < j; ++k) outside_[tests_[k].second] += ring_winding(r, pts_[cluster_min_[tests_[k].second]]);
      }
      i = j;
    }
  }

  bool bucketed_windings(std::uint32_t r, std::size_t from, std::size_t to) {
    const std::uint32_t first = begin_[r], last = begin_[r + 1];
    const std::size_t size = last - first;
    double ylo = pts_[first][1], yhi = ylo;
    for (std::uint32_t i = first; i < last; ++i) {
      ylo = std::min(ylo, pts_[i][1]);
      yhi = std::max(yhi, pts_[i][1]);
    }
    const std::size_t buckets = std::max<std::size_t>(1, size / 4);
    const double scale = yhi > ylo ? static_cast<double>(buckets) / (yhi - ylo) : 0;
    auto bucket = [&](double y) {
      return std::min(buckets - 1, static_cast<std::size_t>(std::max(0.0, (y - ylo) * scale)));
    };
    std::vector<std::uint32_t> start(buckets + 1, 0);
    std::size_t entries = 0;
    for (std::uint32_t i = first; i < last; ++i) {
      const double a = pts_[i][1], b = pts_[next_[i]][1];
      const std::size_t lo = bucket(std::min(a, b)), hi = bucket(std::max(a, b));
      entries += hi - lo + 1;
      for (std::size_t k = lo; k <= hi; ++k) ++start[k + 1];
      if (entries > 16 * size) return false;  // long edges everywhere: not worth it
    }
    for (std::size_t k = 0; k < buckets; ++k) start[k + 1] += start[k];
    std::vector<std::uint32_t> edges(entries), fill(start.begin(), start.end() - 1);
    for (std::uint32_t i = first; i < last; ++i) {
      const double a = pts_[i][1], b = pts_[next_[i]][1];
      for (std::size_t k = bucket(std::min(a, b)), hi = bucket(std::max(a, b)); k <= hi; ++k) edges[fill[k]++] = i;
    }
    for (std::size_t t = from; t < to; ++t) {
      const Vec2& p = pts_[cluster_min_[tests_[t].second]];
      const std::size_t k = bucket(p[1]);
      int w = 0;
      for (std::uint32_t s = start[k]; s < start[k + 1]; ++s) w += winding_step(pts_[edges[s]], pts_[next_[edges[s]]], p, orienter());
      outside_[tests_[t].second] += w;
    }
    return true;
  }

  // ---- 3-5. The planar graph of the rings that meet something, its windings, its boundary.

  struct Piece {
    std::uint32_t u, v;  // graph vertices, in the direction of edge `edge`
    std::uint32_t edge, id;
    int contribution;  // winding left minus right, going u -> v
  };

  struct Cut {  // a piece of an edge that meets something, before coincident ones merge
    std::uint64_t key;  // its two vertices, smaller first
    std::uint32_t u, v, edge;
  };

  std::vector<Piece> pieces_;
  std::vector<Cut> cuts_;
  std::vector<std::uint32_t> source_, out_begin_, out_, pos_, next_of_, chain_, stack_, where_;
  std::vector<int> contribution_;  // per piece
  std::vector<std::uint32_t> graph_vertex_, vertex_root_;  // canonical vertex -> graph vertex -> canonical
  std::vector<std::uint8_t> sorted_, traced_;
  std::vector<int> winding_;  // per halfedge: the winding number of the face on its left
  std::vector<std::pair<std::uint32_t, std::uint32_t>> walk_;  // (vertex, id) of each halfedge

  std::uint32_t graph_vertex(std::uint32_t v) {
    v = vertices_.find(v);
    if (graph_vertex_[v] == kNone) {
      graph_vertex_[v] = static_cast<std::uint32_t>(vertex_root_.size());
      vertex_root_.push_back(v);
    }
    return graph_vertex_[v];
  }

  // The direction of halfedge h (from, to): along its piece's input edge, or against it.
  std::pair<const Vec2*, const Vec2*> direction(std::uint32_t h) const {
    const std::uint32_t e = pieces_[h / 2].edge;
    const Vec2 *a = &pts_[e], *b = &pts_[next_[e]];
    return h % 2 == 0 ? std::make_pair(a, b) : std::make_pair(b, a);
  }

  // Counter-clockwise from the positive x axis.
  bool angle_less(std::uint32_t g, std::uint32_t h) const {
    const auto [a1, b1] = direction(g);
    const auto [a2, b2] = direction(h);
    auto half = [](const Vec2& a, const Vec2& b) { return (b[1] > a[1] || (b[1] == a[1] && b[0] > a[0])) ? 0 : 1; };
    const int hg = half(*a1, *b1), hh = half(*a2, *b2);
    if (hg != hh) return hg < hh;
    return sign_cross(*a1, *b1, *a2, *b2) > 0;
  }

  void sort_around(std::uint32_t v) {
    if (sorted_[v]) return;
    sorted_[v] = 1;
    auto first = out_.begin() + out_begin_[v], last = out_.begin() + out_begin_[v + 1];
    const auto less = [this](std::uint32_t g, std::uint32_t h) { return angle_less(g, h); };
    // Floating-point signs need not be a strict weak order, which std::sort may read past.
    if (floating()) std::stable_sort(first, last, less);
    else std::sort(first, last, less);
    for (std::uint32_t k = out_begin_[v]; k < out_begin_[v + 1]; ++k) pos_[out_[k]] = k - out_begin_[v];
  }

  // The halfedge after h around the face on its left: the first one clockwise from h's twin
  // around h's target.
  std::uint32_t next(std::uint32_t h) const { return next_of_[h]; }

  int delta(std::uint32_t h) const { return h % 2 == 0 ? contribution_[h / 2] : -contribution_[h / 2]; }

  // A vertex where exactly two edges cross (and nothing else passes): its cyclic order follows
  // from one orientation. Returns false if v is not such a vertex.
  bool order_crossing(std::uint32_t v) {
    const std::uint32_t root = vertex_root_[v], first = out_begin_[v];
    if (root < point_count() || out_begin_[v + 1] - first != 4) return false;
    const auto [e, f] = crossing_edges_[root - point_count()];
    std::uint32_t slot[4];  // toward e's end, toward f's end, toward e's start, toward f's start
    for (std::uint32_t k = 0; k < 4; ++k) {
      const std::uint32_t h = out_[first + k], edge = pieces_[h / 2].edge;
      if (edge != e && edge != f) return false;
      slot[(edge == e ? 0 : 1) + (h % 2 == 0 ? 0 : 2)] = h;
    }
    // Counter-clockwise: if f's end is left of e, e forward, f forward, e back, f back.
    if (orient(pts_[e], pts_[next_[e]], pts_[next_[f]]) < 0) std::swap(slot[1], slot[3]);
    for (std::uint32_t k = 0; k < 4; ++k) {
      out_[first + k] = slot[k];
      pos_[slot[k]] = k;
    }
    return true;
  }

  // A vertex's point: a ring vertex's own, or a crossing rounded to the nearest double.
  Vec2 coordinates(std::uint32_t graph_v) const {
    const std::uint32_t v = vertex_root_[graph_v];
    if (v < point_count()) return pts_[v];
    const auto [e, f] = crossing_edges_[v - point_count()];
    const Vec2 &a = pts_[e], &b = pts_[next_[e]], &c = pts_[f], &d = pts_[next_[f]];
    Vec2 p;
    if (floating()) {
      const double t = floating_parameter({e, v, f});
      return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
    }
    if (crossing_fast(a, b, c, d, p)) return p;
    const Exact dx = Exact(d[0]) - Exact(c[0]), dy = Exact(d[1]) - Exact(c[1]);
    const Exact num = (Exact(c[0]) - Exact(a[0])) * dy - (Exact(c[1]) - Exact(a[1])) * dx;
    const Exact den = (Exact(b[0]) - Exact(a[0])) * dy - (Exact(b[1]) - Exact(a[1])) * dx;
    const Exact t = num / den;
    return {nearest(Exact(a[0]) + t * (Exact(b[0]) - Exact(a[0]))), nearest(Exact(a[1]) + t * (Exact(b[1]) - Exact(a[1])))};
  }

  // The crossing of lines ab and cd in long double with a bound on its error; true if that
  // bound shows which double is nearest (nearly always), false to compute exactly.
  static bool crossing_fast(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, Vec2& p) {
    using L = long double;
    if (std::numeric_limits<L>::digits < 64) return false;  // no x87 extended precision here
    const L u = std::numeric_limits<L>::epsilon() / 2;  // unit roundoff
    const L dx = L(d[0]) - c[0], dy = L(d[1]) - c[1];
    const L p1 = (L(c[0]) - a[0]) * dy, p2 = (L(c[1]) - a[1]) * dx;
    const L q1 = (L(b[0]) - a[0]) * dy, q2 = (L(b[1]) - a[1]) * dx;
    const L num = p1 - p2, den = q1 - q2;
    if (den == 0) return false;
    const L t = num / den;
    // Each difference, product and subtraction rounds once (relative u): errors of num, den, t.
    const L error_num = 3.1L * u * (std::fabs(p1) + std::fabs(p2)) + u * std::fabs(num);
    const L error_den = 3.1L * u * (std::fabs(q1) + std::fabs(q2)) + u * std::fabs(den);
    const L error_t = 1.01L * (error_num + std::fabs(t) * error_den) / std::fabs(den) + u * std::fabs(t);
    for (int i = 0; i < 2; ++i) {
      const L w = L(b[i]) - a[i], x = a[i] + t * w;
      const L error = 1.01L * (std::fabs(w) * error_t + 3 * u * std::fabs(t * w) + u * std::fabs(x));
      const double nearest_double = static_cast<double>(x);
      // Every value within the error must round to the same double: stay inside the midpoints.
      const L below = (L(nearest_double) + L(std::nextafter(nearest_double, -HUGE_VAL))) / 2;
      const L above = (L(nearest_double) + L(std::nextafter(nearest_double, HUGE_VAL))) / 2;
      if (!(x - error > below && x + error < above)) return false;
      p[i] = nearest_double;
    }
    return true;
  }

  // The double nearest to q (ties: either).
  static double nearest(const Exact& q) {
    const double d = CGAL::to_double(q);
    double best = d;
    Exact best_error = CGAL::abs(q - Exact(d));
    for (const double c : {std::nextafter(d, -HUGE_VAL), std::nextafter(d, HUGE_VAL)}) {
      const Exact error = CGAL::abs(q - Exact(c));
      if (error < best_error) {
        best = c;
        best_error = error;
      }
    }
    return best;
  }

  // Phases 3-5 on the rings that meet something, one function each over the members above.
  void resolve_clusters(std::vector<Ring>& out) {
    make_pieces();
    make_halfedges();
    order_around_vertices();
    spread_windings();
    trace_boundary(out);
  }

  // 3a. Pieces: whole edges that meet nothing, and the cut pieces of those that do; pieces of
  // edges that overlap others are merged where they coincide (their contributions add up).
  void make_pieces() {
    graph_vertex_.assign(vertices_.parent.size(), kNone);
    std::vector<Cut>& cuts = cuts_;
    std::vector<std::uint32_t>& chain = chain_;
    for (std::uint32_t r = 0; r < ring_count(); ++r) {
      if (!crossing_ring_[r]) continue;
      for (std::uint32_t e = begin_[r]; e < begin_[r + 1]; ++e) {
        if (!involved_[e]) {
          pieces_.push_back({graph_vertex(e), graph_vertex(next_[e]), e, ids_[e], 1});
          continue;
        }
        chain.clear();
        chain.push_back(graph_vertex(e));
        for (std::uint32_t k = event_begin_[e]; k < event_begin_[e + 1]; ++k) {
          const std::uint32_t v = graph_vertex(events_[k].vertex);
          if (v != chain.back()) chain.push_back(v);
        }
        chain.push_back(graph_vertex(next_[e]));
        for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
          const std::uint32_t u = chain[k], v = chain[k + 1];
          if (involved_[e] & kOverlaps) {
            cuts.push_back({(std::uint64_t{std::min(u, v)} << 32) | std::max(u, v), u, v, e});
          } else {
            pieces_.push_back({u, v, e, ids_[e], 1});
          }
        }
      }
    }
    std::sort(cuts.begin(), cuts.end(), [](const Cut& x, const Cut& y) { return x.key < y.key || (x.key == y.key && x.edge < y.edge); });
    for (std::size_t i = 0; i < cuts.size();) {
      Piece p{cuts[i].u, cuts[i].v, cuts[i].edge, ids_[cuts[i].edge], 0};
      std::size_t j = i;
      for (; j < cuts.size() && cuts[j].key == cuts[i].key; ++j) {
        p.contribution += cuts[j].u == p.u ? 1 : -1;
        p.id = std::min(p.id, ids_[cuts[j].edge]);
      }
      pieces_.push_back(p);
      i = j;
    }
  }

  std::uint32_t vertex_count() const { return static_cast<std::uint32_t>(vertex_root_.size()); }
  std::uint32_t halfedge_count() const { return static_cast<std::uint32_t>(2 * pieces_.size()); }

  // 3b. Halfedges 2p (u -> v) and 2p + 1 (v -> u), grouped by source vertex.
  void make_halfedges() {
    const std::uint32_t nv = vertex_count(), nh = halfedge_count();
    source_.resize(nh);
    out_begin_.assign(nv + 1, 0);
    for (std::uint32_t p = 0; p < pieces_.size(); ++p) {
      source_[2 * p] = pieces_[p].u;
      source_[2 * p + 1] = pieces_[p].v;
      ++out_begin_[pieces_[p].u + 1];
      ++out_begin_[pieces_[p].v + 1];
    }
    for (std::uint32_t v = 0; v < nv; ++v) out_begin_[v + 1] += out_begin_[v];
    out_.resize(nh);
    pos_.resize(nh);
    fill_.assign(out_begin_.begin(), out_begin_.end() - 1);
    for (std::uint32_t h = 0; h < nh; ++h) {
      pos_[h] = fill_[source_[h]] - out_begin_[source_[h]];
      out_[fill_[source_[h]]++] = h;
    }
  }

  // 3c. Around each vertex: counter-clockwise (only the cyclic order matters but at the
  // clusters' smallest vertices, where phase 4 starts); then the face-walking successor of
  // every halfedge.
  void order_around_vertices() {
    const std::uint32_t nv = vertex_count(), nh = halfedge_count();
    sorted_.assign(nv, 0);
    for (std::uint32_t v = 0; v < nv; ++v)
      if (out_begin_[v + 1] - out_begin_[v] > 2 && !order_crossing(v)) sort_around(v);
    for (std::uint32_t r = 0; r < ring_count(); ++r)
      if (crossing_ring_[r] && clusters_.find(r) == r) sort_around(graph_vertex(cluster_min_[r]));
    next_of_.resize(nh);
    for (std::uint32_t v = 0; v < nv; ++v) {
      const std::uint32_t first = out_begin_[v], deg = out_begin_[v + 1] - first;
      for (std::uint32_t k = 0; k < deg; ++k) next_of_[out_[first + k] ^ 1u] = out_[first + (k + deg - 1) % deg];
    }
    contribution_.resize(pieces_.size());
    for (std::size_t p = 0; p < pieces_.size(); ++p) contribution_[p] = pieces_[p].contribution;
  }

  // 4. Windings, cluster by cluster, from the face left of the smallest vertex.
  void spread_windings() {
    std::vector<int>& w = winding_;
    w.assign(halfedge_count(), kUnset);
    std::vector<std::uint32_t>& stack = stack_;
    for (std::uint32_t r = 0; r < ring_count(); ++r) {
      if (!crossing_ring_[r] || clusters_.find(r) != r) continue;
      const std::uint32_t v = graph_vertex(cluster_min_[r]);
      // All pieces leave v rightwards or straight up; the face around the leftward direction
      // is left of the last one in the upper half-plane, or of the last one if none is.
      std::uint32_t anchor = out_[out_begin_[v + 1] - 1];
      for (std::uint32_t k = out_begin_[v]; k < out_begin_[v + 1]; ++k) {
        const auto [a, b] = direction(out_[k]);
        if ((*b)[1] > (*a)[1] || ((*b)[1] == (*a)[1] && (*b)[0] > (*a)[0])) anchor = out_[k];
      }
      w[anchor] = outside_[r];
      stack.push_back(anchor);
      while (!stack.empty()) {
        const std::uint32_t h = stack.back();
        stack.pop_back();
        const std::uint32_t t = h ^ 1u, n = next(h);
        if (w[t] == kUnset) {
          w[t] = w[h] - delta(h);
          stack.push_back(t);
        }
        if (w[n] == kUnset) {
          w[n] = w[h];
          stack.push_back(n);
        }
      }
    }
  }

  // Halfedge h has the region (winding >= min_winding) on its left and not on its right.
  bool on_boundary(std::uint32_t h) const { return winding_[h] >= min_winding_ && winding_[h ^ 1u] < min_winding_; }

  // The walk from walk_[from] on as a ring of `out` (crossings rounded; points that round
  // together merged); the walk is cut back to `from`.
  void emit(std::size_t from, std::vector<Ring>& out) {
    Ring ring;
    ring.points.reserve(walk_.size() - from);
    ring.ids.reserve(walk_.size() - from);
    for (std::size_t k = from; k < walk_.size(); ++k) {
      where_[walk_[k].first] = kNone;
      const Vec2 p = coordinates(walk_[k].first);
      if (!ring.points.empty() && ring.points.back() == p) {  // two crossings rounded together
        ring.ids.back() = walk_[k].second;
        continue;
      }
      ring.points.push_back(p);
      ring.ids.push_back(walk_[k].second);
    }
    while (ring.points.size() > 1 && ring.points.back() == ring.points.front()) {
      ring.points.pop_back();
      ring.ids.pop_back();
    }
    walk_.resize(from);
    if (ring.points.size() >= 3) out.push_back(std::move(ring));
  }

  // 5. The boundary: along halfedges with the region on the left, turning through inside
  // faces; a walk back at a vertex it passed is split there, so every ring is simple.
  void trace_boundary(std::vector<Ring>& out) {
    const std::uint32_t nh = halfedge_count();
    traced_.assign(nh, 0);
    where_.assign(vertex_count(), kNone);
    // Exact decisions make every walk close, turning at most once round a vertex per step;
    // inconsistent (floating-point) ones can miss: stop with an error instead of hanging.
    auto lost = []() { throw std::runtime_error("positive-winding resolution: the boundary walk does not close"); };
    for (std::uint32_t start = 0; start < nh; ++start) {
      if (traced_[start] || !on_boundary(start)) continue;
      walk_.clear();
      std::uint32_t h = start;
      std::uint32_t steps = 0;
      do {
        if (++steps > nh) lost();
        traced_[h] = 1;
        const std::uint32_t v = source_[h];
        if (where_[v] != kNone) emit(where_[v], out);  // back at a vertex: that loop is a ring of its own
        where_[v] = static_cast<std::uint32_t>(walk_.size());
        walk_.emplace_back(v, pieces_[h / 2].id);
        std::uint32_t n = next(h);
        const std::uint32_t around = source_[n], degree = out_begin_[around + 1] - out_begin_[around];
        for (std::uint32_t turns = 0; !on_boundary(n); ++turns) {
          if (turns > degree) lost();
          n = next(n ^ 1u);
        }
        h = n;
      } while (h != start);
      emit(0, out);
    }
  }
};

}  // namespace

std::vector<Ring> resolve_positive_winding(const std::vector<Ring>& rings, ResolveStats* stats, Arithmetic arithmetic) {
  return resolve_winding_at_least(rings, 1, stats, arithmetic);
}

namespace {

std::vector<Ring> resolve(const std::vector<Ring>& rings, int min_winding, ResolveStats* stats, Arithmetic arithmetic,
                          bool rings_simple) {
  if (min_winding < 1) throw std::invalid_argument("resolve_winding_at_least: min_winding must be >= 1");
  thread_local Resolver resolver;
  ResolveStats local;
  std::vector<Ring> out = resolver.run(rings, min_winding, arithmetic, local, rings_simple);
  // Crossing points were rounded to doubles. In a needle thinner than that rounding the rounded
  // boundary can cross itself; the output is then resolved again (its own winding is 1 inside)
  // until nothing meets, every ring checked against itself too. Usually the first check finds
  // nothing and keeps every ring whole. (The floating-point baseline has no such check: it takes
  // its first answer, as code that trusts its tolerance does.)
  const bool check = arithmetic == Arithmetic::exact;
  for (int pass = 0, crossed = check && local.crossings > 0; crossed && pass < 8; ++pass) {
    ResolveStats again;
    out = resolver.run(out, 1, arithmetic, again);
    crossed = again.crossings > 0;
  }
  if (stats) *stats = local;
  if (resolver.points() > Resolver::kKeep) resolver = Resolver();  // do not keep a huge workspace
  return out;
}

}  // namespace

std::vector<Ring> resolve_winding_at_least(const std::vector<Ring>& rings, int min_winding, ResolveStats* stats,
                                           Arithmetic arithmetic) {
  return resolve(rings, min_winding, stats, arithmetic, false);
}

namespace detail {
std::vector<Ring> resolve_simple_rings(const std::vector<Ring>& rings, int min_winding) {
  return resolve(rings, min_winding, nullptr, Arithmetic::exact, true);
}
}  // namespace detail

}  // namespace hatch3d::polygon
