// SPDX-License-Identifier: GPL-3.0-or-later
// Zig-zag joining of clipped lines. The segments come line by line (clip_lines' order); a
// polyline grows from its last end to the nearest free end on the next line, while that join is
// at most max_join long and lies in the closed regions (between its contacts with the boundary
// every piece is inside or on it: joins along a straight boundary edge are fine, joins across
// a notch or a hole are not). Greedy and in input order, so the result is deterministic.
#include <algorithm>
#include <cmath>
#include <tuple>

#include "internal/geometry_boundary_index.h"
#include "internal/order.h"

namespace hatch3d::toolpath {
namespace {

double distance(const Vec2& a, const Vec2& b) { return std::hypot(b[0] - a[0], b[1] - a[1]); }

// Groups consecutive segments into lines by their offset along the common normal. Pieces of
// one line agree on it to rounding (~1e-12 mm); lines are a spacing (>= ~0.05 mm) apart.
std::vector<std::vector<std::size_t>> group_lines(const std::vector<std::array<Vec2, 2>>& segments) {
  std::size_t longest = 0;
  double scale = 1;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (distance(segments[i][0], segments[i][1]) > distance(segments[longest][0], segments[longest][1])) longest = i;
    for (const Vec2& p : segments[i]) scale = std::max({scale, std::fabs(p[0]), std::fabs(p[1])});
  }
  const Vec2& a = segments[longest][0];
  const Vec2& b = segments[longest][1];
  const double length = std::max(distance(a, b), 1e-300);
  const Vec2 normal{-(b[1] - a[1]) / length, (b[0] - a[0]) / length};
  const double same_line = 1e-7 + 1e-12 * scale;
  std::vector<std::vector<std::size_t>> lines;
  double previous = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Vec2& p = segments[i][0];
    const double v = normal[0] * p[0] + normal[1] * p[1];
    if (lines.empty() || std::fabs(v - previous) > same_line) lines.emplace_back();
    lines.back().push_back(i);
    previous = v;
  }
  return lines;
}

}  // namespace

std::vector<std::vector<Vec2>> connect_lines(const std::vector<std::array<Vec2, 2>>& segments,
                                             const std::vector<polygon::Region>& regions, double max_join) {
  std::vector<std::vector<Vec2>> polylines;
  if (segments.empty()) return polylines;
  const auto lines = group_lines(segments);
  const geometry::BoundaryIndex boundary(regions);
  constexpr double kTolerance = 1e-9;  // mm: join ends lie on the boundary up to rounding

  std::vector<bool> used(segments.size(), false);
  for (std::size_t first_line = 0; first_line < lines.size(); ++first_line) {
    for (const std::size_t first : lines[first_line]) {
      if (used[first]) continue;
      used[first] = true;
      std::vector<Vec2> polyline = {segments[first][0], segments[first][1]};
      for (std::size_t line = first_line; line + 1 < lines.size(); ++line) {
        const Vec2 end = polyline.back();
        std::vector<std::tuple<double, std::size_t, int>> candidates;  // (distance, segment, its end)
        for (const std::size_t j : lines[line + 1]) {
          if (used[j]) continue;
          for (int e = 0; e < 2; ++e) {
            const double d = distance(end, segments[j][e]);
            if (d <= max_join) candidates.emplace_back(d, j, e);
          }
        }
        std::sort(candidates.begin(), candidates.end());
        // The nearest few only: on ragged outlines many ends are near and most joins fail.
        constexpr std::size_t kTries = 4;
        if (candidates.size() > kTries) candidates.resize(kTries);
        bool joined = false;
        for (const auto& [d, j, e] : candidates) {
          if (!boundary.segment_within(end, segments[j][e], kTolerance)) continue;
          if (segments[j][e] != end) polyline.push_back(segments[j][e]);
          polyline.push_back(segments[j][1 - e]);
          used[j] = joined = true;
          break;
        }
        if (!joined) break;
      }
      polylines.push_back(std::move(polyline));
    }
  }
  return polylines;
}

}  // namespace hatch3d::toolpath
