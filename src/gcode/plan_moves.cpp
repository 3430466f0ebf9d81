// SPDX-License-Identifier: GPL-3.0-or-later
// The time estimate: a trapezoidal motion planner in the way firmware plans a buffer, over a
// whole layer (the layer ends at rest; so does every retraction and filament-only move).
#include <algorithm>
#include <cmath>

#include "internal/emit.h"

namespace hatch3d::gcode::detail {

namespace {

struct Segment {
  double length = 0;     // mm along the path (XYZ)
  double ux = 0, uy = 0, uz = 0;  // unit direction
  double speed = 0;      // nominal mm/s after the axis limits
};

// Time over `length` from v0 to v1 with cruise speed vmax and acceleration a; v0, v1 <= vmax
// and reachable from each other within the length (the planner's passes make sure).
double trapezoid_time(double length, double v0, double v1, double vmax, double a) {
  const double accelerate = (vmax * vmax - v0 * v0) / (2 * a);
  const double decelerate = (vmax * vmax - v1 * v1) / (2 * a);
  if (accelerate + decelerate <= length) {
    return (vmax - v0) / a + (vmax - v1) / a + (length - accelerate - decelerate) / vmax;
  }
  // Triangle: the peak where the acceleration from v0 meets the deceleration to v1.
  const double peak = std::sqrt(std::max({(2 * a * length + v0 * v0 + v1 * v1) / 2, v0 * v0, v1 * v1}));
  return (peak - v0) / a + (peak - v1) / a;
}

}  // namespace

void plan_moves(std::vector<Move>& moves, std::int64_t x0, std::int64_t y0, std::int64_t z0, const Machine& m) {
  const std::size_t n = moves.size();
  if (n == 0) return;
  const double a = m.acceleration;
  std::vector<Segment> seg(n);
  std::int64_t px = x0, py = y0, pz = z0;
  for (std::size_t i = 0; i < n; ++i) {
    Move& mv = moves[i];
    const double dx = static_cast<double>(mv.x - px) / kUnitsPerMm;
    const double dy = static_cast<double>(mv.y - py) / kUnitsPerMm;
    const double dz = static_cast<double>(mv.z - pz) / kUnitsPerMm;
    px = mv.x, py = mv.y, pz = mv.z;
    Segment& s = seg[i];
    const double requested = static_cast<double>(mv.f) / kFUnitsPerMmS;
    s.length = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (s.length == 0) {
      // Filament only (or nothing): no path acceleration is modelled, distance / speed.
      const double speed = std::min(requested, m.max_speed_e);
      mv.time = speed > 0 ? std::abs(mv.de) / speed : 0;
      continue;
    }
    s.ux = dx / s.length, s.uy = dy / s.length, s.uz = dz / s.length;
    // F is the speed along the XYZ path; each axis (and E) then caps it in proportion.
    double v = requested;
    const double xy = std::hypot(dx, dy);
    if (xy > 0) v = std::min(v, m.max_speed_xy * s.length / xy);
    if (dz != 0) v = std::min(v, m.max_speed_z * s.length / std::abs(dz));
    if (mv.de != 0) v = std::min(v, m.max_speed_e * s.length / std::abs(mv.de));
    s.speed = v;
  }

  // entry[i]: speed at the start of move i; entry[n] = 0 (the layer ends at rest).
  std::vector<double> entry(n + 1, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const Segment& p = seg[i - 1];
    const Segment& s = seg[i];
    if (p.length == 0 || s.length == 0) continue;  // around a retraction: at rest
    // Classic jerk: the same speed v on both sides changes each axis by v |u_b - u_a|.
    const double change = std::max({std::abs(s.ux - p.ux), std::abs(s.uy - p.uy), std::abs(s.uz - p.uz)});
    double v = std::min(p.speed, s.speed);
    if (change > 0) v = std::min(v, m.jerk / change);
    entry[i] = v;
  }
  // Backward: each move must be able to slow down to the next one's entry speed...
  for (std::size_t i = n; i-- > 0;) {
    if (seg[i].length == 0) continue;
    entry[i] = std::min(entry[i], std::sqrt(entry[i + 1] * entry[i + 1] + 2 * a * seg[i].length));
  }
  // ... and forward: to reach its exit speed from its entry speed.
  for (std::size_t i = 0; i < n; ++i) {
    if (seg[i].length == 0) continue;
    entry[i + 1] = std::min(entry[i + 1], std::sqrt(entry[i] * entry[i] + 2 * a * seg[i].length));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (seg[i].length == 0) continue;
    moves[i].time = trapezoid_time(seg[i].length, entry[i], entry[i + 1], seg[i].speed, a);
  }
}

}  // namespace hatch3d::gcode::detail
