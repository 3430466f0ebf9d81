// SPDX-License-Identifier: GPL-3.0-or-later
// The uses bucketed by their lower vertex and sorted inside each bucket: a vertex's bucket
// holds a few edges, so this costs a fraction of one std::sort of all 3n and runs on every core.
#include <functional>

#include "internal/bucket_sort.h"
#include "internal/edge_pairs.h"

namespace hatch3d::mesh::detail {

std::vector<EdgeUse> sorted_edge_uses(const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  auto use = [&triangles](std::size_t k) {
    const std::uint64_t a = triangles[k / 3][k % 3], b = triangles[k / 3][(k % 3 + 1) % 3];
    const std::uint64_t key = a < b ? (a << 33 | b << 1) : (b << 33 | a << 1 | 1);
    return EdgeUse{key, static_cast<std::uint32_t>(k)};
  };
  return bucket_sort<EdgeUse>(3 * triangles.size(), vertex_bound(triangles), use, [](const EdgeUse& e) { return e.low(); },
                              std::less<EdgeUse>());
}

}  // namespace hatch3d::mesh::detail
