// SPDX-License-Identifier: GPL-3.0-or-later
// Input: the eye model (viewing distance, luminance, Naesaenen's constants) and the pixel size.
// Output: the blur kernel on the pixel grid, normalised.
//
// Naesaenen (1984) models the contrast sensitivity of the eye as H(f) = exp(-f / f0) with
// f0 = c ln L + d cycles per degree (c = 0.525, d = 3.91; L = 11 cd/m^2 for a print under room
// light). At a distance D one degree spans m = 2 D tan(0.5 deg) mm, so in cycles per mm
// H(rho) = exp(-2 pi a rho) with 2 pi a = m / f0. The 2-D inverse Fourier transform of that
// radially symmetric exponential is the point spread a / (2 pi (a^2 + r^2)^(3/2)), whose weight
// outside radius R is a / sqrt(a^2 + R^2): it is cut where that is 1 % (R = a sqrt(99.99^2 - 1),
// about 100 a: 16 mm at 300 mm). At 300 mm, a = 0.16 mm: the 0.2 mm black-white period of
// 0.1 mm layers is far beyond what the eye resolves (H at 26 cycles/degree is 0.7 %).
#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "render/render.h"

namespace hatch3d::render {

BlurKernel eye_kernel(const EyeModel& eye, double px_per_mm, int max_radius_px) {
  constexpr double kPi = 3.14159265358979323846;
  if (!(eye.viewing_distance_mm > 0) || !(eye.viewing_distance_mm <= 10000)) {
    throw InputError("--viewing-distance", "must be a positive number of mm (at most 10 m)");
  }
  if (!(px_per_mm > 0) || !std::isfinite(px_per_mm)) throw InputError("--px-per-mm", "must be a positive number");
  const double f0 = eye.c * std::log(eye.luminance_cd_m2) + eye.d;
  if (!(f0 > 0) || !std::isfinite(f0)) throw InputError("--viewing-distance", "the eye model's c ln L + d must be positive");
  const double mm_per_degree = 2 * eye.viewing_distance_mm * std::tan(0.5 * kPi / 180);
  BlurKernel k;
  k.a_mm = mm_per_degree / f0 / (2 * kPi);
  const double a = k.a_mm * px_per_mm;  // in pixels
  const double reach = a * std::sqrt(1 / (0.01 * 0.01) - 1);
  k.radius_px = static_cast<int>(std::clamp(std::ceil(reach), 1.0, static_cast<double>(std::max(1, max_radius_px))));
  const int r = k.radius_px, side = 2 * r + 1;
  k.weights.assign(static_cast<std::size_t>(side) * static_cast<std::size_t>(side), 0.0);
  const auto psf = [a](double x, double y) {
    const double q = a * a + x * x + y * y;
    return a / (2 * kPi * q * std::sqrt(q));
  };
  // Near the centre the kernel changes within a pixel: integrate there (8 x 8 points), sample
  // at the pixel centre farther out.
  const double near = 4 * a + 2;
  double sum = 0;
  for (int y = -r; y <= r; ++y) {
    for (int x = -r; x <= r; ++x) {
      double w;
      if (std::hypot(x, y) <= near) {
        w = 0;
        for (int sy = 0; sy < 8; ++sy)
          for (int sx = 0; sx < 8; ++sx) w += psf(x - 0.5 + (sx + 0.5) / 8, y - 0.5 + (sy + 0.5) / 8);
        w /= 64;
      } else {
        w = psf(x, y);
      }
      k.weights[static_cast<std::size_t>(y + r) * static_cast<std::size_t>(side) + static_cast<std::size_t>(x + r)] = w;
      sum += w;
    }
  }
  for (double& w : k.weights) w /= sum;
  return k;
}

}  // namespace hatch3d::render
