// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a tone in [0, 1] and what tones mean (texture::ToneSource). Output: the sRGB-encoded
// grey of that tone as the texture stage reads it (unmapped), e.g. to write a texture that shows
// a known tone.
#include <algorithm>
#include <cmath>

#include "core/colour.h"
#include "render/render.h"
#include "tone/tone.h"

namespace hatch3d::render {

double grey_of_tone(double tone, texture::ToneSource source) {
  // One channel as stored is that grey value itself; the others through the tone's lightness.
  if (source != texture::ToneSource::lightness && source != texture::ToneSource::luminance) {
    return std::isfinite(tone) ? std::clamp(tone, 0.0, 1.0) : 0.0;
  }
  return colour::linear_to_srgb(colour::luminance_of_lightness(tone::lightness_of_tone(tone, source)));
}

}  // namespace hatch3d::render
