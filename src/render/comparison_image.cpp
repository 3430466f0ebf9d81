// SPDX-License-Identifier: GPL-3.0-or-later
// Input: the target and print renders and their comparison. Output: one picture, target |
// print | tone error (L*) side by side.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "render/render.h"

namespace hatch3d::render {

Image comparison_image(const Render& target, const Render& print, const Comparison& c, const Rgb& background) {
  if (target.width != print.width || target.height != print.height || c.width != target.width || c.height != target.height) {
    throw std::invalid_argument("comparison_image: sizes differ");
  }
  const int w = target.width, h = target.height;
  const int gap = std::max(4, w / 50);
  Image image{3 * w + 2 * gap, h, 3, {}};
  const auto byte = [](double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  const std::uint8_t bg[3] = {byte(background.r), byte(background.g), byte(background.b)};
  image.pixels.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(h) * 3);
  for (std::size_t i = 0; i < image.pixels.size(); i += 3) std::copy(bg, bg + 3, image.pixels.begin() + static_cast<long>(i));
  const auto put = [&](int panel, int x, int y, const std::uint8_t* rgb) {
    const std::size_t at = (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                            static_cast<std::size_t>(panel * (w + gap) + x)) * 3;
    std::copy(rgb, rgb + 3, image.pixels.begin() + static_cast<long>(at));
  };
  // Diverging map in sRGB of the L*/100 difference: white where the print looks as the texture
  // asks, towards red where it is lighter and blue where darker, full at 0.25 (25 L*, about the
  // step from a mid grey to a light one).
  const double lighter[3] = {0.80, 0.12, 0.10}, darker[3] = {0.10, 0.30, 0.85};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      put(0, x, y, &target.rgb[3 * i]);
      put(1, x, y, &print.rgb[3 * i]);
      std::uint8_t e[3];
      if (c.compared[i]) {
        const double d = double(c.print_seen[i]) - double(c.target_seen[i]);
        const double t = std::min(1.0, std::abs(d) / 0.25);
        const double* to = d > 0 ? lighter : darker;
        for (int a = 0; a < 3; ++a) e[a] = byte(1 + (to[a] - 1) * t);
      } else if (target.covered(i) || print.covered(i)) {
        e[0] = e[1] = e[2] = 128;
      } else {
        std::copy(bg, bg + 3, e);
      }
      put(2, x, y, e);
    }
  }
  return image;
}

}  // namespace hatch3d::render
