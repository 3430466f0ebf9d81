// SPDX-License-Identifier: GPL-3.0-or-later
// The grid of boundary edges (see geometry_boundary_index.h).
#include "internal/geometry_boundary_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <utility>

#include "polygon/polygon.h"

namespace hatch3d::toolpath::geometry {
namespace {

using polygon::boxes_disjoint;
using polygon::collinear_between;
using polygon::orientation;
using polygon::segments_meet;

double parameter_of(const Vec2& a, const Vec2& b, const Vec2& p) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double t = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy);
  return std::clamp(t, 0.0, 1.0);
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double t = parameter_of(a, b, p);
  const double x = a[0] + t * (b[0] - a[0]) - p[0], y = a[1] + t * (b[1] - a[1]) - p[1];
  return std::sqrt(x * x + y * y);
}

}  // namespace

// Visits the edges in order, by flat index: all but each ring's closing copy, less degenerate edges.
template <class F>
void BoundaryIndex::for_each_edge(F&& visit) const {
  for (std::size_t r = 0; r + 1 < ring_start_.size(); ++r) {
    for (std::uint32_t k = ring_start_[r]; k + 1 < ring_start_[r + 1]; ++k)
      if (points_[k] != points_[k + 1]) visit(k);
  }
}

BoundaryIndex::BoundaryIndex(const std::vector<polygon::Region>& regions) {
  std::size_t points = 0, rings = 0;
  for (const polygon::Region& region : regions) {
    points += region.outer.size() + 1, ++rings;
    for (const auto& hole : region.holes) points += hole.size() + 1, ++rings;
  }
  points_.reserve(points), ring_of_.reserve(points);
  ring_start_.reserve(rings + 1), ring_region_.reserve(rings), ring_is_outer_.reserve(rings);
  auto add_ring = [this](const std::vector<Vec2>& ring, int region, bool outer) {
    if (ring.size() < 2) return;
    const auto r = static_cast<std::uint32_t>(ring_region_.size());
    points_.insert(points_.end(), ring.begin(), ring.end());
    points_.push_back(ring.front());
    ring_of_.resize(points_.size(), r);
    ring_start_.push_back(static_cast<std::uint32_t>(points_.size()));
    ring_region_.push_back(region);
    ring_is_outer_.push_back(outer);
  };
  for (std::size_t g = 0; g < regions.size(); ++g) {
    add_ring(regions[g].outer, static_cast<int>(g), true);
    for (const auto& hole : regions[g].holes) add_ring(hole, static_cast<int>(g), false);
  }

  x0_ = y0_ = std::numeric_limits<double>::infinity();
  x1_ = y1_ = -x0_;
  std::size_t edges = 0;
  for_each_edge([&](std::uint32_t k) {
    ++edges;
    for (const Vec2* p : {&points_[k], &points_[k + 1]}) {
      x0_ = std::min(x0_, (*p)[0]), x1_ = std::max(x1_, (*p)[0]);
      y0_ = std::min(y0_, (*p)[1]), y1_ = std::max(y1_, (*p)[1]);
    }
  });
  has_edges_ = edges > 0;
  if (!has_edges_) {
    x0_ = y0_ = x1_ = y1_ = 0;
    return;
  }
  box_scale_ = std::max({std::fabs(x0_), std::fabs(x1_), std::fabs(y0_), std::fabs(y1_), x1_ - x0_, y1_ - y0_});
  // About one cell per edge (outlines are curves: most cells stay empty, the busy ones hold a
  // few edges), at most ~1024 a side so a huge sparse box cannot exhaust memory.
  const double w = x1_ - x0_, h = y1_ - y0_;
  const double extent = std::max({w, h, 1e-9});
  cell_ = std::max({std::sqrt(std::max(w * h, extent * extent * 1e-6) / static_cast<double>(edges)),
                    extent / 1024.0, 1e-9});
  nx_ = static_cast<long>(std::floor(w / cell_)) + 1;
  ny_ = static_cast<long>(std::floor(h / cell_)) + 1;

  // One visiting pass over the edges, its cells remembered in edge order; a counting sort then
  // lists each cell's edges in edge order, as two visiting passes (count, fill) would. A visit
  // keeps only its cell (at most ~1025^2: the top bit is free); the top bit marks each edge's
  // first visit, so the fill, walking the edges again, knows where the next edge's visits begin.
  constexpr std::uint32_t kFirst = 0x80000000u, kNone = kFirst - 1;  // kNone: an edge with no cell
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  // Counts go to start[c + 1]; an exclusive sum then leaves start[c + 1] = the start of c, and
  // the fill, advancing start[c + 1] over c's entries, ends with start[c + 1] = the end of c.
  cell_start_.assign(cells + 1, 0);
  row_start_.assign(static_cast<std::size_t>(ny_) + 1, 0);
  auto rows_of = [this](std::uint32_t k, auto&& visit) {
    const Vec2 &a = points_[k], &b = points_[k + 1];
    const double slack = rounding_slack(a, b);
    const long lo = cell_y(std::min(a[1], b[1]) - slack), hi = cell_y(std::max(a[1], b[1]) + slack);
    for (long r = lo; r <= hi; ++r) visit(static_cast<std::size_t>(r));
  };
  std::vector<std::uint32_t> visits;
  visits.reserve(2 * edges);
  for_each_edge([&](std::uint32_t k) {
    std::uint32_t first = kFirst;
    for_each_cell(points_[k], points_[k + 1], 0.0, [&](std::size_t c) {
      ++cell_start_[c + 1];
      visits.push_back(static_cast<std::uint32_t>(c) | first);
      first = 0;
    });
    if (first) visits.push_back(kNone | kFirst);
    rows_of(k, [&](std::size_t r) { ++row_start_[r + 1]; });
  });
  auto exclusive_sum = [](std::vector<std::uint32_t>& start) {
    std::uint32_t sum = 0;
    for (std::size_t i = 1; i < start.size(); ++i) sum += std::exchange(start[i], sum);
    return sum;
  };
  cell_edges_.resize(exclusive_sum(cell_start_));
  row_edges_.resize(exclusive_sum(row_start_));
  std::size_t v = 0;
  for_each_edge([&](std::uint32_t k) {
    do {
      const std::uint32_t c = visits[v] & ~kFirst;
      if (c != kNone) cell_edges_[cell_start_[c + 1]++] = k;
    } while (++v < visits.size() && !(visits[v] & kFirst));
    rows_of(k, [&](std::size_t r) { row_edges_[row_start_[r + 1]++] = k; });
  });
}

