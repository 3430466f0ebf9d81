// SPDX-License-Identifier: GPL-3.0-or-later
// An exact check of boundaries (see polygon.h), written apart from the resolution so that it
// can judge it: a box filter, then CGAL's exact predicates on every pair of edges that might meet.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <sstream>

#include "polygon/polygon.h"

namespace hatch3d::polygon {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

K::Point_2 point(const Vec2& p) { return {p[0], p[1]}; }

struct Box {
  using NT = double;
  using ID = std::size_t;
  double lo[2], hi[2];
  std::size_t ring, edge, index;
  static int dimension() { return 2; }
  double min_coord(int d) const { return lo[d]; }
  double max_coord(int d) const { return hi[d]; }
  std::size_t id() const { return index; }
};

// Two collinear segments that meet share more than a point.
bool collinear_overlap(const K::Segment_2& s, const K::Segment_2& t) {
  auto inside = [](const K::Segment_2& u, const K::Point_2& p) {
    return CGAL::collinear_are_strictly_ordered_along_line(u.source(), p, u.target());
  };
  return inside(s, t.source()) || inside(s, t.target()) || inside(t, s.source()) || inside(t, s.target()) ||
         (s.source() == t.source() && s.target() == t.target()) || (s.source() == t.target() && s.target() == t.source());
}

}  // namespace

std::string boundary_problem(const std::vector<Ring>& rings) {
  std::ostringstream problem;
  auto at = [&rings](std::size_t r, std::size_t i) -> const Vec2& { return rings[r].points[i % rings[r].points.size()]; };
  std::vector<Box> boxes;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const std::size_t n = rings[r].points.size();
    if (n < 3) return "ring " + std::to_string(r) + " has fewer than 3 points";
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 &a = at(r, i), &b = at(r, i + 1);
      if (a == b) return "ring " + std::to_string(r) + " has a zero-length edge " + std::to_string(i);
      boxes.push_back({{std::min(a[0], b[0]), std::min(a[1], b[1])}, {std::max(a[0], b[0]), std::max(a[1], b[1])},
                       r, i, boxes.size()});
    }
  }
  auto check = [&](const Box& x, const Box& y) {
    if (!problem.str().empty()) return;
    const K::Segment_2 s(point(at(x.ring, x.edge)), point(at(x.ring, x.edge + 1)));
    const K::Segment_2 t(point(at(y.ring, y.edge)), point(at(y.ring, y.edge + 1)));
    if (x.ring == y.ring) {
      const std::size_t n = rings[x.ring].points.size();
      const bool x_then_y = (x.edge + 1) % n == y.edge, y_then_x = (y.edge + 1) % n == x.edge;
      if (x_then_y || y_then_x) {
        // Consecutive: they share a vertex, and must meet nowhere else (no folding back).
        const K::Segment_2& first = x_then_y ? s : t;
        const K::Segment_2& second = x_then_y ? t : s;
        if (CGAL::collinear(first.source(), first.target(), second.target()) &&
            !CGAL::collinear_are_strictly_ordered_along_line(first.source(), first.target(), second.target())) {
          problem << "ring " << x.ring << " folds back at edges " << x.edge << " and " << y.edge;
        }
        return;
      }
      if (CGAL::do_intersect(s, t)) problem << "ring " << x.ring << " is not simple: edges " << x.edge << " and " << y.edge << " meet";
      return;
    }
    if (!CGAL::do_intersect(s, t)) return;
    const int o1 = CGAL::orientation(s.source(), s.target(), t.source());
    const int o2 = CGAL::orientation(s.source(), s.target(), t.target());
    const int o3 = CGAL::orientation(t.source(), t.target(), s.source());
    const int o4 = CGAL::orientation(t.source(), t.target(), s.target());
    if (o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) {
      problem << "rings " << x.ring << " and " << y.ring << " cross (edges " << x.edge << " and " << y.edge << ")";
    } else if (o1 == 0 && o2 == 0 && collinear_overlap(s, t)) {
      problem << "rings " << x.ring << " and " << y.ring << " share a segment (edges " << x.edge << " and " << y.edge << ")";
    }
  };
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), check);
  if (!problem.str().empty()) return problem.str();

  // Nesting: exact winding numbers of the other rings around each vertex that is on none of them.
  struct Bounds {
    double lo[2], hi[2];
  };
  std::vector<Bounds> bounds(rings.size());
  std::vector<int> orientation(rings.size());
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const auto& p = rings[r].points;
    bounds[r] = {{p[0][0], p[0][1]}, {p[0][0], p[0][1]}};
    std::size_t m = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (int d = 0; d < 2; ++d) {
        bounds[r].lo[d] = std::min(bounds[r].lo[d], p[i][d]);
        bounds[r].hi[d] = std::max(bounds[r].hi[d], p[i][d]);
      }
      if (p[i] < p[m]) m = i;
    }
    // A simple ring turns its way at its lexicographically smallest vertex.
    orientation[r] = CGAL::orientation(point(at(r, m + p.size() - 1)), point(p[m]), point(at(r, m + 1)));
  }
  for (std::size_t r = 0; r < rings.size(); ++r) {
    for (std::size_t i = 0; i < rings[r].points.size(); ++i) {
      const Vec2& q = rings[r].points[i];
      const K::Point_2 pq = point(q);
      int w = 0;
      bool on_other = false;
      for (std::size_t s = 0; s < rings.size() && !on_other; ++s) {
        if (s == r || q[0] < bounds[s].lo[0] || q[0] > bounds[s].hi[0] || q[1] < bounds[s].lo[1] || q[1] > bounds[s].hi[1]) continue;
        for (std::size_t j = 0; j < rings[s].points.size(); ++j) {
          const Vec2 &a = at(s, j), &b = at(s, j + 1);
          const int o = CGAL::orientation(point(a), point(b), pq);
          if (o == 0 && K::Segment_2(point(a), point(b)).has_on(pq)) {
            on_other = true;
            break;
          }
          if (a[1] <= q[1] && b[1] > q[1] && o > 0) ++w;
          if (b[1] <= q[1] && a[1] > q[1] && o < 0) --w;
        }
      }
      if (on_other) continue;
      const int expected = orientation[r] > 0 ? 0 : 1;
      if (w != expected) {
        problem << (orientation[r] > 0 ? "outer " : "hole ") << r << ": the other rings wind " << w
                << " times around its vertex " << i << " (expected " << expected << ")";
        return problem.str();
      }
    }
  }
  return {};
}

}  // namespace hatch3d::polygon
