// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a photo and what measure_photo found in it. Output: a picture a user can check that by.
#include <algorithm>
#include <cmath>

#include "calibrate/calibrate.h"
#include "core/colour.h"

namespace hatch3d::calibrate {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

// A line of `width` pixels from a to b (picture pixels), clipped to the picture.
void draw_line(render::Image& image, std::array<double, 2> a, std::array<double, 2> b, int width, const Rgb& rgb) {
  const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
  const int steps = std::max(1, static_cast<int>(std::ceil(length * 2)));
  for (int k = 0; k <= steps; ++k) {
    const double t = k / static_cast<double>(steps);
    const int x = static_cast<int>(std::floor(a[0] + t * (b[0] - a[0]))) - width / 2;
    const int y = static_cast<int>(std::floor(a[1] + t * (b[1] - a[1]))) - width / 2;
    render::fill_rect(image, x, y, x + width, y + width, rgb);
  }
}

template <typename Corners>
void draw_outline(render::Image& image, const Corners& corners, double scale, int width, const Rgb& rgb) {
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const auto& p = corners[c];
    const auto& q = corners[(c + 1) % corners.size()];
    draw_line(image, {p[0] * scale, p[1] * scale}, {q[0] * scale, q[1] * scale}, width, rgb);
  }
}

}  // namespace

render::Image measured_photo_picture(const texture::Photo& photo, const PhotoMeasurement& measured) {
  // Whole pixels of the photo per picture pixel, so that a phone's photo stays a small file.
  const int step = std::max(1, (photo.width + 1599) / 1600);
  const double scale = 1.0 / step;
  render::Image image;
  image.width = std::max(1, photo.width / step);
  image.height = std::max(1, photo.height / step);
  image.channels = 3;
  image.pixels.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3);
  for (int j = 0; j < image.height; ++j) {
    for (int i = 0; i < image.width; ++i) {
      const std::size_t from = static_cast<std::size_t>(j * step) * static_cast<std::size_t>(photo.width) + static_cast<std::size_t>(i * step);
      // The lightness as the grey that shows it.
      const double grey = colour::linear_to_srgb(colour::luminance_of_lightness(photo.lightness[from]));
      const auto v = static_cast<std::uint8_t>(std::lround(255 * std::clamp(grey, 0.0, 1.0)));
      const std::size_t to = (static_cast<std::size_t>(j) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(i)) * 3;
      image.pixels[to] = image.pixels[to + 1] = image.pixels[to + 2] = v;
    }
  }
  const int line = std::max(1, image.width / 400);
  const int text_scale = std::max(1, image.width / 300);
  for (const DetectedMarker& m : measured.markers) draw_outline(image, m.corners, scale, line, {0, 200, 0});
  for (const PhotoPatch& p : measured.patches) draw_outline(image, p.region, scale, line, {255, 140, 0});
  // Each measured face's name over its first patch, each marker's id at its top left corner.
  for (const DetectedMarker& m : measured.markers)
    render::draw_text(image, static_cast<int>(m.corners[0][0] * scale), static_cast<int>(m.corners[0][1] * scale) - 6 * text_scale,
                      std::to_string(m.id), text_scale, {0, 160, 0});
  for (const PhotoFace& f : measured.faces) {
    if (!f.measured) continue;
    for (const PhotoPatch& p : measured.patches) {
      if (p.face != f.face) continue;
      render::draw_text(image, static_cast<int>(p.region[0][0] * scale), static_cast<int>(p.region[0][1] * scale) - 6 * text_scale,
                        f.face, text_scale, {255, 140, 0});
      break;
    }
  }
  return image;
}

}  // namespace hatch3d::calibrate