Span<double> BoundaryIndex::ring_arc(std::size_t r) const {
  // Only comb routes ask, on few of the indices built: computed on the first question (once,
  // for every ring, so concurrent const queries stay safe).
  std::call_once(arcs_once_, [this] {
    ring_arc_.resize(points_.size());
    for (std::size_t q = 0; q + 1 < ring_start_.size(); ++q) {
      ring_arc_[ring_start_[q]] = 0.0;
      for (std::size_t k = ring_start_[q]; k + 1 < ring_start_[q + 1]; ++k) {
        const Vec2 &a = points_[k], &b = points_[k + 1];
        ring_arc_[k + 1] = ring_arc_[k] + std::hypot(b[0] - a[0], b[1] - a[1]);
      }
    }
  });
  return {ring_arc_.data() + ring_start_[r], ring_start_[r + 1] - ring_start_[r]};
}

long BoundaryIndex::cell_x(double x) const {
  const double f = std::floor((x - x0_) / cell_);
  return f < 0 ? 0 : f > static_cast<double>(nx_ - 1) ? nx_ - 1 : static_cast<long>(f);
}

long BoundaryIndex::cell_y(double y) const {
  const double f = std::floor((y - y0_) / cell_);
  return f < 0 ? 0 : f > static_cast<double>(ny_ - 1) ? ny_ - 1 : static_cast<long>(f);
}

