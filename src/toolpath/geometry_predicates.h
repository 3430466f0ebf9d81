// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to the toolpath stage: exact orientation and segment-contact predicates on doubles.
//
// orientation() is exact: a double evaluation is trusted when it clears Shewchuk's a-priori
// error bound for orient2d (ccwerrboundA = (3 + 16 eps) eps, eps = 2^-53, valid without
// underflow or overflow, i.e. for any coordinates a slicer sees); otherwise CGAL's
// exact-predicates kernel decides (its own interval filter, then exact arithmetic). Everything
// else here is built from orientation() and coordinate comparisons, so it is exact as well.
#pragma once
#include <cmath>

#include "toolpath/toolpath.h"

namespace hatch3d::toolpath::geometry {

// The exact fallback (CGAL); only for the rare cases the double filter cannot decide.
int orientation_exact(const Vec2& a, const Vec2& b, const Vec2& c);

// Sign of the turn a -> b -> c: +1 counter-clockwise (c left of a->b), -1 clockwise, 0 collinear.
inline int orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double left = (a[0] - c[0]) * (b[1] - c[1]);
  const double right = (a[1] - c[1]) * (b[0] - c[0]);
  const double det = left - right;
  constexpr double kErrorBound = (3.0 + 16.0 * 0x1p-53) * 0x1p-53;
  const double bound = kErrorBound * (std::fabs(left) + std::fabs(right));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return orientation_exact(a, b, c);
}

// For p collinear with a and b: whether p lies on the closed segment a-b (exact comparisons).
inline bool collinear_between(const Vec2& a, const Vec2& b, const Vec2& p) {
  const int axis = a[0] != b[0] ? 0 : 1;
  return a[axis] <= b[axis] ? (a[axis] <= p[axis] && p[axis] <= b[axis]) : (b[axis] <= p[axis] && p[axis] <= a[axis]);
}

// Whether the closed segments a-b and c-d share a point (a == b or c == d allowed).
inline bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (a == b) return c == d ? a == c : orientation(c, d, a) == 0 && collinear_between(c, d, a);
  if (c == d) return orientation(a, b, c) == 0 && collinear_between(a, b, c);
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && collinear_between(a, b, c)) || (o2 == 0 && collinear_between(a, b, d)) ||
         (o3 == 0 && collinear_between(c, d, a)) || (o4 == 0 && collinear_between(c, d, b));
}

// Cheap rejection before the predicates: the segments' bounding boxes are disjoint.
inline bool boxes_disjoint(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto lo = [](double x, double y) { return x < y ? x : y; };
  auto hi = [](double x, double y) { return x < y ? y : x; };
  return hi(a[0], b[0]) < lo(c[0], d[0]) || hi(c[0], d[0]) < lo(a[0], b[0]) || hi(a[1], b[1]) < lo(c[1], d[1]) ||
         hi(c[1], d[1]) < lo(a[1], b[1]);
}

}  // namespace hatch3d::toolpath::geometry
