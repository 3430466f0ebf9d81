// SPDX-License-Identifier: GPL-3.0-or-later
// simplify_path: drops the points of a path that lie within max_deviation of the line the path
// would take without them (Douglas-Peucker, run by run).
//
// Input: a Path, max_deviation in mm (0: nothing changes). Output: the same path with fewer
// points: its first point (the seam, where the travel arrives), its last (an open path's end) and
// every point where the bead's width or speed changes are kept, so a horizontal hatching sample
// keeps its width and a displaced outer wall keeps every step of its offset larger than
// max_deviation; no point of the old path lies farther than max_deviation from the new one.
//
// Why: the slice of a fine mesh puts an outline point on every face it crosses (a 200k-triangle
// sphere: about 900 per loop), and the walls inherit them; segments of a few um cost the
// printer's planner a line each and move nothing a bead of 0.35 mm can show.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "toolpath/toolpath.h"

namespace hatch3d::toolpath {

namespace {

// Squared distance from p to the segment a-b (to a when a == b: a loop's run back to its start).
double squared_distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length2 = dx * dx + dy * dy;
  double t = 0;
  if (length2 > 0) t = std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2, 0.0, 1.0);
  const double ex = a[0] + t * dx - p[0], ey = a[1] + t * dy - p[1];
  return ex * ex + ey * ey;
}

// Marks in `keep` the points of points[first..last] (indices into `at`, which may wrap) that
// Douglas-Peucker keeps within `tolerance2` (squared); first and last are kept by the caller.
void mark_run(const std::vector<Vec2>& points, const std::vector<std::size_t>& at, std::size_t first, std::size_t last,
              double tolerance2, std::vector<bool>& keep) {
  std::vector<std::pair<std::size_t, std::size_t>> stack{{first, last}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (j <= i + 1) continue;
    double farthest = -1;
    std::size_t k = i;
    for (std::size_t m = i + 1; m < j; ++m) {
      const double d = squared_distance_to_segment(points[at[m]], points[at[i]], points[at[j]]);
      if (d > farthest) {
        farthest = d;
        k = m;
      }
    }
    if (farthest <= tolerance2) continue;
    keep[k] = true;
    stack.emplace_back(i, k);
    stack.emplace_back(k, j);
  }
}

}  // namespace

void simplify_path(Path& path, double max_deviation) {
  const std::size_t n = path.points.size();
  const std::size_t segments = path.segment_count();
  if (!(max_deviation > 0) || n < 3 || path.width.size() != segments || path.speed.size() != segments) return;
  // The path as a polyline of `count` points: a closed one comes back to its first point.
  const std::size_t count = path.closed ? n + 1 : n;
  std::vector<std::size_t> at(count);
  for (std::size_t m = 0; m < count; ++m) at[m] = m % n;
  std::vector<bool> keep(count, false);
  keep[0] = keep[count - 1] = true;
  // A point where the bead changes (width or speed of the segments on either side) stays.
  for (std::size_t m = 1; m + 1 < count; ++m) {
    if (path.width[m - 1] != path.width[m] || path.speed[m - 1] != path.speed[m]) keep[m] = true;
  }
  const double tolerance2 = max_deviation * max_deviation;
  std::size_t first = 0;
  for (std::size_t m = 1; m < count; ++m) {
    if (!keep[m]) continue;
    mark_run(path.points, at, first, m, tolerance2, keep);
    first = m;
  }
  std::size_t kept = 0;
  for (std::size_t m = 0; m + (path.closed ? 1 : 0) < count; ++m) kept += keep[m] ? 1 : 0;
  if (kept == n || (path.closed && kept < 3)) return;  // a loop smaller than the tolerance stays as it is
  std::vector<Vec2> points;
  std::vector<double> width, speed;
  points.reserve(kept);
  width.reserve(kept);
  speed.reserve(kept);
  for (std::size_t m = 0; m + (path.closed ? 1 : 0) < count; ++m) {
    if (!keep[m]) continue;
    points.push_back(path.points[m]);
    // Every segment of a run has the run's width and speed: the kept segment takes its first's.
    if (m < segments) {
      width.push_back(path.width[m]);
      speed.push_back(path.speed[m]);
    }
  }
  path.points = std::move(points);
  path.width = std::move(width);
  path.speed = std::move(speed);
}

}  // namespace hatch3d::toolpath
