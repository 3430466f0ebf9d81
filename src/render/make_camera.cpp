// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a view, a resolution and the world box the picture must show. Output: the camera (its
// axes and pixel grid) of the convention in render.h.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "core/error.h"
#include "render/render.h"

namespace hatch3d::render {

Camera make_camera(const View& view, double px_per_mm, const Box& frame) {
  if (!(px_per_mm > 0) || !std::isfinite(px_per_mm)) {
    throw InputError("--px-per-mm", "must be a positive number of pixels per mm (300 dpi is 11.81)");
  }
  if (!std::isfinite(view.azimuth_deg) || !(view.elevation_deg >= -90 && view.elevation_deg <= 90)) {
    throw InputError("--view", "the azimuth must be finite and the elevation within [-90, 90] degrees");
  }
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(frame.min[a]) || !std::isfinite(frame.max[a]) || frame.min[a] > frame.max[a]) {
      throw InputError("--frame", "the box to show is empty or not finite");
    }
  }
  constexpr double kDeg = 3.14159265358979323846 / 180;
  const double az = view.azimuth_deg * kDeg, el = view.elevation_deg * kDeg;
  Camera c;
  c.view = view;
  c.px_per_mm = px_per_mm;
  c.toward_eye = {std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el), std::sin(el)};
  c.right = {std::cos(az), std::sin(az), 0};
  const Vec3& e = c.toward_eye;
  const Vec3& r = c.right;
  c.up = {e[1] * r[2] - e[2] * r[1], e[2] * r[0] - e[0] * r[2], e[0] * r[1] - e[1] * r[0]};
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (int k = 0; k < 8; ++k) {
    const Vec3 p{k & 1 ? frame.max[0] : frame.min[0], k & 2 ? frame.max[1] : frame.min[1], k & 4 ? frame.max[2] : frame.min[2]};
    const double s[2] = {p[0] * r[0] + p[1] * r[1] + p[2] * r[2], p[0] * c.up[0] + p[1] * c.up[1] + p[2] * c.up[2]};
    for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], s[a]), hi[a] = std::max(hi[a], s[a]);
  }
  const double w = std::ceil((hi[0] - lo[0]) * px_per_mm - 1e-9), h = std::ceil((hi[1] - lo[1]) * px_per_mm - 1e-9);
  const double pixels = std::max(w, 1.0) * std::max(h, 1.0);
  if (!(pixels <= kMaxMegapixels * 1e6)) {
    char text[160];
    std::snprintf(text, sizeof text, "a picture of %.0f x %.0f pixels (%.0f megapixels) is more than the %.0f allowed",
                  w, h, pixels / 1e6, kMaxMegapixels);
    throw InputError("--px-per-mm", text);
  }
  c.width = static_cast<int>(std::max(w, 1.0));
  c.height = static_cast<int>(std::max(h, 1.0));
  // The picture is centred on the box: the rounding up is shared by both sides.
  c.left = (lo[0] + hi[0]) / 2 - c.width / px_per_mm / 2;
  c.top = (lo[1] + hi[1]) / 2 + c.height / px_per_mm / 2;
  return c;
}

}  // namespace hatch3d::render
