// SPDX-License-Identifier: GPL-3.0-or-later
// The geometry kernel (polygon.h): the exact fallback of cross_sign, segment contact, winding
// numbers, point location, area and nesting.
//
// The error bound of cross_sign, derived the way Shewchuk derives orient2d's ("Adaptive
// precision floating-point arithmetic and fast robust geometric predicates", 1997), with the
// underflow he leaves out. eps = 2^-53 is the unit roundoff; inputs are finite doubles. The
// exact value is D = L - R, L = x1 y2, R = y1 x2 with x1 = b1x - a1x, y2 = b2y - a2y, y1 =
// b1y - a1y, x2 = b2x - a2x. In floating point (round to nearest):
//  - a difference: fl(x1) = x1 (1 + d), |d| <= eps, also when the result is subnormal (then it
//    is exact); as long as nothing overflows;
//  - a product: fl(u v) = u v (1 + d) + h, |d| <= eps, |h| <= t = 2^-1075 (h only on underflow);
// so the computed products are P = L (1 + q1) + h1 and Q = R (1 + q2) + h2 with
// |q| <= g = (1 + eps)^3 - 1 = 3 eps + 3 eps^2 + eps^3, and
//  |(P - Q) - D| <= g (|L| + |R|) + 2 t <= g / (1 - g) S + 2 t / (1 - g),   S = |P| + |Q|,
// using |L| <= (|P| + t) / (1 - g). The computed determinant is det = fl(P - Q) = (P - Q)(1 + d)
// (a subtraction never underflows inexactly), so |P - Q| >= |det| / (1 + eps), and det has D's
// sign whenever |det| / (1 + eps) exceeds the error above, i.e. whenever
//  |det| > E = (1 + eps) g / (1 - g) S + (1 + eps) 2 t / (1 - g) = (3 eps + 15 eps^2 + O(eps^3)) S + 2.000..1 t.
// The threshold is itself computed in double: fl(|P| + |Q|) >= S (1 - eps), the product with
// the constant B loses at most a factor (1 - eps) and t, and adding U at most a factor (1 - eps):
// the computed bound is >= B (1 - eps)^3 S + (U - t)(1 - eps). With B = (3 + 32 eps) eps,
// B (1 - eps)^3 = (3 + 23 eps - O(eps^2)) eps > 3 eps + 15 eps^2 + O(eps^3); with U = 2^-1072 = 8 t,
// (U - t)(1 - eps) = 7 t (1 - eps) > 2.000..1 t. So `det > B S + U` (or `-det > ...`) proves the
// sign: polygon.h's kCrossBound and kCrossUnderflow. Where a step overflows, S or det is
// infinite or NaN and neither comparison holds (a determinant that overflows alone still has
// the right sign: |P - Q| is then far beyond 3 eps S). orientation(a, b, c) is cross_sign(a, b,
// a, c): one bound for every predicate. The fallback below decides exactly: a sign read off the
// differences where a factor is exactly zero; else, where the four differences are exact (the
// usual case: nearby points of a part on the plate, Sterbenz's lemma), the determinant as an
// exact sum of four doubles by error-free transformations; else CGAL's Mpzf, exact for doubles.
#include <CGAL/Gmpq.h>
#include <CGAL/Mpzf.h>

#include <algorithm>
#include <cmath>

#include "polygon/polygon.h"

