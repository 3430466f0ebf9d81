// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a comparison and the print's render. Output: the print as the comparison sees it, alone,
// as a photo would show it (a synthetic photo for calibrate fit --photo).
#include <algorithm>
#include <cmath>

#include "core/colour.h"
#include "render/render.h"

namespace hatch3d::render {

Image seen_image(const Comparison& comparison, const Render& print, double background_lightness) {
  Image image{comparison.width, comparison.height, 1, {}};
  image.pixels.resize(comparison.print_seen.size());
  for (std::size_t i = 0; i < comparison.print_seen.size(); ++i) {
    const double l = print.covered(i) ? comparison.print_seen[i] : background_lightness;
    // The sRGB grey whose L* is the lightness seen: what a camera's sRGB file of it holds.
    const double grey = colour::linear_to_srgb(colour::luminance_of_lightness(std::clamp(l, 0.0, 1.0)));
    image.pixels[i] = static_cast<std::uint8_t>(std::lround(std::clamp(grey, 0.0, 1.0) * 255));
  }
  return image;
}

}  // namespace hatch3d::render
