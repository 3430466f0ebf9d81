// SPDX-License-Identifier: GPL-3.0-or-later
// Parallel lines clipped to regions, as a scanline does it: in the frame u along the lines,
// v along their normal, every boundary edge meets the lines whose v lies in its half-open
// v-range [min, max). That is the exact crossing set of the line at v + epsilon, so a line
// through a vertex counts it once where the boundary passes through and twice (an empty piece,
// dropped) or not at all where it turns back; edges along a line count never. Pieces are then
// the even-odd pairs along each line (regions are simple and properly nested).
//
// Cost: O(E + H log H) for E edges and H hits; each edge visits only the lines it spans.
#include <algorithm>
#include <cmath>

#include "toolpath/toolpath.h"

namespace hatch3d::toolpath {

std::vector<std::array<Vec2, 2>> clip_lines(const std::vector<polygon::Region>& regions, double angle_deg,
                                            double spacing, double phase) {
  std::vector<std::array<Vec2, 2>> pieces;
  if (!(spacing > 0) || !std::isfinite(spacing) || !std::isfinite(angle_deg) || !std::isfinite(phase)) return pieces;

  // Exact directions at multiples of 90 degrees, so axis-aligned lines keep exact coordinates.
  double c = 0, s = 0;
  const double quarter = angle_deg / 90.0;
  if (quarter == std::round(quarter)) {
    const long q = ((static_cast<long>(std::fmod(quarter, 4.0)) % 4) + 4) % 4;
    c = q == 0 ? 1 : q == 2 ? -1 : 0;
    s = q == 1 ? 1 : q == 3 ? -1 : 0;
  } else {
    const double radians = angle_deg * (3.14159265358979323846 / 180.0);
    c = std::cos(radians), s = std::sin(radians);
  }
  auto u_of = [&](const Vec2& p) { return c * p[0] + s * p[1]; };
  auto v_of = [&](const Vec2& p) { return -s * p[0] + c * p[1]; };
  const double base = phase - std::floor(phase / spacing) * spacing;
  // One formula for a line's offset, used by every edge, keeps the half-open tests consistent.
  auto line_v = [&](long k) { return base + static_cast<double>(k) * spacing; };

  struct Hit {
    long line;
    double u;
    Vec2 p;
  };
  std::vector<Hit> hits;
  auto add_ring = [&](const std::vector<Vec2>& ring) {
    const std::size_t n = ring.size();
    if (n < 3) return;
    std::vector<double> us(n), vs(n);  // per vertex, so both edges at a vertex see the same v
    for (std::size_t i = 0; i < n; ++i) us[i] = u_of(ring[i]), vs[i] = v_of(ring[i]);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const double va = vs[i], vb = vs[j];
      if (va == vb) continue;
      const double lo = std::min(va, vb), hi = std::max(va, vb);
      const long first = static_cast<long>(std::ceil((lo - base) / spacing)) - 1;
      const long last = static_cast<long>(std::floor((hi - base) / spacing)) + 1;
      for (long k = first; k <= last; ++k) {
        const double v = line_v(k);
        if (!(lo <= v && v < hi)) continue;
        const double t = (v - va) / (vb - va);
        const double u = us[i] + t * (us[j] - us[i]);
        // Back from (u, v): axis-aligned lines keep their coordinate exactly.
        hits.push_back({k, u, {c * u - s * v, s * u + c * v}});
      }
    }
  };
  for (const polygon::Region& region : regions) {
    add_ring(region.outer);
    for (const auto& hole : region.holes) add_ring(hole);
  }
  if (hits.empty()) return pieces;

  // Bucket by line (counting sort), then order each line's hits along it.
  long kmin = hits.front().line, kmax = kmin;
  for (const Hit& h : hits) kmin = std::min(kmin, h.line), kmax = std::max(kmax, h.line);
  const auto lines = static_cast<std::size_t>(kmax - kmin + 1);
  std::vector<std::size_t> start(lines + 1, 0);
  for (const Hit& h : hits) ++start[static_cast<std::size_t>(h.line - kmin) + 1];
  for (std::size_t i = 0; i < lines; ++i) start[i + 1] += start[i];
  std::vector<Hit> sorted(hits.size());
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (const Hit& h : hits) sorted[fill[static_cast<std::size_t>(h.line - kmin)]++] = h;
  }
  constexpr double kShortest = 1e-9;  // mm: shorter pieces are pinches and grazes, not lines
  for (std::size_t line = 0; line < lines; ++line) {
    const auto first = sorted.begin() + static_cast<std::ptrdiff_t>(start[line]);
    const auto last = sorted.begin() + static_cast<std::ptrdiff_t>(start[line + 1]);
    std::sort(first, last, [](const Hit& x, const Hit& y) { return x.u < y.u; });
    for (auto h = first; last - h >= 2; h += 2) {
      if (h[1].u - h[0].u >= kShortest) pieces.push_back({h[0].p, h[1].p});
    }
  }
  return pieces;
}

}  // namespace hatch3d::toolpath