// Visits every cell the segment (widened by margin) passes through: column by column, the rows
// its y-range over that column spans, all widened by the rounding slack. An edge and a segment
// that share a point q both visit q's cell (in exact arithmetic), whatever the rounding.
template <class F>
void BoundaryIndex::for_each_cell(const Vec2& a, const Vec2& b, double margin, F&& visit) const {
  if (!has_edges_) return;
  const double m = margin + rounding_slack(a, b);
  const double sx0 = std::min(a[0], b[0]), sx1 = std::max(a[0], b[0]);
  const double sy0 = std::min(a[1], b[1]), sy1 = std::max(a[1], b[1]);
  if (sx1 + m < x0_ || sx0 - m > x1_ || sy1 + m < y0_ || sy0 - m > y1_) return;
  const long ix0 = cell_x(sx0 - m), ix1 = cell_x(sx1 + m);
  const double slope = (b[1] - a[1]) / (b[0] - a[0]);  // not finite for (near-)vertical segments
  auto y_at = [&](double x) { return a[1] + (std::clamp(x, sx0, sx1) - a[0]) * slope; };
  for (long ix = ix0; ix <= ix1; ++ix) {
    double ylo = sy0, yhi = sy1;
    if (std::isfinite(slope) && ix0 != ix1) {
      const double xl = x0_ + static_cast<double>(ix) * cell_;
      const double y_left = y_at(xl - m), y_right = y_at(xl + cell_ + m);
      ylo = std::min(y_left, y_right), yhi = std::max(y_left, y_right);
    }
    const long iy0 = cell_y(ylo - m), iy1 = cell_y(yhi + m);
    for (long iy = iy0; iy <= iy1; ++iy) visit(static_cast<std::size_t>(iy * nx_ + ix));
  }
}

void BoundaryIndex::edges_near(const Vec2& lo, const Vec2& hi, std::vector<std::array<Vec2, 2>>& out) const {
  out.clear();
  if (!has_edges_) return;
  const double m = rounding_slack(lo, hi);
  if (hi[0] + m < x0_ || lo[0] - m > x1_ || hi[1] + m < y0_ || lo[1] - m > y1_) return;
  const long ix0 = cell_x(lo[0] - m), ix1 = cell_x(hi[0] + m), iy0 = cell_y(lo[1] - m), iy1 = cell_y(hi[1] + m);
  for (long iy = iy0; iy <= iy1; ++iy) {
    const auto row = static_cast<std::size_t>(iy * nx_);
    const std::uint32_t first = cell_start_[row + static_cast<std::size_t>(ix0)];
    const std::uint32_t last = cell_start_[row + static_cast<std::size_t>(ix1) + 1];
    for (std::uint32_t i = first; i < last; ++i) {
      const Vec2* e = &points_[cell_edges_[i]];
      if (!boxes_disjoint(lo, hi, e[0], e[1])) out.push_back({e[0], e[1]});
    }
  }
}

bool BoundaryIndex::meets(const Vec2& a, const Vec2& b) const {
  bool found = false;
  for_each_cell(a, b, 0.0, [&](std::size_t c) {
    for (std::uint32_t i = cell_start_[c]; !found && i < cell_start_[c + 1]; ++i) {
      const Vec2* e = &points_[cell_edges_[i]];
      found = !boxes_disjoint(a, b, e[0], e[1]) && segments_meet(a, b, e[0], e[1]);
    }
  });
  return found;
}

