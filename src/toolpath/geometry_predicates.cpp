// SPDX-License-Identifier: GPL-3.0-or-later
// The exact fallback of geometry::orientation: CGAL's filtered predicate (interval arithmetic,
// then exact rationals), kept in this one translation unit so CGAL's headers compile once.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "toolpath/geometry_predicates.h"

namespace hatch3d::toolpath::geometry {

int orientation_exact(const Vec2& a, const Vec2& b, const Vec2& c) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const auto o = CGAL::orientation(K::Point_2(a[0], a[1]), K::Point_2(b[0], b[1]), K::Point_2(c[0], c[1]));
  return o == CGAL::LEFT_TURN ? 1 : o == CGAL::RIGHT_TURN ? -1 : 0;
}

}  // namespace hatch3d::toolpath::geometry
