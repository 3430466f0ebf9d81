// SPDX-License-Identifier: GPL-3.0-or-later
// Crossing segments among closed rings, decided with exact orientation predicates (CGAL Epick),
// candidates from a uniform grid over the segments' bounding boxes.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "study/study.h"

namespace hatch3d::study {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_2;
using Vec2 = std::array<double, 2>;

struct Seg {
  std::size_t ring, index;
  P a, b;
};

P point(const Vec2& v) { return {v[0], v[1]}; }

int sign(CGAL::Orientation o) { return o == CGAL::LEFT_TURN ? 1 : (o == CGAL::RIGHT_TURN ? -1 : 0); }

// Whether the segments share more than touching points: a proper crossing, or a collinear
// overlap of positive length.
bool cross(const Seg& s, const Seg& t) {
  const int o1 = sign(CGAL::orientation(s.a, s.b, t.a)), o2 = sign(CGAL::orientation(s.a, s.b, t.b));
  const int o3 = sign(CGAL::orientation(t.a, t.b, s.a)), o4 = sign(CGAL::orientation(t.a, t.b, s.b));
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  if (o1 != 0 || o2 != 0) return false;
  // Collinear (o1 = o2 = 0 means t lies on s's line).
  if (CGAL::collinear_are_strictly_ordered_along_line(s.a, t.a, s.b) ||
      CGAL::collinear_are_strictly_ordered_along_line(s.a, t.b, s.b) ||
      CGAL::collinear_are_strictly_ordered_along_line(t.a, s.a, t.b) ||
      CGAL::collinear_are_strictly_ordered_along_line(t.a, s.b, t.b))
    return true;
  return (s.a == t.a && s.b == t.b) || (s.a == t.b && s.b == t.a);
}

// Consecutive segments a-b, b-c of one ring overlap only when c runs back along b-a.
bool fold_back(const P& a, const P& b, const P& c) {
  return CGAL::orientation(a, b, c) == CGAL::COLLINEAR && !CGAL::collinear_are_ordered_along_line(a, b, c);
}

}  // namespace

std::optional<Crossing> find_crossing(const std::vector<std::vector<Vec2>>& rings) {
  std::vector<Seg> segs;
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const auto& ring = rings[r];
    const std::size_t n = ring.size();
    if (n < 2) continue;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = ring[i];
      const Vec2& b = ring[(i + 1) % n];
      if (!std::isfinite(a[0]) || !std::isfinite(a[1])) continue;  // the checks report those first
      if (a == b) continue;                                        // zero length: touches only
      segs.push_back({r, i, point(a), point(b)});
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], a[k]), hi[k] = std::max(hi[k], a[k]);
    }
  }
  if (segs.size() < 2) return std::nullopt;
  const std::size_t g = std::clamp<std::size_t>(static_cast<std::size_t>(std::sqrt(double(segs.size()))), 1, 1024);
  const double w = std::max(hi[0] - lo[0], 1e-300), h = std::max(hi[1] - lo[1], 1e-300);
  auto cell = [&](double v, int k) {
    const double f = (v - lo[k]) / (k == 0 ? w : h) * double(g);
    return std::min<std::size_t>(g - 1, static_cast<std::size_t>(std::max(0.0, f)));
  };
  std::vector<std::vector<std::uint32_t>> cells(g * g);
  for (std::size_t s = 0; s < segs.size(); ++s) {
    const P& a = segs[s].a;
    const P& b = segs[s].b;
    const std::size_t x0 = cell(std::min(a.x(), b.x()), 0), x1 = cell(std::max(a.x(), b.x()), 0);
    const std::size_t y0 = cell(std::min(a.y(), b.y()), 1), y1 = cell(std::max(a.y(), b.y()), 1);
    for (std::size_t y = y0; y <= y1; ++y)
      for (std::size_t x = x0; x <= x1; ++x) cells[y * g + x].push_back(static_cast<std::uint32_t>(s));
  }
  for (const auto& c : cells) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      for (std::size_t j = i + 1; j < c.size(); ++j) {
        const Seg& s = segs[c[i]];
        const Seg& t = segs[c[j]];
        if (s.ring == t.ring) {
          const std::size_t n = rings[s.ring].size();
          const bool t_after = (s.index + 1) % n == t.index, s_after = (t.index + 1) % n == s.index;
          if (t_after || s_after) {
            const Seg& first = t_after ? s : t;
            const Seg& second = t_after ? t : s;
            if (n > 2 && fold_back(first.a, first.b, second.b)) return Crossing{s.ring, s.index, t.ring, t.index};
            continue;
          }
        }
        if (cross(s, t)) return Crossing{s.ring, s.index, t.ring, t.index};
      }
    }
  }
  return std::nullopt;
}

}  // namespace hatch3d::study
