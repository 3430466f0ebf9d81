// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/colour.h"
#include "texture/texture.h"

namespace hatch3d::texture {
namespace {

double clamp01(double c) {
  if (!(c > 0.0)) return 0.0;  // also NaN
  return c < 1.0 ? c : 1.0;
}

}  // namespace

double tone_of_color(const mesh::Rgba& srgb, ToneSource source) {
  const colour::Srgb c{srgb[0], srgb[1], srgb[2]};
  switch (source) {
    case ToneSource::lightness: return colour::lightness_of_luminance(colour::relative_luminance(c));
    case ToneSource::luminance: return colour::relative_luminance(c);
    case ToneSource::red: return clamp01(srgb[0]);
    case ToneSource::green: return clamp01(srgb[1]);
    case ToneSource::blue: return clamp01(srgb[2]);
    case ToneSource::alpha: return clamp01(srgb[3]);
  }
  return 0.5;
}

}  // namespace hatch3d::texture
