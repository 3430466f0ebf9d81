// SPDX-License-Identifier: GPL-3.0-or-later
// Input: the target and print renders and their comparison. Output: one picture, target |
// print | tone error (L*) side by side, labelled, with a scale of the error's colours.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "render/render.h"

namespace hatch3d::render {
namespace {

using Rgb8 = std::array<std::uint8_t, 3>;

std::uint8_t byte(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); }

// The full-scale difference of the error map: 25 L* (about the step from a mid grey to a light
// one).
constexpr double kFullScale = 0.25;

// Diverging map in sRGB of the L*/100 difference d (print minus target): white where the print
// looks as the texture asks, towards red where it is lighter and blue where darker, full at
// kFullScale.
Rgb8 error_colour(double d) {
  static constexpr double lighter[3] = {0.80, 0.12, 0.10}, darker[3] = {0.10, 0.30, 0.85};
  const double t = std::min(1.0, std::abs(d) / kFullScale);
  const double* to = d > 0 ? lighter : darker;
  return {byte(1 + (to[0] - 1) * t), byte(1 + (to[1] - 1) * t), byte(1 + (to[2] - 1) * t)};
}

// The largest scale up to `scale` at which `text` fits in `room` pixels (at least 1).
int fitting_scale(const std::string& text, int room, int scale) {
  while (scale > 1 && text_width(text, scale) > room) --scale;
  return scale;
}

}  // namespace

ComparisonLayout comparison_layout(int width, int height) {
  ComparisonLayout l;
  const int gap = std::max(4, width / 50);
  l.text_scale = std::clamp(width / 120, 2, 6);
  const int s = l.text_scale;
  const int top = 9 * s;          // a label, 2 font pixels above and below
  const int bottom = 14 * s;      // the scale bar (3), its numbers (5) and the gaps between
  l.width = 3 * width + 2 * gap;
  l.height = top + height + bottom;
  for (int p = 0; p < 3; ++p) l.panel[static_cast<std::size_t>(p)] = {p * (width + gap), top};
  l.scale_bar_top = top + height + 2 * s;
  return l;
}

Image comparison_image(const Render& target, const Render& print, const Comparison& c, const Rgb& background,
                       const std::string& caption) {
  if (target.width != print.width || target.height != print.height || c.width != target.width || c.height != target.height) {
    throw std::invalid_argument("comparison_image: sizes differ");
  }
  const int w = target.width, h = target.height;
  const ComparisonLayout layout = comparison_layout(w, h);
  Image image{layout.width, layout.height, 3, {}};
  const Rgb8 bg{byte(background.r), byte(background.g), byte(background.b)};
  image.pixels.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3);
  fill_rect(image, 0, 0, image.width, image.height, bg);
  const auto put = [&](int panel, int x, int y, const std::uint8_t* rgb) {
    const auto& corner = layout.panel[static_cast<std::size_t>(panel)];
    const std::size_t at = (static_cast<std::size_t>(corner[1] + y) * static_cast<std::size_t>(image.width) +
                            static_cast<std::size_t>(corner[0] + x)) * 3;
    std::copy(rgb, rgb + 3, image.pixels.begin() + static_cast<long>(at));
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      put(0, x, y, &target.rgb[3 * i]);
      put(1, x, y, &print.rgb[3 * i]);
      Rgb8 e;
      if (c.compared[i]) e = error_colour(double(c.print_seen[i]) - double(c.target_seen[i]));
      else if (target.covered(i) || print.covered(i)) e = {128, 128, 128};
      else e = bg;
      put(2, x, y, e.data());
    }
  }

  // Ink that reads on the background: dark on a light one, light on a dark one.
  const double y_bg = colour::relative_luminance({background.r, background.g, background.b});
  const Rgb8 ink = y_bg > 0.18 ? Rgb8{25, 25, 25} : Rgb8{235, 235, 235};
  const int s = layout.text_scale;
  const std::string labels[3] = {"TARGET: TEXTURE TONE", "PRINT: FILAMENT LIGHT MIXED", "PRINT MINUS TARGET, L*"};
  for (int p = 0; p < 3; ++p) {
    const int scale = fitting_scale(labels[p], w, s);
    const auto& corner = layout.panel[static_cast<std::size_t>(p)];
    draw_text(image, corner[0] + (w - text_width(labels[p], scale)) / 2, (corner[1] - 5 * scale) / 2, labels[p], scale, ink);
  }
  // The error colours' scale: -25 .. +25 L* across 80 % of the panel, numbered at both ends and 0.
  const int x0 = layout.panel[2][0] + w / 10, x1 = layout.panel[2][0] + w - w / 10, bar = layout.scale_bar_top;
  for (int x = x0; x < x1; ++x) {
    const double d = kFullScale * (2.0 * (x - x0 + 0.5) / (x1 - x0) - 1);
    fill_rect(image, x, bar, x + 1, bar + 3 * s, error_colour(d));
  }
  const int numbers = bar + 4 * s;
  const int ns = fitting_scale("-25 DARKER", (x1 - x0) / 2 - 2 * s, s);
  draw_text(image, x0, numbers, "-25 DARKER", ns, ink);
  draw_text(image, (x0 + x1 - text_width("0", ns)) / 2, numbers, "0", ns, ink);
  draw_text(image, x1 - text_width("LIGHTER +25", ns), numbers, "LIGHTER +25", ns, ink);
  if (!caption.empty()) {
    const int room = layout.panel[1][0] + w;  // under the target and the print
    const int cs = fitting_scale(caption, room, s);
    draw_text(image, layout.panel[0][0] + (room - text_width(caption, cs)) / 2, bar + s, caption, cs, ink);
  }
  return image;
}

}  // namespace hatch3d::render
