// SPDX-License-Identifier: GPL-3.0-or-later
// One bucket per vertex, and a vertex has a handful of corners: sorting them is cheap, and
// the entries are half the size of sorted_edge_uses'.
#include <functional>

#include "internal/bucket_sort.h"
#include "internal/edge_pairs.h"

namespace hatch3d::mesh::detail {

VertexCorners vertex_corners(const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  const std::size_t n = triangles.size();
  auto entry = [&triangles](std::size_t k) {
    const std::uint64_t to = triangles[k / 3][k % 3 == 2 ? 0 : k % 3 + 1];
    return to << 32 | k;
  };
  auto from = [&triangles](std::uint64_t e) {
    const std::uint32_t k = static_cast<std::uint32_t>(e);
    return triangles[k / 3][k % 3];
  };
  VertexCorners corners;
  corners.entry =
      bucket_sort<std::uint64_t>(3 * n, vertex_bound(triangles), entry, from, std::less<std::uint64_t>(), &corners.begin);
  return corners;
}

}  // namespace hatch3d::mesh::detail
