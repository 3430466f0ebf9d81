// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/render: the z-buffer rasteriser both renderers share.
//
// The picture is cut into bands of rows; each band owns its sample buffers and draws, in input
// order, the primitives that reach it, so bands run in parallel and the result does not depend
// on the scheduling. Every pixel holds s x s samples, each jittered inside its cell of the
// pixel by a fixed hash (one sample: the pixel's centre): stripes about a pixel high (0.1 mm layers at 300 dpi) would alias into
// moire bands on a regular grid, and the jitter turns that into fine noise the eye model's blur
// removes. A sample is inside a triangle when all three edge functions are >= 0 at its point;
// the nearest surface (largest depth along toward_eye) wins, the first drawn on a tie.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "render/render.h"

namespace hatch3d::render::detail {

struct ScreenPoint {
  double x = 0, y = 0;  // pixels, integer at pixel centres: x right, y down (pixel (i, j) spans
                        // i - 1/2 .. i + 1/2, j - 1/2 .. j + 1/2)
  double depth = 0;     // mm along toward_eye (larger is nearer)
};

inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

class SampleGrid {
 public:
  SampleGrid(const Camera& camera, int supersampling) : c_(camera), s_(std::clamp(supersampling, 1, 8)) {
    // Jitter offsets per (pixel modulo kTile, sample): splitmix64 of the index, so fixed.
    const int n = s_ * s_;
    offsets_.resize(static_cast<std::size_t>(kTile) * kTile * n);
    for (std::size_t i = 0; i < offsets_.size(); ++i) {
      const int k = static_cast<int>(i % static_cast<std::size_t>(n));
      std::uint64_t z = (static_cast<std::uint64_t>(i) + 1) * 0x9E3779B97F4A7C15ull;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      z ^= z >> 31;
      const double u = static_cast<double>(z >> 40) / static_cast<double>(1ull << 24);
      const double v = static_cast<double>((z >> 16) & 0xFFFFFF) / static_cast<double>(1ull << 24);
      // One sample: the pixel's centre itself. Several: one in each cell of an s x s grid,
      // jittered within it.
      offsets_[i] = s_ == 1 ? std::array<double, 2>{0, 0}
                            : std::array<double, 2>{(k % s_ + u) / s_ - 0.5, (k / s_ + v) / s_ - 0.5};
    }
  }

  const Camera& camera() const { return c_; }
  int samples_per_pixel() const { return s_ * s_; }
  int supersampling() const { return s_; }

  ScreenPoint project(const Vec3& p) const {
    return {(dot(p, c_.right) - c_.left) * c_.px_per_mm - 0.5, (c_.top - dot(p, c_.up)) * c_.px_per_mm - 0.5,
            dot(p, c_.toward_eye)};
  }

  const std::array<double, 2>* offsets(int i, int j) const {
    return &offsets_[(static_cast<std::size_t>(j % kTile) * kTile + static_cast<std::size_t>(i % kTile)) *
                     static_cast<std::size_t>(s_ * s_)];
  }

 private:
  static constexpr int kTile = 64;
  Camera c_;
  int s_;
  std::vector<std::array<double, 2>> offsets_;
};

// The sample buffers of rows [row0, row1).
struct Band {
  int row0 = 0, row1 = 0;
  int width = 0;
  int spp = 1;  // samples per pixel
  std::vector<float> depth;
  std::vector<float> far;  // per pixel: the farthest of its samples' depths (for early rejects)
  std::size_t pixel(int i, int j) const {
    return static_cast<std::size_t>(j - row0) * static_cast<std::size_t>(width) + static_cast<std::size_t>(i);
  }
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(j - row0) * static_cast<std::size_t>(width) + static_cast<std::size_t>(i)) *
               static_cast<std::size_t>(spp) +
           static_cast<std::size_t>(k);
  }
};

inline void reset(Band& band, const SampleGrid& grid, int row0, int row1) {
  band.row0 = row0, band.row1 = row1;
  band.width = grid.camera().width;
  band.spp = grid.samples_per_pixel();
  band.depth.assign(static_cast<std::size_t>(row1 - row0) * static_cast<std::size_t>(band.width) * band.spp,
                    -std::numeric_limits<float>::infinity());
  band.far.assign(static_cast<std::size_t>(row1 - row0) * static_cast<std::size_t>(band.width),
                  -std::numeric_limits<float>::infinity());
}

