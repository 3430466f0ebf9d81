// SPDX-License-Identifier: GPL-3.0-or-later
// Ear clipping of one planar-ish polygon, in the coordinate plane its Newell normal faces most.
// Triangles keep the polygon's orientation, so outward faces stay outward.
#include <cmath>
#include <numeric>

#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

struct P2 {
  double x, y;
};

double cross(const P2& a, const P2& b, const P2& c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

// p strictly inside or on the boundary of the counter-clockwise triangle abc.
bool inside(const P2& a, const P2& b, const P2& c, const P2& p) {
  return cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
}

}  // namespace

std::size_t triangulate_polygon(const std::vector<Vec3>& corners, std::vector<std::array<std::uint32_t, 3>>& out) {
  const std::size_t n = corners.size();
  if (n < 3) return 0;
  if (n == 3) {
    out.push_back({0, 1, 2});
    return 1;
  }
  // Ear clipping costs O(n^2) and more; a fan of a huge polygon still has the right winding
  // number everywhere, which is all the slicer's positive-winding rule needs.
  if (n > kMaxEarClippingCorners) {
    for (std::uint32_t i = 1; i + 1 < n; ++i) out.push_back({0, i, i + 1});
    return n - 2;
  }
  // Newell normal: robust for non-convex and slightly non-planar polygons.
  Vec3 normal{0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = corners[i];
    const Vec3& b = corners[(i + 1) % n];
    normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
    normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
    normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  int drop = 2;
  if (std::abs(normal[0]) >= std::abs(normal[1]) && std::abs(normal[0]) >= std::abs(normal[2])) drop = 0;
  else if (std::abs(normal[1]) >= std::abs(normal[2])) drop = 1;
  const int ax = (drop + 1) % 3;
  const int ay = (drop + 2) % 3;
  const bool flip = normal[drop] < 0;  // project so that the polygon is counter-clockwise
  std::vector<P2> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = {corners[i][ax], flip ? -corners[i][ay] : corners[i][ay]};

  std::vector<std::uint32_t> ring(n);
  std::iota(ring.begin(), ring.end(), 0u);
  std::size_t written = 0;
  std::size_t guard = 0;
  std::size_t i = 0;
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    const std::uint32_t a = ring[(i + m - 1) % m], b = ring[i % m], c = ring[(i + 1) % m];
    bool ear = cross(p[a], p[b], p[c]) > 0;
    for (std::size_t k = 0; ear && k < m; ++k) {
      const std::uint32_t q = ring[k];
      if (q == a || q == b || q == c) continue;
      if (inside(p[a], p[b], p[c], p[q])) ear = false;
    }
    if (ear || guard > m) {  // no ear in a whole round: the polygon overlaps itself; clip anyway
      out.push_back({a, b, c});
      ++written;
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i % m));
      guard = 0;
      if (i >= ring.size()) i = 0;
    } else {
      i = (i + 1) % m;
      ++guard;
    }
  }
  out.push_back({ring[0], ring[1], ring[2]});
  return written + 1;
}

}  // namespace hatch3d::mesh::detail
