// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/colour.h"
#include "texture/texture.h"

namespace hatch3d::texture {

using colour::clamp_unit;

double tone_of_color(const mesh::Rgba& srgb, ToneSource source) {
  const colour::Srgb c{srgb[0], srgb[1], srgb[2]};
  switch (source) {
    case ToneSource::lightness: return colour::lightness_of_luminance(colour::relative_luminance(c));
    case ToneSource::luminance: return colour::relative_luminance(c);
    case ToneSource::red: return clamp_unit(srgb[0]);
    case ToneSource::green: return clamp_unit(srgb[1]);
    case ToneSource::blue: return clamp_unit(srgb[2]);
    case ToneSource::alpha: return clamp_unit(srgb[3]);
  }
  return 0.5;
}

}  // namespace hatch3d::texture
