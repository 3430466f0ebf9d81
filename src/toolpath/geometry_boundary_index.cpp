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

BoundaryIndex::BoundaryIndex(const std::vector<polygon::Region>& regions) {
  auto add_ring = [this](const std::vector<Vec2>& points, int region, bool outer) {
    if (points.size() < 2) return;
    const auto r = static_cast<std::uint32_t>(rings_.size());
    rings_.push_back(points);
    ring_region_.push_back(region);
    ring_is_outer_.push_back(outer);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec2& a = points[i];
      const Vec2& b = points[(i + 1) % points.size()];
      if (a != b) edges_.push_back({a, b, r, static_cast<std::uint32_t>(i)});
    }
  };
  std::size_t points = 0, rings = 0;
  for (const polygon::Region& region : regions) {
    points += region.outer.size(), ++rings;
    for (const auto& hole : region.holes) points += hole.size(), ++rings;
  }
  edges_.reserve(points);
  rings_.reserve(rings), ring_region_.reserve(rings), ring_is_outer_.reserve(rings);
  for (std::size_t g = 0; g < regions.size(); ++g) {
    add_ring(regions[g].outer, static_cast<int>(g), true);
    for (const auto& hole : regions[g].holes) add_ring(hole, static_cast<int>(g), false);
  }
  if (edges_.empty()) return;

  x0_ = y0_ = std::numeric_limits<double>::infinity();
  x1_ = y1_ = -x0_;
  for (const Edge& e : edges_) {
    for (const Vec2* p : {&e.a, &e.b}) {
      x0_ = std::min(x0_, (*p)[0]), x1_ = std::max(x1_, (*p)[0]);
      y0_ = std::min(y0_, (*p)[1]), y1_ = std::max(y1_, (*p)[1]);
    }
  }
  box_scale_ = std::max({std::fabs(x0_), std::fabs(x1_), std::fabs(y0_), std::fabs(y1_), x1_ - x0_, y1_ - y0_});
  // About one cell per edge (outlines are curves: most cells stay empty, the busy ones hold a
  // few edges), at most ~1024 a side so a huge sparse box cannot exhaust memory.
  const double w = x1_ - x0_, h = y1_ - y0_;
  const double extent = std::max({w, h, 1e-9});
  cell_ = std::max({std::sqrt(std::max(w * h, extent * extent * 1e-6) / static_cast<double>(edges_.size())),
                    extent / 1024.0, 1e-9});
  nx_ = static_cast<long>(std::floor(w / cell_)) + 1;
  ny_ = static_cast<long>(std::floor(h / cell_)) + 1;

  // Two passes (count, fill) over the same conservative visits give compact cell lists.
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  cell_start_.assign(cells + 1, 0);
  row_start_.assign(static_cast<std::size_t>(ny_) + 1, 0);
  auto rows_of = [this](const Edge& e, auto&& visit) {
    const double slack = rounding_slack(e.a, e.b);
    const long lo = cell_y(std::min(e.a[1], e.b[1]) - slack), hi = cell_y(std::max(e.a[1], e.b[1]) + slack);
    for (long r = lo; r <= hi; ++r) visit(static_cast<std::size_t>(r));
  };
  // One visit per edge, remembered (cell, edge) in edge order; a counting sort then lists each
  // cell's edges in edge order, as two visiting passes (count, fill) would.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> visits;  // (cell, edge)
  visits.reserve(2 * edges_.size());
  for (std::uint32_t i = 0; i < edges_.size(); ++i) {
    const Edge& e = edges_[i];
    for_each_cell(e.a, e.b, 0.0, [&](std::size_t c) {
      ++cell_start_[c + 1];
      visits.emplace_back(static_cast<std::uint32_t>(c), i);
    });
    rows_of(e, [&](std::size_t r) { ++row_start_[r + 1]; });
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  for (std::size_t r = 0; r < static_cast<std::size_t>(ny_); ++r) row_start_[r + 1] += row_start_[r];
  cell_edges_.resize(cell_start_.back());
  row_edges_.resize(row_start_.back());
  std::vector<std::uint32_t> cell_fill(cell_start_.begin(), cell_start_.end() - 1);
  std::vector<std::uint32_t> row_fill(row_start_.begin(), row_start_.end() - 1);
  for (const auto& [c, i] : visits) cell_edges_[cell_fill[c]++] = i;
  for (std::uint32_t i = 0; i < edges_.size(); ++i) rows_of(edges_[i], [&](std::size_t r) { row_edges_[row_fill[r]++] = i; });
}

