// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a calibration's curves and a surface. Output: the lightness a share prints there, and
// its inverse: the share that prints a lightness.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tone/tone.h"

namespace hatch3d::tone {
namespace {

// A curve at share f: linear between its points, its end values beyond them.
double curve_at(const CalibrationCurve& c, double f) {
  if (c.share.empty()) throw std::invalid_argument("calibration: a curve without points");
  if (f <= c.share.front()) return c.lightness.front();
  if (f >= c.share.back()) return c.lightness.back();
  const auto it = std::upper_bound(c.share.begin(), c.share.end(), f);
  const std::size_t i = static_cast<std::size_t>(it - c.share.begin());
  const double t = (f - c.share[i - 1]) / (c.share[i] - c.share[i - 1]);
  return c.lightness[i - 1] + t * (c.lightness[i] - c.lightness[i - 1]);
}

// Whether curve c measures surfaces of this facing (a wall and a flat surface serve both).
bool serves(const CalibrationCurve& c, bool facing_up) {
  return c.facing_up == facing_up || c.slope_deg >= 90 || c.slope_deg <= 0;
}

}  // namespace

Surface surface_of_normal(const std::array<double, 3>& n) {
  const double xy = std::hypot(n[0], n[1]);
  if (!(xy > 0) && !(std::abs(n[2]) > 0)) return {90, true};
  // The angle between the surface and the horizontal is the normal's angle from the vertical.
  constexpr double kDegrees = 180 / 3.14159265358979323846;
  return {std::atan2(xy, std::abs(n[2])) * kDegrees, n[2] >= 0};
}

namespace {

// The curves a surface reads: the nearest of its facing at or below and at or above its slope,
// blended linearly in the slope; chosen once per surface, evaluated at any share.
struct Blend {
  const CalibrationCurve* below = nullptr;  // alone when `above` is null
  const CalibrationCurve* above = nullptr;
  double t = 0;  // weight of `above`
  double at(double share) const {
    return above ? (1 - t) * curve_at(*below, share) + t * curve_at(*above, share) : curve_at(*below, share);
  }
};

Blend blend_for(const Calibration& cal, const Surface& surface) {
  if (cal.curves.empty()) throw std::invalid_argument("calibrated_lightness: no curves");
  const CalibrationCurve* below = nullptr;
  const CalibrationCurve* above = nullptr;
  for (const CalibrationCurve& c : cal.curves) {
    if (!serves(c, surface.facing_up)) continue;
    if (c.slope_deg <= surface.slope_deg && (!below || c.slope_deg > below->slope_deg)) below = &c;
    if (c.slope_deg >= surface.slope_deg && (!above || c.slope_deg < above->slope_deg)) above = &c;
  }
  if (!below && !above) {
    // No curve of this facing: the nearest slope of any.
    const CalibrationCurve* nearest = &cal.curves.front();
    for (const CalibrationCurve& c : cal.curves)
      if (std::abs(c.slope_deg - surface.slope_deg) < std::abs(nearest->slope_deg - surface.slope_deg)) nearest = &c;
    return {nearest, nullptr, 0};
  }
  if (!below) return {above, nullptr, 0};
  if (!above || above == below || above->slope_deg == below->slope_deg) return {below, nullptr, 0};
  return {below, above, (surface.slope_deg - below->slope_deg) / (above->slope_deg - below->slope_deg)};
}

}  // namespace

double calibrated_lightness(const Calibration& cal, double share, const Surface& surface) {
  return blend_for(cal, surface).at(share);
}

double calibrated_share(const Calibration& cal, double lightness, const Surface& surface) {
  // The blend of non-decreasing curves is non-decreasing in the share: bisection finds the least
  // share that reaches the lightness (to 1e-9 of a share, far below what a bead shows).
  const Blend blend = blend_for(cal, surface);
  if (lightness <= blend.at(0.0)) return 0.0;
  if (lightness >= blend.at(1.0)) return 1.0;
  double lo = 0, hi = 1;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (blend.at(mid) < lightness ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace hatch3d::tone