std::vector<Contact> BoundaryIndex::contacts(const Vec2& a, const Vec2& b) const {
  std::vector<std::uint32_t> near;
  for_each_cell(a, b, 0.0, [&](std::size_t c) {
    for (std::uint32_t i = cell_start_[c]; i < cell_start_[c + 1]; ++i) {
      const std::uint32_t k = cell_edges_[i];
      if (!boxes_disjoint(a, b, points_[k], points_[k + 1])) near.push_back(k);
    }
  });
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());

  std::vector<Contact> found;
  for (const std::uint32_t k : near) {
    const Vec2 &ea = points_[k], &eb = points_[k + 1];
    auto add = [&](double t, const Vec2& p) {
      const Location at = edge_location(k);
      found.push_back({t, p, at.ring, at.edge});
    };
    if (a == b) {
      if (segments_meet(a, b, ea, eb)) add(0, a);
      continue;
    }
    const int o1 = orientation(a, b, ea), o2 = orientation(a, b, eb);
    const int o3 = orientation(ea, eb, a), o4 = orientation(ea, eb, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) {
      // A proper crossing: its position is the only rounded quantity.
      const double ex = eb[0] - ea[0], ey = eb[1] - ea[1];
      const double sx = b[0] - a[0], sy = b[1] - a[1];
      const double t = std::clamp(((ea[0] - a[0]) * ey - (ea[1] - a[1]) * ex) / (sx * ey - sy * ex), 0.0, 1.0);
      add(t, {a[0] + t * sx, a[1] + t * sy});
      continue;
    }
    if (o1 == 0 && collinear_between(a, b, ea)) add(parameter_of(a, b, ea), ea);
    if (o2 == 0 && collinear_between(a, b, eb)) add(parameter_of(a, b, eb), eb);
    if (o3 == 0 && collinear_between(ea, eb, a)) add(0, a);
    if (o4 == 0 && collinear_between(ea, eb, b)) add(1, b);
  }
  return found;
}

Location BoundaryIndex::locate(const Vec2& p, double tol) const {
  Location where;
  if (!has_edges_) return where;
  if (tol > 0) {
    double nearest = tol;
    for_each_cell(p, p, tol, [&](std::size_t c) {
      for (std::uint32_t i = cell_start_[c]; i < cell_start_[c + 1]; ++i) {
        const std::uint32_t k = cell_edges_[i];
        const double d = distance_to_segment(p, points_[k], points_[k + 1]);
        if (d <= nearest) nearest = d, where = edge_location(k);
      }
    });
    if (where.on_boundary) return where;
  }
  // Ray to +x: an edge counts when p's y lies in its half-open y-range and p is left of it
  // (exact: comparisons and one orientation).
  std::vector<std::uint32_t> crossed;
  const auto row = static_cast<std::size_t>(cell_y(p[1]));
  for (std::uint32_t i = row_start_[row]; i < row_start_[row + 1]; ++i) {
    const std::uint32_t k = row_edges_[i];
    const Vec2 &ea = points_[k], &eb = points_[k + 1];
    if ((ea[1] > p[1]) == (eb[1] > p[1])) continue;
    const bool up = eb[1] > ea[1];
    const int o = up ? orientation(ea, eb, p) : orientation(eb, ea, p);
    if (o == 0) return edge_location(k);
    if (o > 0) crossed.push_back(ring_of_[k]);
  }
  std::sort(crossed.begin(), crossed.end());
  std::vector<std::uint32_t> odd;  // rings that enclose p
  for (std::size_t i = 0; i < crossed.size();) {
    std::size_t j = i;
    while (j < crossed.size() && crossed[j] == crossed[i]) ++j;
    if ((j - i) % 2 == 1) odd.push_back(crossed[i]);
    i = j;
  }
  // Inside a region: inside its outer ring and no hole of it (nested regions sit in holes).
  for (const std::uint32_t r : odd) {
    if (!ring_is_outer_[r]) continue;
    const int g = ring_region_[r];
    const bool in_hole = std::any_of(odd.begin(), odd.end(), [&](std::uint32_t h) {
      return !ring_is_outer_[h] && ring_region_[h] == g;
    });
    if (!in_hole) return {g, false};
  }
  return where;
}

bool BoundaryIndex::segment_within(const Vec2& a, const Vec2& b, double tol) const {
  auto inside = [&](const Vec2& p) {
    const Location l = locate(p, tol);
    return l.region >= 0 || l.on_boundary;
  };
  if (a == b) return inside(a);
  std::vector<double> ts = {0.0, 1.0};
  for (const Contact& c : contacts(a, b)) ts.push_back(c.t);
  std::sort(ts.begin(), ts.end());
  const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
  // Between consecutive contacts the segment meets no boundary: one point decides each piece.
  for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
    if ((ts[i + 1] - ts[i]) * length <= tol) continue;
    const double t = 0.5 * (ts[i] + ts[i + 1]);
    if (!inside({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])})) return false;
  }
  return true;
}

}  // namespace hatch3d::toolpath::geometry