namespace hatch3d::polygon {

namespace detail {

namespace {

// Knuth's TwoSum and TwoDiff: s + e is exactly a + b (a - b), for finite a, b whose result does
// not overflow (round to nearest; the error of a sum is always a double, subnormal or not).
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double b_virtual = s - a, a_virtual = s - b_virtual;
  e = (a - a_virtual) + (b - b_virtual);
}
inline void two_diff(double a, double b, double& s, double& e) {
  s = a - b;
  const double b_virtual = a - s, a_virtual = s + b_virtual;
  e = (a - a_virtual) + (b_virtual - b);
}

// The sign of (x1 y2) - (y1 x2), exactly, for nonzero finite doubles; 2 where it cannot tell
// (a product overflows, or is so small that its rounding error would underflow).
int sign_of_exact_differences(double x1, double y2, double y1, double x2) {
  const double p = x1 * y2, q = y1 * x2;
  constexpr double kSmallest = 0x1p-960;  // above it, a product's error (>= 2^-1074 apart) is a double
  if (!(std::fabs(p) >= kSmallest && std::fabs(q) >= kSmallest && std::isfinite(p) && std::isfinite(q))) return 2;
  const double ep = std::fma(x1, y2, -p), eq = std::fma(y1, x2, -q);  // x1 y2 = p + ep exactly
  // D = (p - q) + (ep - eq) = (s + es) + (t + et), two nonoverlapping expansions; Shewchuk's
  // Two-Two-Sum makes them one nonoverlapping expansion x3 > x2 > x1 > x0 (in magnitude, zeros
  // aside), whose sign is that of its largest nonzero component.
  double s, es, t, et;
  two_diff(p, q, s, es);
  two_diff(ep, eq, t, et);
  double i, j, r0, x0, i2, x1_, x2_, x3;
  two_sum(es, et, i, x0);
  two_sum(s, i, j, r0);
  two_sum(r0, t, i2, x1_);
  two_sum(j, i2, x3, x2_);
  for (const double c : {x3, x2_, x1_, x0})
    if (c != 0) return c > 0 ? 1 : -1;
  return 0;
}

}  // namespace

int cross_sign_exact(const Vec2& a1, const Vec2& b1, const Vec2& a2, const Vec2& b2) {
  // A difference of doubles rounds to zero only if it is zero, and never changes sign: where
  // one factor of a product is zero, the other product's sign is exact.
  const double x1 = b1[0] - a1[0], y1 = b1[1] - a1[1], x2 = b2[0] - a2[0], y2 = b2[1] - a2[1];
  auto sgn = [](double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); };
  const bool l_zero = x1 == 0 || y2 == 0, r_zero = y1 == 0 || x2 == 0;
  if (l_zero) return r_zero ? 0 : -sgn(y1) * sgn(x2);
  if (r_zero) return sgn(x1) * sgn(y2);
  // The differences exact: the products' exact expansions decide. (A difference that overflowed
  // has a NaN error, so it does not count as exact.)
  auto exact = [](double a, double b) {
    double s, e;
    two_diff(a, b, s, e);
    return e == 0;
  };
  if (exact(b1[0], a1[0]) && exact(b1[1], a1[1]) && exact(b2[0], a2[0]) && exact(b2[1], a2[1])) {
    const int sign = sign_of_exact_differences(x1, y2, y1, x2);
    if (sign != 2) return sign;
  }
  using CGAL::Mpzf;
  const Mpzf l = (Mpzf(b1[0]) - Mpzf(a1[0])) * (Mpzf(b2[1]) - Mpzf(a2[1]));
  const Mpzf r = (Mpzf(b1[1]) - Mpzf(a1[1])) * (Mpzf(b2[0]) - Mpzf(a2[0]));
  return static_cast<int>((l - r).sign());
}

}  // namespace detail

Contact segment_contact(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (a == b || c == d) return segments_meet(a, b, c, d) ? Contact::touching : Contact::none;
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  if (o1 * o2 > 0) return Contact::none;
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o3 * o4 > 0) return Contact::none;
  if (o1 == 0 && o2 == 0) {  // collinear: they share a segment if an end lies strictly inside the other
    if (strictly_between(a, c, b) || strictly_between(a, d, b) || strictly_between(c, a, d) || strictly_between(c, b, d) ||
        (a == c && b == d) || (a == d && b == c)) {
      return Contact::overlapping;
    }
    return (a == c || a == d || b == c || b == d) ? Contact::touching : Contact::none;
  }
  if (o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return Contact::crossing;
  return Contact::touching;  // an end of one lies on the other
}

int winding_number(const std::vector<Vec2>& ring, const Vec2& p) {
  int w = 0;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) w += winding_step(ring[i], ring[(i + 1) % n], p);
  return w;
}

namespace {

bool on_ring(const std::vector<Vec2>& ring, const Vec2& p) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i)
    if (on_segment(ring[i], ring[(i + 1) % n], p)) return true;
  return false;
}

// The location of the midpoint m = (u + v) / 2 against a ring, exactly (rational
// arithmetic: m is rarely a double). Only for nesting, where every vertex of a hole lies on
// the outer: rare, so no filter.
Location locate_midpoint(const std::vector<Vec2>& ring, const Vec2& u, const Vec2& v) {
  using Q = CGAL::Gmpq;
  const Q mx = (Q(u[0]) + Q(v[0])) / 2, my = (Q(u[1]) + Q(v[1])) / 2;
  auto orient = [&](const Vec2& a, const Vec2& b) {
    return CGAL::sign((Q(b[0]) - Q(a[0])) * (my - Q(a[1])) - (Q(b[1]) - Q(a[1])) * (mx - Q(a[0])));
  };
  int w = 0;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 &a = ring[i], &b = ring[(i + 1) % n];
    const int o = orient(a, b);
    if (o == 0) {
      const bool x_in = (Q(std::min(a[0], b[0])) <= mx) && (mx <= Q(std::max(a[0], b[0])));
      const bool y_in = (Q(std::min(a[1], b[1])) <= my) && (my <= Q(std::max(a[1], b[1])));
      if (x_in && y_in) return Location::on_boundary;
    }
    if (Q(a[1]) <= my) {
      if (Q(b[1]) > my && o > 0) ++w;
    } else if (Q(b[1]) <= my && o < 0) {
      --w;
    }
  }
  return w != 0 ? Location::inside : Location::outside;
}

}  // namespace

