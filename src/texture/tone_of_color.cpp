// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>

#include "texture/texture.h"

namespace hatch3d::texture {
namespace {

// NaN and out-of-range components (HDR images, odd material values) are clamped to [0, 1]
// first, so the sRGB decode never sees a negative base and the result is always finite.
double clamp01(double c) {
  if (!(c > 0.0)) return 0.0;  // also NaN
  return c < 1.0 ? c : 1.0;
}

// IEC 61966-2-1 sRGB decoding.
double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// Rec. 709 / sRGB primaries, D65 white: relative luminance Y of the linearised colour.
double relative_luminance(const mesh::Rgba& srgb) {
  return 0.2126 * srgb_to_linear(clamp01(srgb[0])) + 0.7152 * srgb_to_linear(clamp01(srgb[1])) +
         0.0722 * srgb_to_linear(clamp01(srgb[2]));
}

// CIE 1976 L* / 100 with Yn = 1; the linear segment below (6/29)^3 avoids the infinite slope
// of the cube root at black.
double cie_lightness(double y) {
  constexpr double delta = 6.0 / 29.0;
  const double f = y > delta * delta * delta ? std::cbrt(y) : y / (3.0 * delta * delta) + 4.0 / 29.0;
  return (116.0 * f - 16.0) / 100.0;
}

}  // namespace

double tone_of_color(const mesh::Rgba& srgb, ToneSource source) {
  switch (source) {
    case ToneSource::lightness: return clamp01(cie_lightness(relative_luminance(srgb)));
    case ToneSource::luminance: return clamp01(relative_luminance(srgb));
    case ToneSource::red: return clamp01(srgb[0]);
    case ToneSource::green: return clamp01(srgb[1]);
    case ToneSource::blue: return clamp01(srgb[2]);
    case ToneSource::alpha: return clamp01(srgb[3]);
  }
  return 0.5;
}

}  // namespace hatch3d::texture
