// SPDX-License-Identifier: GPL-3.0-or-later
// The geometry kernel of every stage, and exact region arithmetic on it.
//
// Kernel: plain points (Vec2) and rings (closed polylines: edge i runs from point i to point
// i + 1, the last back to the first), and the predicates every stage decides topology with:
// orientation, segment contact, winding number, point location (inside / on the boundary /
// outside), the nesting of rings into polygons with holes; and the signed area (a sum in double).
// Every yes/no answer is exact for finite doubles: a double evaluation where it clears one
// proven error bound (cross_sign below; derived in kernel.cpp), exact arithmetic where not.
//
// Regions: polygons with holes and their Union, Intersect, Difference and constant Offset, in
// the spirit of Clipper2's small facade; all of them go through the positive-winding resolution.
//
// Resolution: the rings of any input (any orientation, may cross, overlap, repeat or touch),
// each edge tagged with an id of the caller's, replaced by the boundary of the region where
// their winding number is > 0, as rings that are simple and properly nested (they may touch at
// points, never cross): outer boundaries counter-clockwise, holes clockwise, every edge tagged
// with the id of the input edge it lies on (the smallest, where input edges coincide). Every
// intersection is decided exactly (the kernel's predicates; no arrangement); points where input
// edges cross are rounded once, to the nearest double.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/arithmetic.h"

namespace hatch3d::polygon {

using Vec2 = std::array<double, 2>;

// ---- Predicates. Exact for finite coordinates; +1 / -1 / 0 as signs.

// The error bound of the double evaluation of a 2x2 cross product of coordinate differences
// (kernel.cpp derives it): with S = |l| + |r| of the two computed products, the computed
// determinant has the exact one's sign whenever its magnitude exceeds
// kCrossBound * S + kCrossUnderflow (an overflow makes the bound infinite or NaN: not decided).
constexpr double kCrossBound = (3.0 + 32.0 * 0x1p-53) * 0x1p-53;
constexpr double kCrossUnderflow = 0x1p-1072;

namespace detail {
int cross_sign_exact(const Vec2& a1, const Vec2& b1, const Vec2& a2, const Vec2& b2);
}

// Sign of (b1 - a1) x (b2 - a2): +1 if b2 - a2 points left of b1 - a1, -1 right, 0 parallel.
inline int cross_sign(const Vec2& a1, const Vec2& b1, const Vec2& a2, const Vec2& b2) {
  const double l = (b1[0] - a1[0]) * (b2[1] - a2[1]);
  const double r = (b1[1] - a1[1]) * (b2[0] - a2[0]);
  const double det = l - r;
  const double bound = kCrossBound * (std::fabs(l) + std::fabs(r)) + kCrossUnderflow;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return detail::cross_sign_exact(a1, b1, a2, b2);
}

// The turn a -> b -> c: +1 counter-clockwise (c left of the line a -> b), -1 clockwise, 0 collinear.
inline int orientation(const Vec2& a, const Vec2& b, const Vec2& c) { return cross_sign(a, b, a, c); }

// Whether p and q are closer than `distance` (> 0) by std::hypot. hypot errs by less than an
// ulp, so it is at least the larger |difference| less an ulp: where that is twice the distance
// or more, the answer is known without asking hypot (most points are far apart).
inline bool closer_than(const Vec2& p, const Vec2& q, double distance) {
  const double dx = q[0] - p[0], dy = q[1] - p[1];
  if (std::fabs(dx) >= 2 * distance || std::fabs(dy) >= 2 * distance) return false;
  return std::hypot(dx, dy) < distance;
}

// Lexicographic order (x, then y): -1, 0, 1.
inline int compare_xy(const Vec2& p, const Vec2& q) {
  if (p[0] != q[0]) return p[0] < q[0] ? -1 : 1;
  if (p[1] != q[1]) return p[1] < q[1] ? -1 : 1;
  return 0;
}

// For p collinear with a and b: whether p lies on the closed segment a-b.
inline bool collinear_between(const Vec2& a, const Vec2& b, const Vec2& p) {
  const int axis = a[0] != b[0] ? 0 : 1;
  return a[axis] <= b[axis] ? (a[axis] <= p[axis] && p[axis] <= b[axis]) : (b[axis] <= p[axis] && p[axis] <= a[axis]);
}

// For collinear p, q, r: q lies strictly between p and r.
inline bool strictly_between(const Vec2& p, const Vec2& q, const Vec2& r) {
  const int s = compare_xy(p, q);
  return s != 0 && s == compare_xy(q, r);
}

// Whether p lies on the closed segment a-b (a == b allowed).
inline bool on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  if (a == b) return p == a;
  return orientation(a, b, p) == 0 && collinear_between(a, b, p);
}

