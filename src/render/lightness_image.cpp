// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a render. Output: the lightness of its unshaded albedo, L*/100 of the luminance, as 8-bit
// grey with coverage as alpha, for tools that want the buffer itself (the grey is L*/100 times
// 255, not a colour).
#include <algorithm>
#include <cmath>

#include "core/colour.h"
#include "render/render.h"

namespace hatch3d::render {

Image lightness_image(const Render& render) {
  Image image{render.width, render.height, 2, {}};
  image.pixels.resize(2 * render.luminance.size());
  for (std::size_t i = 0; i < render.luminance.size(); ++i) {
    const double l = colour::lightness_of_luminance(render.luminance[i]);
    image.pixels[2 * i] = static_cast<std::uint8_t>(std::lround(std::clamp(l, 0.0, 1.0) * 255));
    image.pixels[2 * i + 1] = static_cast<std::uint8_t>(std::lround(std::clamp(render.coverage[i], 0.0f, 1.0f) * 255));
  }
  return image;
}

}  // namespace hatch3d::render
