// SPDX-License-Identifier: GPL-3.0-or-later
// Print order and travel decisions for one layer's paths. Greedy nearest neighbour: from the
// current point, the free path with the nearest possible start (any vertex of a closed path,
// either end of an open one) goes next, rotated or reversed to begin there. A grid of entry
// points answers each step near the current point, so tens of thousands of paths per layer stay
// cheap. Ties go to the lower index, the earlier vertex and the unreversed direction.
// Then each travel is judged against the part: straight if it meets no boundary; combed along
// the boundary if both ends lie in one region and a short enough route is found; else retract.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "internal/geometry_boundary_index.h"
#include "internal/geometry_comb.h"
#include "internal/order.h"

namespace hatch3d::toolpath {
namespace {

double squared_distance(const Vec2& a, const Vec2& b) {
  const double x = b[0] - a[0], y = b[1] - a[1];
  return x * x + y * y;
}

Vec2 end_of(const Path& path) { return path.closed ? path.points.front() : path.points.back(); }

struct Entry {
  double squared = std::numeric_limits<double>::infinity();
  std::size_t vertex = 0;  // closed: the new first vertex; open: 0 forwards, 1 reversed
};

// Begins the path at its entry; per-segment arrays follow their segments.
void enter_at(Path& path, const Entry& entry) {
  const std::size_t segments = path.segment_count();
  auto per_segment = [&](std::vector<double>& values, auto&& change) {
    if (values.size() == segments) change(values);
  };
  if (path.closed && entry.vertex != 0) {
    // Segment i runs points[i] -> points[i + 1 mod n]: one rotation serves both arrays.
    const auto shift = static_cast<std::ptrdiff_t>(entry.vertex);
    std::rotate(path.points.begin(), path.points.begin() + shift, path.points.end());
    auto rotate = [&](std::vector<double>& v) { std::rotate(v.begin(), v.begin() + shift, v.end()); };
    per_segment(path.width, rotate);
    per_segment(path.speed, rotate);
  } else if (!path.closed && entry.vertex == 1) {
    auto reverse = [](std::vector<double>& v) { std::reverse(v.begin(), v.end()); };
    std::reverse(path.points.begin(), path.points.end());
    per_segment(path.width, reverse);
    per_segment(path.speed, reverse);
  }
}

// The entry points of the free paths (every vertex of a closed path, both ends of an open one)
// in a uniform grid. A query searches square rings of cells outwards until no closer entry can
// remain, so the answer is the exact nearest entry with the same ties as a full scan: lowest
// distance, then path, then entry (the earlier vertex; forwards before reversed).
class EntryGrid {
 public:
  EntryGrid(const std::vector<Path>& paths, const std::vector<std::size_t>& free) {
    for (const std::size_t i : free) {
      const Path& path = paths[i];
      if (path.closed) {
        for (std::size_t v = 0; v < path.points.size(); ++v) entries_.push_back({path.points[v], i, v});
      } else {
        entries_.push_back({path.points.front(), i, 0});
        entries_.push_back({path.points.back(), i, 1});
      }
    }
    build();
  }

  // The nearest entry of a path not yet taken; {SIZE_MAX, ...} when every path is taken.
  std::pair<std::size_t, Entry> nearest(const Vec2& at, const std::vector<bool>& taken) {
    if (live_ * 4 < entries_.size() && entries_.size() > 64) {  // mostly stale: rebuild smaller
      entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [&](const Item& e) { return taken[e.path]; }),
                     entries_.end());
      build();
    }
    std::size_t best_path = SIZE_MAX;
    Entry best;
    if (entries_.empty()) return {best_path, best};
    const long cx = cell(at[0], x0_, nx_), cy = cell(at[1], y0_, ny_);
    const long rings = std::max(nx_, ny_);
    for (long r = 0; r <= rings; ++r) {
      // Cells of ring r lie outside the box of rings < r; when `at` is inside that box, its
      // distance to the box's border bounds every entry still unseen.
      if (r > 0 && best_path != SIZE_MAX) {
        const double left = x0_ + static_cast<double>(cx - r + 1) * size_, right = x0_ + static_cast<double>(cx + r) * size_;
        const double bottom = y0_ + static_cast<double>(cy - r + 1) * size_, top = y0_ + static_cast<double>(cy + r) * size_;
        const double margin = std::min({at[0] - left, right - at[0], at[1] - bottom, top - at[1]});
        if (margin > 0 && margin * margin > best.squared) break;
      }
      for (long iy = cy - r; iy <= cy + r; ++iy) {
        if (iy < 0 || iy >= ny_) continue;
        const bool edge_row = iy == cy - r || iy == cy + r;
        for (long ix = cx - r; ix <= cx + r; ix += edge_row ? 1 : 2 * r) {
          if (ix >= 0 && ix < nx_) visit(static_cast<std::size_t>(iy * nx_ + ix), at, taken, best_path, best);
          if (r == 0) break;
        }
      }
    }
    return {best_path, best};
  }

  void take(const Path& path) { live_ -= path.closed ? path.points.size() : 2; }