// The bounding boxes of segments a-b and c-d are disjoint (then the segments cannot meet).
inline bool boxes_disjoint(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto lo = [](double x, double y) { return x < y ? x : y; };
  auto hi = [](double x, double y) { return x < y ? y : x; };
  return hi(a[0], b[0]) < lo(c[0], d[0]) || hi(c[0], d[0]) < lo(a[0], b[0]) || hi(a[1], b[1]) < lo(c[1], d[1]) ||
         hi(c[1], d[1]) < lo(a[1], b[1]);
}

// How two closed segments meet: not at all; crossing (one common point inside both);
// touching (one common point, an end of one or both); overlapping (collinear, sharing more
// than a point). Zero-length segments (points) meet by touching.
enum class Contact { none, crossing, touching, overlapping };
Contact segment_contact(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

// Whether the closed segments a-b and c-d share a point (a == b or c == d allowed).
inline bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (a == b) return on_segment(c, d, a);
  if (c == d) return on_segment(a, b, c);
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && collinear_between(a, b, c)) || (o2 == 0 && collinear_between(a, b, d)) ||
         (o3 == 0 && collinear_between(c, d, a)) || (o4 == 0 && collinear_between(c, d, b));
}

// Consecutive edges a -> b -> c (a != b, b != c) meet beyond b: c lies on the line back over b.
inline bool folds_back(const Vec2& a, const Vec2& b, const Vec2& c) {
  return orientation(a, b, c) == 0 && compare_xy(a, b) == compare_xy(c, b);
}

// What edge a -> b adds to the winding number around p: the horizontal line through p is
// crossed half-open in y (a vertex at p's height counts as above), +1 going up with p on the
// left, -1 going down with p on the right. `orient` decides the side (the kernel's
// orientation; the studies' floating-point baseline passes its own).
template <class Orient>
int winding_step(const Vec2& a, const Vec2& b, const Vec2& p, Orient orient) {
  if (a[1] <= p[1]) return b[1] > p[1] && orient(a, b, p) > 0 ? 1 : 0;
  return b[1] <= p[1] && orient(a, b, p) < 0 ? -1 : 0;
}
inline int winding_step(const Vec2& a, const Vec2& b, const Vec2& p) {
  return winding_step(a, b, p, [](const Vec2& x, const Vec2& y, const Vec2& z) { return orientation(x, y, z); });
}

// The winding number of a ring around p (for p on the ring: the half-open rule's count).
int winding_number(const std::vector<Vec2>& ring, const Vec2& p);

enum class Location { outside, on_boundary, inside };

// Where p lies against a ring (inside: winding number != 0).
Location locate(const std::vector<Vec2>& ring, const Vec2& p);

// The signed area (counter-clockwise positive), summed in double about the first point.
double signed_area(const std::vector<Vec2>& ring);

// Rings that do not cross (they may touch at points), as resolved boundaries are, nested:
// each ring of positive area is an outer, every other one a hole of the smallest outer around
// it (decided exactly at a vertex of the hole off that outer, or where every vertex is on it,
// at the exact midpoint of an edge); holes in no outer are left out. Outers come in increasing
// area, holes in input order.
struct Nest {
  std::size_t outer = 0;
  std::vector<std::size_t> holes;
};
std::vector<Nest> nest(const std::vector<const std::vector<Vec2>*>& rings);