const std::vector<double>& BoundaryIndex::ring_arc(std::size_t r) const {
  // Only comb routes ask, on few of the indices built: computed on the first question (once,
  // for every ring, so concurrent const queries stay safe).
  std::call_once(arcs_once_, [this] {
    ring_arc_.resize(rings_.size());
    for (std::size_t k = 0; k < rings_.size(); ++k) {
      const std::vector<Vec2>& points = rings_[k];
      std::vector<double>& arc = ring_arc_[k];
      arc.reserve(points.size() + 1);
      arc.push_back(0.0);
      for (std::size_t i = 0; i < points.size(); ++i) {
        const Vec2& a = points[i];
        const Vec2& b = points[(i + 1) % points.size()];
        arc.push_back(arc.back() + std::hypot(b[0] - a[0], b[1] - a[1]));
      }
    }
  });
  return ring_arc_[r];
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
  if (edges_.empty()) return;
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
  if (edges_.empty()) return;
  const double m = rounding_slack(lo, hi);
  if (hi[0] + m < x0_ || lo[0] - m > x1_ || hi[1] + m < y0_ || lo[1] - m > y1_) return;
  const long ix0 = cell_x(lo[0] - m), ix1 = cell_x(hi[0] + m), iy0 = cell_y(lo[1] - m), iy1 = cell_y(hi[1] + m);
  for (long iy = iy0; iy <= iy1; ++iy) {
    const auto row = static_cast<std::size_t>(iy * nx_);
    const std::uint32_t first = cell_start_[row + static_cast<std::size_t>(ix0)];
    const std::uint32_t last = cell_start_[row + static_cast<std::size_t>(ix1) + 1];
    for (std::uint32_t k = first; k < last; ++k) {
      const Edge& e = edges_[cell_edges_[k]];
      if (!boxes_disjoint(lo, hi, e.a, e.b)) out.push_back({e.a, e.b});
    }
  }
}

bool BoundaryIndex::meets(const Vec2& a, const Vec2& b) const {
  bool found = false;
  for_each_cell(a, b, 0.0, [&](std::size_t c) {
    for (std::uint32_t k = cell_start_[c]; !found && k < cell_start_[c + 1]; ++k) {
      const Edge& e = edges_[cell_edges_[k]];
      found = !boxes_disjoint(a, b, e.a, e.b) && segments_meet(a, b, e.a, e.b);
    }
  });
  return found;
}

std::vector<Contact> BoundaryIndex::contacts(const Vec2& a, const Vec2& b) const {
  std::vector<std::uint32_t> near;
  for_each_cell(a, b, 0.0, [&](std::size_t c) {
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const Edge& e = edges_[cell_edges_[k]];
      if (!boxes_disjoint(a, b, e.a, e.b)) near.push_back(cell_edges_[k]);
    }
  });
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());

  std::vector<Contact> found;
  for (const std::uint32_t i : near) {
    const Edge& e = edges_[i];
    auto add = [&](double t, const Vec2& p) { found.push_back({t, p, e.ring, e.index}); };
    if (a == b) {
      if (segments_meet(a, b, e.a, e.b)) add(0, a);
      continue;
    }
    const int o1 = orientation(a, b, e.a), o2 = orientation(a, b, e.b);
    const int o3 = orientation(e.a, e.b, a), o4 = orientation(e.a, e.b, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) {
      // A proper crossing: its position is the only rounded quantity.
      const double ex = e.b[0] - e.a[0], ey = e.b[1] - e.a[1];
      const double sx = b[0] - a[0], sy = b[1] - a[1];
      const double t = std::clamp(((e.a[0] - a[0]) * ey - (e.a[1] - a[1]) * ex) / (sx * ey - sy * ex), 0.0, 1.0);
      add(t, {a[0] + t * sx, a[1] + t * sy});
      continue;
    }
    if (o1 == 0 && collinear_between(a, b, e.a)) add(parameter_of(a, b, e.a), e.a);
    if (o2 == 0 && collinear_between(a, b, e.b)) add(parameter_of(a, b, e.b), e.b);
    if (o3 == 0 && collinear_between(e.a, e.b, a)) add(0, a);
    if (o4 == 0 && collinear_between(e.a, e.b, b)) add(1, b);
  }
  return found;
}

Location BoundaryIndex::locate(const Vec2& p, double tol) const {
  Location where;
  if (edges_.empty()) return where;
  if (tol > 0) {
    double nearest = tol;
    for_each_cell(p, p, tol, [&](std::size_t c) {
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const Edge& e = edges_[cell_edges_[k]];
        const double d = distance_to_segment(p, e.a, e.b);
        if (d <= nearest) nearest = d, where = {ring_region_[e.ring], true, e.ring, e.index};
      }
    });
    if (where.on_boundary) return where;
  }
  // Ray to +x: an edge counts when p's y lies in its half-open y-range and p is left of it
  // (exact: comparisons and one orientation).
  std::vector<std::uint32_t> crossed;
  const auto row = static_cast<std::size_t>(cell_y(p[1]));
  for (std::uint32_t k = row_start_[row]; k < row_start_[row + 1]; ++k) {
    const Edge& e = edges_[row_edges_[k]];
    if ((e.a[1] > p[1]) == (e.b[1] > p[1])) continue;
    const bool up = e.b[1] > e.a[1];
    const int o = up ? orientation(e.a, e.b, p) : orientation(e.b, e.a, p);
    if (o == 0) return {ring_region_[e.ring], true, e.ring, e.index};
    if (o > 0) crossed.push_back(e.ring);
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