// Draws triangle abc into the band; `sink(sample, b0, b1, b2)` is called for every sample it
// wins, with the barycentric weights of a, b, c there.
template <class Sink>
inline void raster_triangle(const ScreenPoint& a, const ScreenPoint& b, const ScreenPoint& c, const SampleGrid& grid,
                            Band& band, Sink&& sink) {
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (!(area != 0) || !std::isfinite(area)) return;
  const double x_lo = std::min({a.x, b.x, c.x}), x_hi = std::max({a.x, b.x, c.x});
  const double y_lo = std::min({a.y, b.y, c.y}), y_hi = std::max({a.y, b.y, c.y});
  const int i0 = std::max(0, static_cast<int>(std::floor(x_lo + 0.5)));
  const int i1 = std::min(band.width - 1, static_cast<int>(std::floor(x_hi + 0.5)));
  const int j0 = std::max(band.row0, static_cast<int>(std::floor(y_lo + 0.5)));
  const int j1 = std::min(band.row1 - 1, static_cast<int>(std::floor(y_hi + 0.5)));
  if (i0 > i1 || j0 > j1) return;
  // Edge functions E(P) = A x + B y + C, positive inside whatever the winding.
  const double sign = area > 0 ? 1.0 : -1.0;
  const double inv = 1.0 / std::abs(area);
  const auto edge = [&](const ScreenPoint& p, const ScreenPoint& q, double& A, double& B, double& C) {
    // (q - p) x (P - p)
    A = -(q.y - p.y) * sign;
    B = (q.x - p.x) * sign;
    C = ((q.y - p.y) * p.x - (q.x - p.x) * p.y) * sign;
  };
  double A0, B0, C0, A1, B1, C1, A2, B2, C2;
  edge(b, c, A0, B0, C0);  // weight of a
  edge(c, a, A1, B1, C1);  // weight of b
  edge(a, b, A2, B2, C2);  // weight of c
  const int spp = band.spp;
  const float nearest = static_cast<float>(std::max({a.depth, b.depth, c.depth}));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      // Every sample of the pixel already sees something at least as near.
      float& far = band.far[band.pixel(i, j)];
      if (nearest <= far) continue;
      const double e0 = A0 * i + B0 * j + C0, e1 = A1 * i + B1 * j + C1, e2 = A2 * i + B2 * j + C2;
      // The pixel's square wholly outside one edge: none of its samples can be inside.
      if (e0 + 0.5 * (std::abs(A0) + std::abs(B0)) < 0 || e1 + 0.5 * (std::abs(A1) + std::abs(B1)) < 0 ||
          e2 + 0.5 * (std::abs(A2) + std::abs(B2)) < 0)
        continue;
      const std::array<double, 2>* off = grid.offsets(i, j);
      const std::size_t base = band.index(i, j, 0);
      bool wrote = false;
      for (int k = 0; k < spp; ++k) {
        const double ox = off[k][0], oy = off[k][1];
        const double w0 = e0 + A0 * ox + B0 * oy;
        const double w1 = e1 + A1 * ox + B1 * oy;
        const double w2 = e2 + A2 * ox + B2 * oy;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double b0 = w0 * inv, b1 = w1 * inv, b2 = w2 * inv;
        const float d = static_cast<float>(b0 * a.depth + b1 * b.depth + b2 * c.depth);
        float& z = band.depth[base + static_cast<std::size_t>(k)];
        if (!(d > z)) continue;
        z = d;
        wrote = true;
        sink(base + static_cast<std::size_t>(k), b0, b1, b2);
      }
      if (wrote) far = *std::min_element(&band.depth[base], &band.depth[base] + spp);
    }
  }
}