Location locate(const std::vector<Vec2>& ring, const Vec2& p) {
  if (on_ring(ring, p)) return Location::on_boundary;
  return winding_number(ring, p) != 0 ? Location::inside : Location::outside;
}

Location locate(const Region& region, const Vec2& p) {
  if (on_ring(region.outer, p)) return Location::on_boundary;
  for (const auto& hole : region.holes)
    if (on_ring(hole, p)) return Location::on_boundary;
  int w = winding_number(region.outer, p);
  for (const auto& hole : region.holes) w += winding_number(hole, p);
  return w > 0 ? Location::inside : Location::outside;
}

Location locate(const Regions& regions, const Vec2& p) {
  Location where = Location::outside;
  for (const Region& r : regions) {
    const Location l = locate(r, p);
    if (l == Location::inside) return l;
    if (l == Location::on_boundary) where = l;
  }
  return where;
}

double signed_area(const std::vector<Vec2>& p) {
  if (p.size() < 3) return 0;
  // Shoelace about the first point: smaller terms, less cancellation far from the origin.
  double twice = 0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    twice += (p[i][0] - p[0][0]) * (p[i + 1][1] - p[0][1]) - (p[i + 1][0] - p[0][0]) * (p[i][1] - p[0][1]);
  }
  return 0.5 * twice;
}

double signed_area(const Ring& ring) { return signed_area(ring.points); }

std::vector<Nest> nest(const std::vector<const std::vector<Vec2>*>& rings) {
  std::vector<std::size_t> outers;
  std::vector<double> area(rings.size());
  for (std::size_t i = 0; i < rings.size(); ++i) {
    area[i] = signed_area(*rings[i]);
    if (area[i] > 0) outers.push_back(i);
  }
  std::sort(outers.begin(), outers.end(), [&area](std::size_t a, std::size_t b) { return area[a] < area[b]; });
  // Bounding boxes first: a hole lies inside its outer, so its box lies inside the outer's
  // (exact comparisons). Without this a layer of many islands tested every hole against all.
  struct Box {
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    explicit Box(const std::vector<Vec2>& points) {
      for (const Vec2& p : points) {
        x0 = std::min(x0, p[0]), y0 = std::min(y0, p[1]);
        x1 = std::max(x1, p[0]), y1 = std::max(y1, p[1]);
      }
    }
    bool contains(const Box& b) const { return x0 <= b.x0 && y0 <= b.y0 && b.x1 <= x1 && b.y1 <= y1; }
  };
  std::vector<Nest> out(outers.size());
  std::vector<Box> outer_box;
  outer_box.reserve(outers.size());
  for (std::size_t k = 0; k < outers.size(); ++k) {
    out[k].outer = outers[k];
    outer_box.emplace_back(*rings[outers[k]]);
  }
  for (std::size_t i = 0; i < rings.size(); ++i) {
    if (area[i] > 0) continue;
    const std::vector<Vec2>& hole = *rings[i];
    const Box hole_box(hole);
    for (std::size_t k = 0; k < outers.size(); ++k) {  // smallest first
      if (!outer_box[k].contains(hole_box)) continue;
      const std::vector<Vec2>& outer = *rings[outers[k]];
      // The rings do not cross: one vertex of the hole off the outer decides; if every vertex
      // is on it, the interior of an edge (which then lies wholly inside or outside).
      Location where = Location::on_boundary;
      for (std::size_t j = 0; j < hole.size() && where == Location::on_boundary; ++j) where = locate(outer, hole[j]);
      for (std::size_t j = 0; j < hole.size() && where == Location::on_boundary; ++j)
        where = locate_midpoint(outer, hole[j], hole[(j + 1) % hole.size()]);
      if (where == Location::inside) {
        out[k].holes.push_back(i);
        break;
      }
    }
  }
  return out;
}

Regions to_regions(const std::vector<Ring>& resolved) {
  std::vector<const std::vector<Vec2>*> rings;
  rings.reserve(resolved.size());
  for (const Ring& r : resolved) rings.push_back(&r.points);
  Regions out;
  for (const Nest& n : nest(rings)) {
    Region region;
    region.outer = resolved[n.outer].points;
    for (const std::size_t h : n.holes) region.holes.push_back(resolved[h].points);
    out.push_back(std::move(region));
  }
  return out;
}

}  // namespace hatch3d::polygon
