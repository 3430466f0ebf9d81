// SPDX-License-Identifier: GPL-3.0-or-later
// A fast exact test of the common case: the soup already is a consistently oriented manifold
// (every directed edge used once, its reverse at most once, one fan of faces per vertex).
// Sorting flat arrays costs a fraction of CGAL's general orienter, which then runs only on
// the meshes that need it.
#include <algorithm>
#include <numeric>

#include "internal/edge_pairs.h"
#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

bool is_oriented_manifold(const TexturedMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  const std::vector<EdgeUse> uses = sorted_edge_uses(mesh.triangles);
  // Corners of one vertex that meet across an edge belong to one fan.
  std::vector<std::uint32_t> parent(3 * n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto corner_of = [&mesh](std::uint32_t triangle, std::uint32_t vertex) {
    const auto& v = mesh.triangles[triangle];
    return 3 * triangle + (v[0] == vertex ? 0u : (v[1] == vertex ? 1u : 2u));
  };
  for (std::size_t i = 0; i < uses.size();) {
    const EdgeUse& e = uses[i];
    std::size_t j = i + 1;
    while (j < uses.size() && uses[j].same_edge(e)) ++j;
    if (j - i > 2) return false;                                      // three or more faces
    if (j - i == 2 && uses[i + 1].reversed() == e.reversed()) return false;  // same direction twice
    const std::size_t count = j - i;
    i = j;
    if (count == 1) continue;  // border edge
    const std::uint32_t from = e.from(), to = e.to();
    const std::uint32_t t = e.corner / 3, s = uses[i - 1].corner / 3;
    parent[find(parent, corner_of(t, from))] = find(parent, corner_of(s, from));
    parent[find(parent, corner_of(t, to))] = find(parent, corner_of(s, to));
  }
  std::vector<std::uint32_t> fan(mesh.positions.size(), UINT32_MAX);
  for (std::uint32_t corner = 0; corner < 3 * n; ++corner) {
    const std::uint32_t v = mesh.triangles[corner / 3][corner % 3];
    const std::uint32_t root = find(parent, corner);
    if (fan[v] == UINT32_MAX) fan[v] = root;
    else if (fan[v] != root) return false;  // a second fan at this vertex
  }
  return true;
}

}  // namespace hatch3d::mesh::detail
