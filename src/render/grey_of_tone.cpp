// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a tone in [0, 1] and what tones mean (texture::ToneSource). Output: the sRGB-encoded
// grey of that tone, so that the target picture shows each tone as the texture stage reads it.
#include <algorithm>
#include <cmath>

#include "render/render.h"

namespace hatch3d::render {

double grey_of_tone(double tone, texture::ToneSource source) {
  const double t = std::clamp(std::isfinite(tone) ? tone : 0.0, 0.0, 1.0);
  const auto encode = [](double y) { return y <= 0.0031308 ? 12.92 * y : 1.055 * std::pow(y, 1 / 2.4) - 0.055; };
  switch (source) {
    case texture::ToneSource::lightness: {
      // CIE L* back to Y (the inverse of texture's cie_lightness, linear segment included).
      constexpr double delta = 6.0 / 29.0;
      const double f = (100 * t + 16) / 116;
      const double y = f > delta ? f * f * f : 3 * delta * delta * (f - 4.0 / 29.0);
      return encode(std::clamp(y, 0.0, 1.0));
    }
    case texture::ToneSource::luminance: return encode(t);
    default: return t;  // one channel as stored: shown as that grey value
  }
}

}  // namespace hatch3d::render
