// SPDX-License-Identifier: GPL-3.0-or-later
// Vertical rays for skin lightness. Whether a ray meets a face is decided exactly: inside (or on
// the boundary of) the face's shadow by the geometry kernel's exact orientation, at or beyond the ray's
// start by the face's corner heights where they decide it. Interpolated doubles failed both
// ways: a ray through an edge shared by two faces could miss both (each barycentric a rounding
// below 0), and a flat top exactly at the ray's start could come out a rounding below it (a
// slab's hatched top read grey 0.5 on 6 % of its pieces, a box's on 93 %). The barycentric
// weights then only select where the texture is read.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/huge_pages.h"
#include "polygon/polygon.h"
#include "texture/texture.h"

namespace hatch3d::texture {

VerticalProbe::VerticalProbe(const mesh::TexturedMesh& mesh) : mesh_(&mesh) {
  const auto& p = mesh.positions;
  const std::size_t n = mesh.triangles.size();
  if (n == 0) return;
  double x1 = -INFINITY, y1 = -INFINITY;
  x0_ = INFINITY;
  y0_ = INFINITY;
  for (const auto& v : p) {
    x0_ = std::min(x0_, v[0]);
    y0_ = std::min(y0_, v[1]);
    x1 = std::max(x1, v[0]);
    y1 = std::max(y1, v[1]);
  }
  // About four triangles per cell on average (a triangle lands in two or three cells, so the
  // lists stay near 3 entries per triangle; rays are few, one per skin sample), at most 2^22
  // cells, and at most 2048 along either axis: a mesh flat in x or y has next to no area, and
  // an area rule alone would cut its long side into millions of cells.
  const double w = std::max(x1 - x0_, 1e-9), h = std::max(y1 - y0_, 1e-9);
  cell_ = std::max({std::sqrt(w * h / (0.25 * static_cast<double>(n))), std::sqrt(w * h / 4194304.0),
                    std::max(w, h) / 2048.0});
  nx_ = static_cast<std::size_t>(w / cell_) + 1;
  ny_ = static_cast<std::size_t>(h / cell_) + 1;
  auto cells_of = [&](std::size_t t, auto&& visit) {
    const auto& tri = mesh.triangles[t];
    const auto &a = p[tri[0]], &b = p[tri[1]], &d = p[tri[2]];
    if (polygon::orientation({a[0], a[1]}, {b[0], b[1]}, {d[0], d[1]}) == 0) {
      return;  // edge-on: never hit
    }
    double a0 = INFINITY, b0 = INFINITY, a1 = -INFINITY, b1 = -INFINITY;
    for (int c = 0; c < 3; ++c) {
      a0 = std::min(a0, p[tri[c]][0]);
      a1 = std::max(a1, p[tri[c]][0]);
      b0 = std::min(b0, p[tri[c]][1]);
      b1 = std::max(b1, p[tri[c]][1]);
    }
    const auto i0 = static_cast<std::size_t>((a0 - x0_) / cell_), i1 = std::min(nx_ - 1, static_cast<std::size_t>((a1 - x0_) / cell_));
    const auto j0 = static_cast<std::size_t>((b0 - y0_) / cell_), j1 = std::min(ny_ - 1, static_cast<std::size_t>((b1 - y0_) / cell_));
    for (std::size_t j = j0; j <= j1; ++j)
      for (std::size_t i = i0; i <= i1; ++i) visit(j * nx_ + i);
  };
  // Counted and filled by blocks of triangles in parallel, each block into its own slots of every
  // cell (the blocks before it first), so each cell lists its triangles in index order as one
  // serial pass would: first_hit breaks ties by that order.
  const std::size_t cells = nx_ * ny_;
  const std::size_t blocks = n < 65536 ? 1 : 4;
  // Fresh arrays are faulted in by both cores first (the first touch of fresh memory is most
  // of their cost); then one thread zeroes them.
  std::vector<std::uint32_t> slot;  // block k's next slot in cell c: slot[k * cells + c]
  core::reserve_faulted_in(slot, blocks * cells);
  slot.resize(blocks * cells, 0);
  auto block_range = [&](std::size_t k) { return std::pair{n * k / blocks, n * (k + 1) / blocks}; };
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t k) {
    std::uint32_t* count = slot.data() + k * cells;
    const auto [t0, t1] = block_range(k);
    for (std::size_t t = t0; t < t1; ++t) cells_of(t, [&](std::size_t c) { ++count[c]; });
  });
  cell_begin_.assign(cells + 1, 0);
  std::uint32_t total = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    cell_begin_[c] = total;
    for (std::size_t k = 0; k < blocks; ++k) total += std::exchange(slot[k * cells + c], total);
  }
  cell_begin_[cells] = total;
  core::reserve_faulted_in(cell_triangles_, total);
  cell_triangles_.resize(total);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t k) {
    std::uint32_t* next = slot.data() + k * cells;
    const auto [t0, t1] = block_range(k);
    for (std::size_t t = t0; t < t1; ++t) cells_of(t, [&](std::size_t c) { cell_triangles_[next[c]++] = static_cast<std::uint32_t>(t); });
  });
}

SurfaceHit VerticalProbe::first_hit(double x, double y, double z, bool upward) const {
  SurfaceHit best;
  if (nx_ == 0 || !(x >= x0_ && y >= y0_)) return best;
  const auto i = static_cast<std::size_t>((x - x0_) / cell_), j = static_cast<std::size_t>((y - y0_) / cell_);
  if (i >= nx_ || j >= ny_) return best;
  const auto& p = mesh_->positions;
  const std::size_t c = j * nx_ + i;
  double best_distance = INFINITY;
  for (std::uint32_t k = cell_begin_[c]; k < cell_begin_[c + 1]; ++k) {
    const std::uint32_t t = cell_triangles_[k];
    const auto& tri = mesh_->triangles[t];
    const auto &a = p[tri[0]], &b = p[tri[1]], &d = p[tri[2]];
    const polygon::Vec2 pa{a[0], a[1]}, pb{b[0], b[1]}, pd{d[0], d[1]}, q{x, y};
    const int face = polygon::orientation(pa, pb, pd);
    if (face == 0) continue;  // seen edge-on
    const int o1 = polygon::orientation(pa, pb, q), o2 = polygon::orientation(pb, pd, q), o3 = polygon::orientation(pd, pa, q);
    if ((o1 != face && o1 != 0) || (o2 != face && o2 != 0) || (o3 != face && o3 != 0)) {
      continue;
    }
    const double z_lo = std::min({a[2], b[2], d[2]}), z_hi = std::max({a[2], b[2], d[2]});
    if (upward ? z_hi < z : z_lo > z) continue;  // wholly behind the ray's start
    const double det = (b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]);
    const double l1 = std::clamp(((x - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (y - a[1])) / det, 0.0, 1.0);
    const double l2 = std::clamp(((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det, 0.0, 1.0 - l1);
    const double l0 = 1 - l1 - l2;
    const double hz = std::clamp(l0 * a[2] + l1 * b[2] + l2 * d[2], z_lo, z_hi);
    // A face wholly at or beyond the start is met however its interpolated height rounds.
    const bool wholly_ahead = upward ? z_lo >= z : z_hi <= z;
    double distance = upward ? hz - z : z - hz;
    if (wholly_ahead) distance = std::max(distance, 0.0);
    if (distance < 0 || distance >= best_distance) continue;
    best_distance = distance;
    best.triangle = t;
    best.barycentric = {l0, l1, l2};
    best.z = hz;
  }
  return best;
}

}  // namespace hatch3d::texture
