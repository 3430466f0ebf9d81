// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdint>
#include <vector>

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
bool has_pixels(const ToneImage& image) {
  if (image.width <= 0 || image.height <= 0) return false;
  const std::size_t n = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  if (!image.code8.empty()) return image.code8.size() >= n && !image.levels.empty();
  if (!image.code16.empty()) return image.code16.size() >= n && !image.levels.empty();
  return image.tone.size() >= n;
}

std::vector<float> pixel_tones(const ToneImage& image) {
  if (!has_pixels(image)) return image.tone;
  const std::size_t n = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  std::vector<float> out(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = pixel_tone(image, k);
  return out;
}

namespace {

// The same arithmetic on the same floats whichever way the pixels are held: `at(k)` is
// pixel k's tone.
template <class At>
double bilinear(std::int64_t w, std::int64_t h, double u, double v, At&& at) {
  if (!std::isfinite(u) || !std::isfinite(v)) return at(0);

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

  const std::int64_t row0 = j0 * w, row1 = j1 * w;
  const float a = at(row0 + i0), b = at(row0 + i1), c = at(row1 + i0), d = at(row1 + i1);
  const double top = a + fx * (static_cast<double>(b) - a);
  const double bottom = c + fx * (static_cast<double>(d) - c);
  return top + fy * (bottom - top);
}

}  // namespace

double sample_bilinear(const ToneImage& image, double u, double v) {
  const std::int64_t w = image.width;
  const std::int64_t h = image.height;
  if (!has_pixels(image)) return 0.5;
  const float* levels = image.levels.data();
  if (!image.code8.empty()) {
    const std::uint8_t* code = image.code8.data();
    return bilinear(w, h, u, v, [&](std::int64_t k) { return levels[code[k]]; });
  }
  if (!image.code16.empty()) {
    const std::uint16_t* code = image.code16.data();
    return bilinear(w, h, u, v, [&](std::int64_t k) { return levels[code[k]]; });
  }
  const float* tone = image.tone.data();
  return bilinear(w, h, u, v, [&](std::int64_t k) { return tone[k]; });
}

}  // namespace hatch3d::texture