 private:
  struct Item {
    Vec2 p;
    std::size_t path, entry;
  };

  long cell(double v, double origin, long count) const {
    const double f = std::floor((v - origin) / size_);
    return f < 0 ? 0 : f > static_cast<double>(count - 1) ? count - 1 : static_cast<long>(f);
  }

  void visit(std::size_t c, const Vec2& at, const std::vector<bool>& taken, std::size_t& best_path, Entry& best) const {
    for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) {
      const Item& e = entries_[order_[k]];
      if (taken[e.path]) continue;
      const double d = squared_distance(at, e.p);
      if (best_path == SIZE_MAX || d < best.squared ||
          (d == best.squared && (e.path < best_path || (e.path == best_path && e.entry < best.vertex)))) {
        best_path = e.path, best = {d, e.entry};
      }
    }
  }

  void build() {
    live_ = entries_.size();
    if (entries_.empty()) return;
    double x1 = entries_[0].p[0], y1 = entries_[0].p[1];
    x0_ = x1, y0_ = y1;
    for (const Item& e : entries_) {
      x0_ = std::min(x0_, e.p[0]), x1 = std::max(x1, e.p[0]);
      y0_ = std::min(y0_, e.p[1]), y1 = std::max(y1, e.p[1]);
    }
    const double w = x1 - x0_, h = y1 - y0_, extent = std::max({w, h, 1e-9});
    // About one entry per cell, at most ~1024 cells a side.
    size_ = std::max({std::sqrt(std::max(w * h, extent * extent * 1e-6) / static_cast<double>(entries_.size())),
                      extent / 1024.0, 1e-9});
    nx_ = static_cast<long>(std::floor(w / size_)) + 1;
    ny_ = static_cast<long>(std::floor(h / size_)) + 1;
    start_.assign(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
    std::vector<std::size_t> cell_of(entries_.size());
    for (std::size_t k = 0; k < entries_.size(); ++k) {
      cell_of[k] = static_cast<std::size_t>(cell(entries_[k].p[1], y0_, ny_) * nx_ + cell(entries_[k].p[0], x0_, nx_));
      ++start_[cell_of[k] + 1];
    }
    for (std::size_t c = 0; c + 1 < start_.size(); ++c) start_[c + 1] += start_[c];
    order_.resize(entries_.size());
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < entries_.size(); ++k) order_[fill[cell_of[k]]++] = k;
  }

  std::vector<Item> entries_;
  std::size_t live_ = 0;
  double x0_ = 0, y0_ = 0, size_ = 1;
  long nx_ = 1, ny_ = 1;
  std::vector<std::size_t> start_, order_;
};

}  // namespace

Vec2 order_paths(std::vector<Path>& paths, std::size_t fixed_first, const Vec2& start,
                 const std::vector<polygon::Region>& part, const TravelSettings& settings) {
  return order_paths(paths, fixed_first, start, geometry::BoundaryIndex(part), settings);
}

Vec2 order_paths(std::vector<Path>& paths, std::size_t fixed_first, const Vec2& start,
                 const geometry::BoundaryIndex& boundary, const TravelSettings& settings) {
  fixed_first = std::min(fixed_first, paths.size());
  std::vector<Path> ordered;
  ordered.reserve(paths.size());
  Vec2 at = start;
  for (std::size_t i = 0; i < fixed_first; ++i) {
    ordered.push_back(std::move(paths[i]));
    if (!ordered.back().points.empty()) at = end_of(ordered.back());
  }

  // Free paths with points take part in the search; empty ones go last, as they came.
  std::vector<std::size_t> free, empty;
  for (std::size_t i = fixed_first; i < paths.size(); ++i) (paths[i].points.empty() ? empty : free).push_back(i);
  EntryGrid grid(paths, free);
  std::vector<bool> taken(paths.size(), false);
  for (std::size_t count = 0; count < free.size(); ++count) {
    const auto [index, entry] = grid.nearest(at, taken);
    Path& chosen = paths[index];
    taken[index] = true;
    grid.take(chosen);
    enter_at(chosen, entry);
    at = end_of(chosen);
    ordered.push_back(std::move(chosen));
  }
  for (const std::size_t i : empty) ordered.push_back(std::move(paths[i]));
  paths = std::move(ordered);

  // Travel decisions, in print order.
  constexpr double kTolerance = 1e-9;  // mm: a point this close to an outline lies on it
  Vec2 from = start;
  for (Path& path : paths) {
    path.retract = false;
    path.travel_via.clear();
    if (path.points.empty()) continue;
    const Vec2 to = path.points.front();
    if (from != to && boundary.meets(from, to)) {
      path.retract = true;
      if (settings.combing) {
        const geometry::Location a = boundary.locate(from, kTolerance), b = boundary.locate(to, kTolerance);
        if (a.region >= 0 && a.region == b.region) {
          if (auto via = geometry::comb_route(boundary, a.region, from, to)) {
            path.retract = false;
            path.travel_via = std::move(*via);
          }
        }
      }
    }
    from = end_of(path);
  }
  return from;
}

}  // namespace hatch3d::toolpath
