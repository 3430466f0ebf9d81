// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a render. Output: its unshaded lightness as 8-bit grey with coverage as alpha, for
// tools that want the buffer itself (the grey is the lightness value times 255, not a colour).
#include <algorithm>
#include <cmath>

#include "render/render.h"

namespace hatch3d::render {

Image lightness_image(const Render& render) {
  Image image{render.width, render.height, 2, {}};
  image.pixels.resize(2 * render.lightness.size());
  for (std::size_t i = 0; i < render.lightness.size(); ++i) {
    image.pixels[2 * i] = static_cast<std::uint8_t>(std::lround(std::clamp(render.lightness[i], 0.0f, 1.0f) * 255));
    image.pixels[2 * i + 1] = static_cast<std::uint8_t>(std::lround(std::clamp(render.coverage[i], 0.0f, 1.0f) * 255));
  }
  return image;
}

}  // namespace hatch3d::render
