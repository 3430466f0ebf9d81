// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdint>

#include "texture/texture.h"

namespace hatch3d::texture {
namespace {

// Non-negative remainder, so that pixel -1 is pixel W - 1 (repeat wrapping).
std::int64_t floor_mod(std::int64_t a, std::int64_t n) {
  const std::int64_t r = a % n;
  return r < 0 ? r + n : r;
}

}  // namespace

// Pixel centres sit at ((i + 0.5) / W, 1 - (j + 0.5) / H), row 0 at the top (v = 1), as OIIO's
// own convention. u and v are first reduced to their fractional part, so that huge coordinates
// neither lose the sub-pixel position nor overflow the integer pixel index; the neighbours are
// wrapped again because the fractional part rounds up to 1 for tiny negative values.
// Non-finite u or v (a degenerate UV interpolation) return pixel (0, 0) instead of failing;
// an empty image returns 0.5.
double sample_bilinear(const ToneImage& image, double u, double v) {
  const std::int64_t w = image.width;
  const std::int64_t h = image.height;
  if (w <= 0 || h <= 0 || image.tone.size() < static_cast<std::size_t>(w * h)) return 0.5;
  if (!std::isfinite(u) || !std::isfinite(v)) return image.tone[0];

  const double x = (u - std::floor(u)) * static_cast<double>(w) - 0.5;
  const double y = (1.0 - (v - std::floor(v))) * static_cast<double>(h) - 0.5;
  const double xf = std::floor(x);
  const double yf = std::floor(y);
  const double fx = x - xf;
  const double fy = y - yf;
  const std::int64_t i0 = floor_mod(static_cast<std::int64_t>(xf), w);
  const std::int64_t j0 = floor_mod(static_cast<std::int64_t>(yf), h);
  const std::int64_t i1 = i0 + 1 == w ? 0 : i0 + 1;
  const std::int64_t j1 = j0 + 1 == h ? 0 : j0 + 1;

  const float* row0 = image.tone.data() + j0 * w;
  const float* row1 = image.tone.data() + j1 * w;
  const double top = row0[i0] + fx * (static_cast<double>(row0[i1]) - row0[i0]);
  const double bottom = row1[i0] + fx * (static_cast<double>(row1[i1]) - row1[i0]);
  return top + fy * (bottom - top);
}

}  // namespace hatch3d::texture
