// SPDX-License-Identifier: GPL-3.0-or-later
// Combed travel along a region's boundary (see geometry_comb.h). The route runs on the
// boundary itself (the caller chooses which regions bound travel, e.g. the outer walls' centre
// lines), so legs are judged by containment in the closed region, not by touching.
#include "internal/geometry_comb.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace hatch3d::toolpath::geometry {
namespace {

double distance(const Vec2& a, const Vec2& b) { return std::hypot(b[0] - a[0], b[1] - a[1]); }

// A walk along one ring from contact `from` to contact `to`: forward it passes the starts of
// edges from.edge + 1 .. to.edge, backward those of from.edge down to to.edge + 1.
struct Walk {
  Contact from, to;
  bool forward = true;
  std::size_t vertices = 0;  // ring vertices passed
  double length = 0;
};

// Arc length from vertex i forward to vertex j (i, i + 1, ..., j).
double arc_between(Span<double> arc, std::size_t i, std::size_t j) {
  return j >= i ? arc[j] - arc[i] : arc.back() - arc[i] + arc[j];
}

// The shorter way round, its length from the ring's cumulative arc lengths (no vertex scan).
Walk plan_walk(const BoundaryIndex& boundary, const Contact& from, const Contact& to) {
  const Span<Vec2> ring = boundary.ring(from.ring);
  const Span<double> arc = boundary.ring_arc(from.ring);
  const std::size_t n = ring.size(), e1 = from.edge, e2 = to.edge;
  const double f1 = distance(ring[e1], from.point), f2 = distance(ring[e2], to.point);
  std::size_t ahead = (e2 + n - e1) % n, behind = (e1 + n - e2) % n;
  if (e1 == e2) ahead = f2 >= f1 ? 0 : n, behind = f2 <= f1 ? 0 : n;
  const std::size_t next = (e1 + 1) % n, after = (e2 + 1) % n;
  const double forward = ahead == 0 ? distance(from.point, to.point)
                                    : distance(from.point, ring[next]) + arc_between(arc, next, e2) +
                                          distance(ring[e2], to.point);
  const double backward = behind == 0 ? distance(from.point, to.point)
                                      : distance(from.point, ring[e1]) + arc_between(arc, after, e1) +
                                            distance(ring[after], to.point);
  if (backward < forward) return {from, to, false, behind, backward};
  return {from, to, true, ahead, forward};
}

void append_walk(const BoundaryIndex& boundary, const Walk& walk, std::vector<Vec2>& route) {
  const Span<Vec2> ring = boundary.ring(walk.from.ring);
  const std::size_t n = ring.size(), e1 = walk.from.edge;
  route.push_back(walk.from.point);
  for (std::size_t m = 0; m < walk.vertices; ++m) route.push_back(walk.forward ? ring[(e1 + 1 + m) % n] : ring[(e1 + n - m) % n]);
  route.push_back(walk.to.point);
}

}  // namespace

std::optional<std::vector<Vec2>> comb_route(const BoundaryIndex& boundary, int region, const Vec2& from,
                                            const Vec2& to) {
  constexpr double kTolerance = 1e-9;  // mm
  // A straight travel that only touches the boundary (ends on it, runs along it) stays inside.
  if (boundary.segment_within(from, to, kTolerance)) return std::vector<Vec2>{};
  std::vector<Contact> contacts = boundary.contacts(from, to);
  // Ends on the boundary are contacts even where rounding puts them a hair off their edge
  // (line ends are rounded intersections), so a walk can start or end there.
  for (const auto& [point, t] : {std::pair{from, 0.0}, std::pair{to, 1.0}}) {
    const Location at = boundary.locate(point, kTolerance);
    if (at.on_boundary) contacts.push_back({t, point, at.ring, at.edge});
  }
  contacts.erase(std::remove_if(contacts.begin(), contacts.end(),
                                [&](const Contact& c) { return boundary.ring_region(c.ring) != region; }),
                 contacts.end());
  std::sort(contacts.begin(), contacts.end(), [](const Contact& x, const Contact& y) {
    return std::tie(x.t, x.ring, x.edge) < std::tie(y.t, y.ring, y.edge);
  });

  // Plan the walks and their length first: long detours are refused before any vertex is copied.
  const double budget = 3 * distance(from, to) + 10;
  std::vector<Walk> walks;
  double length = 0;
  Vec2 at = from;
  for (std::size_t first = 0; first < contacts.size();) {
    std::size_t last = first;
    for (std::size_t k = first; k < contacts.size(); ++k) {
      if (contacts[k].ring == contacts[first].ring) last = k;
    }
    walks.push_back(plan_walk(boundary, contacts[first], contacts[last]));
    length += distance(at, walks.back().from.point) + walks.back().length;
    at = walks.back().to.point;
    if (length > budget) return std::nullopt;
    first = last + 1;
  }
  if (length + distance(at, to) > budget) return std::nullopt;
  std::vector<Vec2> route = {from};
  for (const Walk& walk : walks) append_walk(boundary, walk, route);
  route.push_back(to);

  std::vector<Vec2> kept = {from};  // without waypoints that repeat a neighbour (touched vertices)
  for (std::size_t i = 1; i + 1 < route.size(); ++i) {
    if (distance(kept.back(), route[i]) > kTolerance && distance(route[i], to) > kTolerance) kept.push_back(route[i]);
  }
  kept.push_back(to);
  for (std::size_t i = 0; i + 1 < kept.size(); ++i) {
    if (!boundary.segment_within(kept[i], kept[i + 1], kTolerance)) return std::nullopt;
  }
  return std::vector<Vec2>(kept.begin() + 1, kept.end() - 1);
}

}  // namespace hatch3d::toolpath::geometry
