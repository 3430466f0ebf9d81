// SPDX-License-Identifier: GPL-3.0-or-later
// Input: the beads of a print, the filaments' style and a picture size. Output: an RGBA picture
// of exactly that size, the part seen from the iso view in its filaments' colours, centred and as
// large as fits, on a transparent background (what G-code hosts and viewers show as the file's
// thumbnail). An empty print gives a transparent picture. thumbnail_images: several sizes, each
// smaller one of a larger one's shape averaged down from that one's picture (one render for
// "300x300,32x32"; the small picture is then the large one's light, averaged).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/colour.h"
#include "render/render.h"

namespace hatch3d::render {

bool seen_in_thumbnail(toolpath::Feature feature) {
  using toolpath::Feature;
  return feature == Feature::wall_outer || feature == Feature::skin || feature == Feature::top_skin;
}

Image thumbnail_image(const std::vector<Bead>& beads, const BeadStyle& style, int width, int height) {
  Image image{width, height, 4, std::vector<std::uint8_t>(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0)};
  BeadStyle part_only = style;
  part_only.show_support = false;
  const Box box = bead_box(beads, false);
  if (width <= 0 || height <= 0 || !(box.min[0] <= box.max[0])) return image;
  const View iso{45, 35.26};
  // The camera's axes from make_camera; the frame from the beads themselves (their ends grown by
  // a bead's size), which fits the part closer than its box's corners would.
  Camera camera = make_camera(iso, 1.0, box);
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (const Bead& b : beads) {
    if (b.role != BeadRole::part) continue;
    const double grow = std::max(0.5 * b.width, b.height);
    for (const Vec3& p : {b.from, b.to}) {
      const double s[2] = {p[0] * camera.right[0] + p[1] * camera.right[1] + p[2] * camera.right[2],
                           p[0] * camera.up[0] + p[1] * camera.up[1] + p[2] * camera.up[2]};
      for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], s[a] - grow), hi[a] = std::max(hi[a], s[a] + grow);
    }
  }
  if (!(hi[0] > lo[0]) || !(hi[1] > lo[1])) return image;
  const double px_per_mm = std::min((width - 2.0) / (hi[0] - lo[0]), (height - 2.0) / (hi[1] - lo[1]));
  camera.px_per_mm = px_per_mm;
  camera.width = width;
  camera.height = height;
  camera.left = 0.5 * (lo[0] + hi[0]) - width / px_per_mm / 2;
  camera.top = 0.5 * (lo[1] + hi[1]) + height / px_per_mm / 2;
  Shading shading;
  shading.background = {0.5, 0.5, 0.5};
  const double background = colour::srgb_to_linear(0.5);
  shading.supersampling = 4;  // 16 samples a pixel: layers finer than a pixel mix as they do to the eye
  const Render r = render_beads(beads, camera, part_only, shading);
  for (std::size_t i = 0; i < static_cast<std::size_t>(width) * static_cast<std::size_t>(height); ++i) {
    const double a = std::clamp(static_cast<double>(r.coverage[i]), 0.0, 1.0);
    if (a <= 0) continue;
    // The renderer mixed edge pixels with the background in linear light: take it out again, so
    // the edge blends with whatever the host draws behind the picture.
    for (int c = 0; c < 3; ++c) {
      const double mixed = colour::srgb_to_linear(r.rgb[3 * i + static_cast<std::size_t>(c)] / 255.0);
      const double own = colour::clamp_unit((mixed - (1 - a) * background) / a);
      image.pixels[4 * i + static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(colour::linear_to_srgb(own) * 255));
    }
    image.pixels[4 * i + 3] = static_cast<std::uint8_t>(std::lround(a * 255));
  }
  return image;
}

namespace {

// Area-averaged resampling of an RGBA picture to a smaller one of the same shape: each output
// pixel the mean of the source area it covers, in linear light weighted by coverage (alpha).
Image averaged_down(const Image& from, int width, int height) {
  Image out{width, height, 4, std::vector<std::uint8_t>(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0)};
  const double sx = static_cast<double>(from.width) / width, sy = static_cast<double>(from.height) / height;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double sum[4] = {0, 0, 0, 0}, area = 0;
      const double x0 = x * sx, x1 = (x + 1) * sx, y0 = y * sy, y1 = (y + 1) * sy;
      for (int j = static_cast<int>(std::floor(y0)); j < std::min(from.height, static_cast<int>(std::ceil(y1))); ++j) {
        const double wy = std::min<double>(j + 1, y1) - std::max<double>(j, y0);
        for (int i = static_cast<int>(std::floor(x0)); i < std::min(from.width, static_cast<int>(std::ceil(x1))); ++i) {
          const double w = wy * (std::min<double>(i + 1, x1) - std::max<double>(i, x0));
          const std::size_t k = 4 * (static_cast<std::size_t>(j) * static_cast<std::size_t>(from.width) + static_cast<std::size_t>(i));
          const double a = from.pixels[k + 3] / 255.0;
          for (int c = 0; c < 3; ++c) sum[c] += w * a * colour::srgb_to_linear(from.pixels[k + static_cast<std::size_t>(c)] / 255.0);
          sum[3] += w * a;
          area += w;
        }
      }
      if (!(area > 0) || !(sum[3] > 0)) continue;
      const std::size_t k = 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
      for (int c = 0; c < 3; ++c)
        out.pixels[k + static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(255 * colour::linear_to_srgb(colour::clamp_unit(sum[c] / sum[3]))));
      out.pixels[k + 3] = static_cast<std::uint8_t>(std::lround(255 * std::clamp(sum[3] / area, 0.0, 1.0)));
    }
  }
  return out;
}

}  // namespace

std::vector<Image> thumbnail_images(const std::vector<Bead>& beads, const BeadStyle& style,
                                    const std::vector<std::array<int, 2>>& sizes) {
  std::vector<Image> images(sizes.size());
  std::vector<std::size_t> order(sizes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  // Largest first, so that a smaller picture finds a larger one of its shape already drawn.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return static_cast<long>(sizes[a][0]) * sizes[a][1] > static_cast<long>(sizes[b][0]) * sizes[b][1];
  });
  for (std::size_t n = 0; n < order.size(); ++n) {
    const std::size_t i = order[n];
    const auto [w, h] = sizes[i];
    const Image* source = nullptr;
    for (std::size_t m = 0; m < n && !source; ++m) {
      const auto [W, H] = sizes[order[m]];
      if (static_cast<long>(W) * h == static_cast<long>(H) * w && W >= w && H >= h) source = &images[order[m]];
    }
    images[i] = source ? averaged_down(*source, w, h) : thumbnail_image(beads, style, w, h);
  }
  return images;
}

}  // namespace hatch3d::render
