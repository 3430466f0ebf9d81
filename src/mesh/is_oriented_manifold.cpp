// SPDX-License-Identifier: GPL-3.0-or-later
// A fast exact test of the common case: the soup already is a consistently oriented manifold
// (every directed edge used once, its reverse at most once, one fan of faces per vertex).
// Sorting flat arrays costs a fraction of CGAL's general orienter, which then runs only on
// the meshes that need it.
#include <algorithm>
#include <numeric>

#include "mesh/import.h"

namespace hatch3d::mesh::detail {
namespace {

struct DirectedEdge {
  std::uint64_t key;  // from << 32 | to
  std::uint32_t corner;  // 3 * triangle + index of `from` in it
  bool operator<(const DirectedEdge& o) const { return key < o.key; }
};

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

bool is_oriented_manifold(const TexturedMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  std::vector<DirectedEdge> edges(3 * n);
  for (std::size_t t = 0; t < n; ++t) {
    for (int c = 0; c < 3; ++c) {
      const std::uint64_t from = mesh.triangles[t][c], to = mesh.triangles[t][(c + 1) % 3];
      edges[3 * t + c] = {from << 32 | to, static_cast<std::uint32_t>(3 * t + c)};
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 1; i < edges.size(); ++i) {
    if (edges[i].key == edges[i - 1].key) return false;  // two faces run the same way along an edge
  }
  // Corners of one vertex that meet across an edge belong to one fan.
  std::vector<std::uint32_t> parent(3 * n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto corner_of = [&mesh](std::uint32_t triangle, std::uint32_t vertex) {
    const auto& v = mesh.triangles[triangle];
    return 3 * triangle + (v[0] == vertex ? 0u : (v[1] == vertex ? 1u : 2u));
  };
  for (const DirectedEdge& e : edges) {
    const std::uint32_t from = static_cast<std::uint32_t>(e.key >> 32), to = static_cast<std::uint32_t>(e.key);
    if (from > to) continue;  // each undirected edge once
    const std::uint64_t reverse = std::uint64_t(to) << 32 | from;
    const auto it = std::lower_bound(edges.begin(), edges.end(), DirectedEdge{reverse, 0});
    if (it == edges.end() || it->key != reverse) continue;  // border edge
    const std::uint32_t t = e.corner / 3, s = it->corner / 3;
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