// Whether every sample of the pixels [i0, i1] x [j0, j1] (clipped to the band) already sees a
// surface at least as near as `depth`: then nothing farther can show there.
inline bool hidden(const Band& band, double i0, double i1, double j0, double j1, float depth) {
  const int a0 = std::max(0, static_cast<int>(std::floor(i0 + 0.5)));
  const int a1 = std::min(band.width - 1, static_cast<int>(std::floor(i1 + 0.5)));
  const int b0 = std::max(band.row0, static_cast<int>(std::floor(j0 + 0.5)));
  const int b1 = std::min(band.row1 - 1, static_cast<int>(std::floor(j1 + 0.5)));
  for (int j = b0; j <= b1; ++j) {
    for (int i = a0; i <= a1; ++i)
      if (band.far[band.pixel(i, j)] < depth) return false;
  }
  return true;
}

// Rows per band: small enough for the sample buffers to stay in cache, big enough that few
// primitives reach two bands.
constexpr int kBandRows = 32;

// The bands each primitive reaches, from its rows [y_lo, y_hi] (pixels, unclipped): lists of
// primitive indices per band, in input order.
inline void bin(std::vector<std::vector<std::uint32_t>>& bands, std::uint32_t primitive, double y_lo, double y_hi,
                int height) {
  if (!(y_hi >= -0.5) || !(y_lo < height - 0.5)) return;
  const int b0 = std::max(0, static_cast<int>(std::floor(y_lo + 0.5)) / kBandRows);
  const int b1 = std::min(static_cast<int>(bands.size()) - 1,
                          static_cast<int>(std::floor(std::min(y_hi + 0.5, height - 1.0))) / kBandRows);
  for (int b = b0; b <= b1; ++b) bands[static_cast<std::size_t>(b)].push_back(primitive);
}

// The light: from the eye, 20 degrees above it in the picture.
inline Vec3 light_direction(const Camera& c) {
  const double ce = std::cos(20 * 3.14159265358979323846 / 180), se = std::sin(20 * 3.14159265358979323846 / 180);
  return {ce * c.toward_eye[0] + se * c.up[0], ce * c.toward_eye[1] + se * c.up[1], ce * c.toward_eye[2] + se * c.up[2]};
}

using colour::linear_to_srgb;
using colour::srgb_to_linear;
inline std::uint8_t to_byte(double srgb) { return static_cast<std::uint8_t>(std::lround(std::clamp(srgb, 0.0, 1.0) * 255)); }

// An empty render of the camera's size.
inline Render blank_render(const Camera& c) {
  Render r;
  r.width = c.width, r.height = c.height;
  const std::size_t n = static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height);
  r.coverage.assign(n, 0.0f);
  r.luminance.assign(n, 0.0f);
  r.white_share.assign(n, 0.0f);
  r.normal.assign(n, {0.0f, 0.0f, 0.0f});
  r.depth.assign(n, -std::numeric_limits<float>::infinity());
  r.rgb.assign(3 * n, 0);
  return r;
}

// What the samples of pixel (i, j) resolved to, summed: `covered` of `spp` samples met a surface,
// with these sums of albedo luminance, white share, unit normals and linear RGB (background
// samples included in rgb), and the nearest depth among them. Stores the pixel's coverage, mean
// luminance and share, mean normal, depth and sRGB bytes into `out` (one place, so beads and
// target resolve alike).
inline void store_pixel(Render& out, int i, int j, int spp, int covered, double luminance_sum, double share_sum,
                        const double nsum[3], float nearest, const double rgb[3]) {
  const std::size_t p = static_cast<std::size_t>(j) * static_cast<std::size_t>(out.width) + static_cast<std::size_t>(i);
  out.coverage[p] = static_cast<float>(covered) / static_cast<float>(spp);
  if (covered > 0) {
    out.luminance[p] = static_cast<float>(luminance_sum / covered);
    out.white_share[p] = static_cast<float>(share_sum / covered);
    const double len = std::sqrt(nsum[0] * nsum[0] + nsum[1] * nsum[1] + nsum[2] * nsum[2]);
    if (len > 0) out.normal[p] = {float(nsum[0] / len), float(nsum[1] / len), float(nsum[2] / len)};
    out.depth[p] = nearest;
  }
  for (int a = 0; a < 3; ++a) out.rgb[3 * p + static_cast<std::size_t>(a)] = to_byte(linear_to_srgb(rgb[a] / spp));
}

}  // namespace hatch3d::render::detail
