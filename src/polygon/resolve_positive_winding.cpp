// SPDX-License-Identifier: GPL-3.0-or-later
// The positive-winding rule by an arrangement: every input edge becomes an x-monotone curve
// whose datum is its winding contribution (+1 if it runs left to right, -1 otherwise) and the
// smallest id among the edges it coincides with; overlapping edges merge and their contributions
// add. Winding numbers are then propagated face to face from the unbounded face (0), and the
// boundary is traced along halfedges with a positive face on their left and a non-positive
// one on their right, so inside is always on the left: outers counter-clockwise, holes clockwise.
#include <CGAL/Arr_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <deque>
#include <map>

#include "polygon/polygon.h"

namespace hatch3d::polygon {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using SegmentTraits = CGAL::Arr_segment_traits_2<Kernel>;

struct EdgeDatum {
  int winding = 0;  // sum of contributions, relative to the left-to-right direction
  std::uint32_t id = 0;
  bool operator==(const EdgeDatum& o) const { return winding == o.winding && id == o.id; }
};

struct MergeData {
  EdgeDatum operator()(const EdgeDatum& a, const EdgeDatum& b) const {
    return {a.winding + b.winding, std::min(a.id, b.id)};
  }
};

using Traits = CGAL::Arr_curve_data_traits_2<SegmentTraits, EdgeDatum, MergeData>;
using Dcel = CGAL::Arr_face_extended_dcel<Traits, int>;
using Arrangement = CGAL::Arrangement_2<Traits, Dcel>;
using Point = Kernel::Point_2;
constexpr int kUnset = 1 << 30;

// Winding(face left of h) - winding(face right of h).
int delta(Arrangement::Halfedge_const_handle h) {
  const int w = h->curve().data().winding;
  return h->direction() == CGAL::ARR_LEFT_TO_RIGHT ? w : -w;
}

}  // namespace

double signed_area(const Ring& ring) {
  const auto& p = ring.points;
  if (p.size() < 3) return 0;
  double twice = 0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    twice += (p[i][0] - p[0][0]) * (p[i + 1][1] - p[0][1]) - (p[i + 1][0] - p[0][0]) * (p[i][1] - p[0][1]);
  }
  return 0.5 * twice;
}

std::vector<Ring> resolve_positive_winding(const std::vector<Ring>& rings) {
  std::vector<Traits::Curve_2> curves;
  for (const Ring& ring : rings) {
    const std::size_t n = ring.points.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = ring.points[i];
      const Vec2& b = ring.points[(i + 1) % n];
      if (a == b) continue;
      const bool left_to_right = a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
      curves.emplace_back(SegmentTraits::Curve_2(Point(a[0], a[1]), Point(b[0], b[1])),
                          EdgeDatum{left_to_right ? 1 : -1, i < ring.ids.size() ? ring.ids[i] : 0});
    }
  }
  std::vector<Ring> out;
  if (curves.empty()) return out;
  Arrangement arr;
  CGAL::insert(arr, curves.begin(), curves.end());

  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) f->set_data(kUnset);
  std::deque<Arrangement::Face_handle> queue;
  arr.unbounded_face()->set_data(0);
  queue.push_back(arr.unbounded_face());
  auto visit_ccb = [&queue](Arrangement::Face_handle f, Arrangement::Ccb_halfedge_circulator start) {
    auto h = start;
    do {
      Arrangement::Face_handle g = h->twin()->face();
      if (g->data() == kUnset) {
        g->set_data(f->data() - delta(h));  // delta(h) = w(face(h)) - w(face(twin(h)))
        queue.push_back(g);
      }
    } while (++h != start);
  };
  while (!queue.empty()) {
    Arrangement::Face_handle f = queue.front();
    queue.pop_front();
    if (!f->is_unbounded()) visit_ccb(f, f->outer_ccb());
    for (auto hole = f->holes_begin(); hole != f->holes_end(); ++hole) visit_ccb(f, *hole);
  }

  auto inside = [](Arrangement::Face_const_handle f) { return f->data() > 0 && f->data() != kUnset; };
  auto on_boundary = [&inside](Arrangement::Halfedge_const_handle h) {
    return inside(h->face()) && !inside(h->twin()->face());
  };
  std::map<const void*, bool> traced;
  for (auto e = arr.halfedges_begin(); e != arr.halfedges_end(); ++e) {
    Arrangement::Halfedge_const_handle start = e;
    if (!on_boundary(start) || traced[&*start]) continue;
    Ring ring;
    Arrangement::Halfedge_const_handle h = start;
    do {
      traced[&*h] = true;
      const Point& p = h->source()->point();
      ring.points.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y())});
      ring.ids.push_back(h->curve().data().id);
      // The next boundary halfedge out of h's target: turn through inside faces.
      Arrangement::Halfedge_const_handle next = h->next();
      while (!on_boundary(next)) next = next->twin()->next();
      h = next;
    } while (h != start);
    // Rounding two exact points to the same double can make a point repeat: drop repeats.
    Ring clean;
    for (std::size_t i = 0; i < ring.points.size(); ++i) {
      if (ring.points[i] == ring.points[(i + 1) % ring.points.size()]) continue;
      clean.points.push_back(ring.points[i]);
      clean.ids.push_back(ring.ids[i]);
    }
    if (clean.points.size() >= 3) out.push_back(std::move(clean));
  }
  return out;
}

}  // namespace hatch3d::polygon
