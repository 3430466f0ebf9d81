// SPDX-License-Identifier: GPL-3.0-or-later
// Exact welding by sorting: vertices compare equal only when all three doubles are equal
// (-0 and +0 are equal), so no tolerance ever merges two distinct points.
#include <algorithm>
#include <numeric>

#include "mesh/import.h"

namespace hatch3d::mesh::detail {

std::size_t weld_exact(TexturedMesh& mesh) {
  const std::size_t n = mesh.positions.size();
  std::vector<std::uint8_t> used(n, 0);
  for (const auto& t : mesh.triangles)
    for (std::uint32_t v : t) used[v] = 1;
  std::vector<std::uint32_t> order;
  order.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i)
    if (used[i]) order.push_back(i);
  const auto& p = mesh.positions;
  // Ties broken by index keep the result deterministic and the first occurrence the representative.
  std::sort(order.begin(), order.end(), [&p](std::uint32_t a, std::uint32_t b) {
    if (p[a] != p[b]) return p[a] < p[b];
    return a < b;
  });
  std::vector<std::uint32_t> representative(n, 0);
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i + 1;
    while (j < order.size() && p[order[j]] == p[order[i]]) ++j;
    const std::uint32_t first = *std::min_element(order.begin() + std::ptrdiff_t(i), order.begin() + std::ptrdiff_t(j));
    for (std::size_t k = i; k < j; ++k) representative[order[k]] = first;
    i = j;
  }
  // New indices in order of first appearance in the file, so output follows input order.
  std::vector<std::uint32_t> new_index(n, UINT32_MAX);
  std::vector<Vec3> positions;
  std::vector<Rgba> colors;
  positions.reserve(order.size());
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!used[i] || representative[i] != i) continue;
    new_index[i] = static_cast<std::uint32_t>(positions.size());
    positions.push_back(p[i]);
    if (!mesh.vertex_colors.empty()) colors.push_back(mesh.vertex_colors[i]);
  }
  for (auto& t : mesh.triangles)
    for (std::uint32_t& v : t) v = new_index[representative[v]];
  const std::size_t merged = order.size() - positions.size();
  mesh.positions = std::move(positions);
  if (!mesh.vertex_colors.empty()) mesh.vertex_colors = std::move(colors);
  return merged;
}

}  // namespace hatch3d::mesh::detail