// ---- Regions.

// A polygon with holes: the outer counter-clockwise, holes clockwise (as resolved rings are).
struct Region {
  std::vector<Vec2> outer;
  std::vector<std::vector<Vec2>> holes;
};
// A set of regions with disjoint interiors (they may touch at points).
using Regions = std::vector<Region>;

// Where p lies in the closed set (inside: the winding number of all its rings is > 0).
Location locate(const Region& region, const Vec2& p);
Location locate(const Regions& regions, const Vec2& p);

// Exact Boolean operations (points where boundaries cross are rounded once). Inputs must be
// region sets as these functions and the resolution below produce.
Regions unite(const Regions& a, const Regions& b);
Regions intersect(const Regions& a, const Regions& b);
Regions intersect(const std::vector<const Regions*>& sets);  // covered by every set; empty if none
Regions subtract(const Regions& a, const Regions& b);

// The regions grown by `distance` (negative: an inset) along each edge's normal: corners are
// mitred, sharp outward ones cut where the miter would leave bevel_ratio times the distance,
// and inward ones whose miter would pass beyond a neighbouring edge are joined through the
// corner itself, so that the resolution cuts away exactly what the offset swallows. Rings an
// inset turns inside out bound nothing and vanish.
Regions offset(const Regions& regions, double distance, double bevel_ratio = 1.1);

// ---- The positive-winding resolution.

struct Ring {
  std::vector<Vec2> points;        // edge i runs from points[i] to points[(i + 1) % n]
  std::vector<std::uint32_t> ids;  // per edge: the caller's id (e.g. which outline segment)
};

// What a resolution found (for statistics; nothing depends on it).
struct ResolveStats {
  std::size_t crossings = 0;       // pairs of input edges that meet (consecutive ones: only if folding back)
  std::size_t crossing_rings = 0;  // input rings that meet another ring or themselves
  std::size_t resolved_edges = 0;  // input edges that meet another (the rest are kept or dropped whole)
};

// The boundary rings of the positive-winding region of `rings`. Zero-length edges are ignored.
// Rings that meet nothing are kept or dropped whole (by exact winding numbers), in input order,
// before the rings traced from those that meet. Thread-safe; each thread keeps its working
// memory for the next call (inputs up to 2^18 points). With Arithmetic::floating_point every
// decision is a double evaluation with a tolerance instead (the robustness studies' baseline:
// outputs may then cross, and std::runtime_error is thrown where its decisions contradict
// each other so that the boundary cannot be traced).
std::vector<Ring> resolve_positive_winding(const std::vector<Ring>& rings, ResolveStats* stats = nullptr,
                                           Arithmetic arithmetic = Arithmetic::exact);

// The same for the region of winding number >= min_winding (>= 1). With rings that each bound
// a region of winding 1 (resolved outputs), min_winding = n gives the intersection of n of them;
// reversing one set's rings and resolving with 1 gives a difference.
std::vector<Ring> resolve_winding_at_least(const std::vector<Ring>& rings, int min_winding,
                                           ResolveStats* stats = nullptr, Arithmetic arithmetic = Arithmetic::exact);

// Resolved rings as regions (nest above).
Regions to_regions(const std::vector<Ring>& resolved);

// What is wrong with `rings` as the boundary of a region (empty if nothing), decided exactly
// (by CGAL's predicates directly, so that it judges the kernel too): every ring has 3 or more
// points and is simple (no two non-adjacent edges meet, consecutive ones only at their shared
// vertex); no two rings cross or share a segment (touching at points is allowed); and they are
// properly nested: around every vertex that lies on no other ring, the other rings wind 0 times
// if its ring is counter-clockwise (an outer) and once if it is clockwise (a hole). For tests
// and debugging: quadratic in the worst case.
std::string boundary_problem(const std::vector<Ring>& rings);

// Signed area (counter-clockwise positive) of a ring, in double (relative to its first point).
double signed_area(const Ring& ring);

}  // namespace hatch3d::polygon
