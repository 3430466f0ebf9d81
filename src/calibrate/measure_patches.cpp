// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a layout with places, a camera and what it saw of the print. Output: each visible
// patch's mean lightness.
#include <cmath>

#include "calibrate/calibrate.h"

namespace hatch3d::calibrate {

std::vector<Measurement> measure_patches(const Layout& layout, const render::Camera& camera, const render::Render& print,
                                         const std::vector<float>& lightness, double radius_mm) {
  std::vector<Measurement> out;
  const auto dot = [](const std::array<double, 3>& a, const render::Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  const double r_px = radius_mm * camera.px_per_mm;
  for (const Patch& p : layout.patches) {
    if (!p.placed) continue;
    // A patch's tone depends on where it is seen from (the bands of a slope, the sides of a wall):
    // it is measured square on, within 14 degrees (the calibration print's surfaces lie 15 apart).
    if (dot(p.normal, camera.toward_eye) < 0.97) continue;
    // Picture coordinates of the centre (column, row from the top), and its depth toward the eye.
    const double u = (dot(p.centre, camera.right) - camera.left) * camera.px_per_mm;
    const double v = (camera.top - dot(p.centre, camera.up)) * camera.px_per_mm;
    const int ci = static_cast<int>(std::floor(u)), cj = static_cast<int>(std::floor(v));
    if (ci < 0 || cj < 0 || ci >= camera.width || cj >= camera.height) continue;
    const std::size_t centre = static_cast<std::size_t>(cj) * static_cast<std::size_t>(camera.width) + static_cast<std::size_t>(ci);
    if (!print.covered(centre) || std::abs(print.depth[centre] - dot(p.centre, camera.toward_eye)) > 0.5) continue;
    double sum = 0;
    std::size_t n = 0;
    bool whole = true;
    const int reach = static_cast<int>(std::ceil(r_px));
    for (int j = cj - reach; j <= cj + reach && whole; ++j) {
      for (int i = ci - reach; i <= ci + reach; ++i) {
        if (std::hypot(i + 0.5 - u, j + 0.5 - v) > r_px) continue;
        if (i < 0 || j < 0 || i >= camera.width || j >= camera.height) {
          whole = false;
          break;
        }
        const std::size_t at = static_cast<std::size_t>(j) * static_cast<std::size_t>(camera.width) + static_cast<std::size_t>(i);
        if (!print.covered(at)) {
          whole = false;
          break;
        }
        sum += lightness[at];
        ++n;
      }
    }
    if (whole && n > 0) out.push_back({p.id, sum / static_cast<double>(n)});
  }
  return out;
}

}  // namespace hatch3d::calibrate
