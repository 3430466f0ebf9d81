// SPDX-License-Identifier: GPL-3.0-or-later
// The task of vertex v pairs each corner v -> b with the one corner b -> v among b's corners.
// Every edge used twice the same way shows as two equal neighbours in one vertex's corners;
// an edge v -> v (a triangle with a repeated vertex) stays a border, as a sort of edges has it.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

#include "internal/edge_pairs.h"
#include "internal/huge_pages.h"
#include "mesh/mesh.h"

namespace hatch3d::mesh::detail {

bool pair_opposite_corners(const VertexCorners& corners, std::vector<std::uint32_t>& opposite) {
  const std::size_t vertices = corners.vertex_count();
  opposite.clear();
  reserve_faulted_in(opposite, corners.entry.size());
  opposite.resize(corners.entry.size(), kBorder);
  std::atomic<bool> valid{true};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices, 1 << 12), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t v = r.begin(); v < r.end(); ++v) {
      for (std::uint32_t i = corners.begin[v]; i < corners.begin[v + 1]; ++i) {
        const std::uint32_t b = corners.to(i);
        if (i + 1 < corners.begin[v + 1] && corners.to(i + 1) == b) {
          valid.store(false, std::memory_order_relaxed);
          return;
        }
        if (b == v) continue;
        const auto first = corners.entry.begin() + corners.begin[b], last = corners.entry.begin() + corners.begin[b + 1];
        const auto back = std::lower_bound(first, last, std::uint64_t{v} << 32);
        if (back != last && (*back >> 32) == v) opposite[corners.corner(i)] = static_cast<std::uint32_t>(*back);
      }
    }
  });
  return valid.load();
}

}  // namespace hatch3d::mesh::detail
