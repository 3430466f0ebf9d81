// SPDX-License-Identifier: GPL-3.0-or-later
// A fast exact test of the common case: the soup already is a consistently oriented manifold
// (every directed edge used once, its reverse at most once, one fan of faces per vertex).
// Sorting flat arrays costs a fraction of CGAL's general orienter, which then runs only on
// the meshes that need it. Everything runs on every core, vertex by vertex; the answer and the
// pairing do not depend on the threads.
//
// The fans: once every edge has at most one face on each side, turning about a vertex from
// corner c across its outgoing edge reaches the corner after opposite(c), and no corner is
// reached twice. So the corners of a vertex form chains, each starting at a corner whose
// incoming edge is a border, and closed rings; the vertex has one fan when at most one chain
// starts there and the walk from it (or from any corner, with none) meets all its corners.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>

#include "internal/edge_pairs.h"
#include "internal/import.h"

namespace hatch3d::mesh::detail {

bool is_oriented_manifold(const TexturedMesh& mesh, std::vector<std::uint32_t>* pairing) {
  const VertexCorners corners = vertex_corners(mesh.triangles);
  std::vector<std::uint32_t> opposite;
  if (!pair_opposite_corners(corners, opposite)) return false;

  auto next = [](std::uint32_t c) { return c % 3 == 2 ? c - 2 : c + 1; };
  auto previous = [](std::uint32_t c) { return c % 3 == 0 ? c + 2 : c - 1; };
  std::atomic<bool> one_fan{true};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, corners.vertex_count(), 1 << 12),
                    [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t v = r.begin(); v < r.end() && one_fan.load(std::memory_order_relaxed); ++v) {
      const std::uint32_t degree = corners.begin[v + 1] - corners.begin[v];
      if (degree == 0) continue;
      std::uint32_t starts = 0, first = corners.corner(corners.begin[v]);
      for (std::uint32_t i = corners.begin[v]; i < corners.begin[v + 1]; ++i) {
        if (opposite[previous(corners.corner(i))] != kBorder) continue;
        ++starts;
        first = corners.corner(i);
      }
      std::uint32_t met = 1;
      for (std::uint32_t c = first; starts <= 1 && met <= degree;) {
        const std::uint32_t o = opposite[c];
        if (o == kBorder || next(o) == first) break;
        c = next(o);
        ++met;
      }
      if (starts > 1 || met != degree) one_fan.store(false, std::memory_order_relaxed);
    }
  });
  if (!one_fan.load()) return false;
  if (pairing) *pairing = std::move(opposite);
  return true;
}

}  // namespace hatch3d::mesh::detail
