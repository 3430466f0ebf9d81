// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a textured mesh with its tones, the tone map and a camera. Output: the target render:
// each sample's tone read by texture::tone_at at the point the sample sees (triangle and
// barycentric weights, as the hatching reads the texture along outlines), shown as the grey the
// tone map asks the print for (its luminance is the albedo), face normals, shaded.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <vector>

#include "internal/raster.h"
#include "render/render.h"

namespace hatch3d::render {

Render render_mesh(const mesh::TexturedMesh& mesh, const texture::MeshTones& tones, const tone::ToneMap& tone_map,
                   const Camera& camera, const Shading& shading) {
  using detail::ScreenPoint;
  const detail::SampleGrid grid(camera, shading.supersampling);
  Render out = detail::blank_render(camera);
  std::vector<ScreenPoint> screen(mesh.positions.size());
  for (std::size_t v = 0; v < screen.size(); ++v) screen[v] = grid.project(mesh.positions[v]);
  std::vector<Vec3> face_normal(mesh.triangles.size(), Vec3{0, 0, 0});
  const int band_count = (camera.height + detail::kBandRows - 1) / detail::kBandRows;
  std::vector<std::vector<std::uint32_t>> bands(static_cast<std::size_t>(band_count));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3 g = detail::cross(detail::sub(mesh.positions[tri[1]], mesh.positions[tri[0]]),
                                 detail::sub(mesh.positions[tri[2]], mesh.positions[tri[0]]));
    const double len = std::sqrt(detail::dot(g, g));
    if (!(len > 0) || !std::isfinite(len)) continue;
    face_normal[t] = {g[0] / len, g[1] / len, g[2] / len};
    const ScreenPoint& a = screen[tri[0]];
    const ScreenPoint& b = screen[tri[1]];
    const ScreenPoint& c = screen[tri[2]];
    if (std::max({a.x, b.x, c.x}) < -0.5 || std::min({a.x, b.x, c.x}) >= camera.width - 0.5) continue;
    detail::bin(bands, static_cast<std::uint32_t>(t), std::min({a.y, b.y, c.y}), std::max({a.y, b.y, c.y}), camera.height);
  }

  const Vec3 light = detail::light_direction(camera);
  const double ambient = std::clamp(shading.ambient, 0.0, 1.0);
  const double background[3] = {detail::srgb_to_linear(shading.background.r), detail::srgb_to_linear(shading.background.g),
                                detail::srgb_to_linear(shading.background.b)};
  constexpr std::uint32_t kNothing = 0xFFFFFFFFu;
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  int reported = 0;
  tbb::parallel_for(0, band_count, [&](int b) {
    detail::Band band;
    const int row0 = b * detail::kBandRows, row1 = std::min(camera.height, row0 + detail::kBandRows);
    detail::reset(band, grid, row0, row1);
    std::vector<std::uint32_t> seen(band.depth.size(), kNothing);
    std::vector<std::array<float, 2>> weights(band.depth.size());
    // Both sides of every triangle: an open mesh shows its inside where one looks into it.
    for (const std::uint32_t t : bands[static_cast<std::size_t>(b)]) {
      const auto& tri = mesh.triangles[t];
      detail::raster_triangle(screen[tri[0]], screen[tri[1]], screen[tri[2]], grid, band,
                              [&](std::size_t at, double, double b1, double b2) {
                                seen[at] = t;
                                weights[at] = {static_cast<float>(b1), static_cast<float>(b2)};
                              });
    }
    const int spp = band.spp;
    for (int j = row0; j < row1; ++j) {
      for (int i = 0; i < camera.width; ++i) {
        const std::size_t base = band.index(i, j, 0);
        int covered = 0;
        double y_sum = 0, share_sum = 0, rgb[3] = {0, 0, 0}, nsum[3] = {0, 0, 0};
        float nearest = -std::numeric_limits<float>::infinity();
        for (int k = 0; k < spp; ++k) {
          const std::size_t at = base + static_cast<std::size_t>(k);
          const std::uint32_t t = seen[at];
          if (t == kNothing) {
            for (int a = 0; a < 3; ++a) rgb[a] += background[a];
            continue;
          }
          const double b1 = weights[at][0], b2 = weights[at][1];
          const double tone = texture::tone_at(tones, mesh, t, {1 - b1 - b2, b1, b2});
          Vec3 n = face_normal[t];
          if (detail::dot(n, camera.toward_eye) < 0) n = {-n[0], -n[1], -n[2]};  // the side seen
          const double shade = ambient + (1 - ambient) * std::max(0.0, detail::dot(n, light));
          // A grey of linear value Y has luminance Y.
          const double grey = tone_map.target_luminance(tone);
          for (int a = 0; a < 3; ++a) rgb[a] += grey * shade, nsum[a] += n[static_cast<std::size_t>(a)];
          y_sum += grey;
          share_sum += tone_map.white_share(tone);
          ++covered;
          nearest = std::max(nearest, band.depth[at]);
        }
        detail::store_pixel(out, i, j, spp, covered, y_sum, share_sum, nsum, nearest, rgb);
      }
    }
    const int finished = ++done;
    if (shading.progress) {
      // Bands finish in any order: tell only news, so that the bar never goes back.
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (finished > reported) {
        reported = finished;
        shading.progress("rendering the target", static_cast<double>(finished) / band_count);
      }
    }
  });
  return out;
}

}  // namespace hatch3d::render
