// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/mesh: the edges of a triangle soup as pairs of face corners, found by one
// sort (no hash map): the halfedge of corner k runs from corner k to corner k + 1.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace hatch3d::mesh::detail {

struct EdgeUse {
  std::uint64_t key;     // min << 33 | max << 1 | (from > to): uses of one edge sort together
  std::uint32_t corner;  // 3 * triangle + corner index of the edge's start
  bool operator<(const EdgeUse& o) const { return key < o.key; }
  std::uint32_t from() const { return reversed() ? high() : low(); }
  std::uint32_t to() const { return reversed() ? low() : high(); }
  std::uint32_t low() const { return static_cast<std::uint32_t>(key >> 33); }
  std::uint32_t high() const { return static_cast<std::uint32_t>((key >> 1) & 0xFFFFFFFFull); }
  bool reversed() const { return (key & 1) != 0; }
  bool same_edge(const EdgeUse& o) const { return (key >> 1) == (o.key >> 1); }
};

// All 3n corner edges, sorted so that the uses of one undirected edge are adjacent, the
// forward (low -> high) uses first.
inline std::vector<EdgeUse> sorted_edge_uses(const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  std::vector<EdgeUse> uses(3 * triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const std::uint64_t a = triangles[t][c], b = triangles[t][(c + 1) % 3];
      const std::uint64_t key = a < b ? (a << 33 | b << 1) : (b << 33 | a << 1 | 1);
      uses[3 * t + c] = {key, static_cast<std::uint32_t>(3 * t + c)};
    }
  }
  std::sort(uses.begin(), uses.end());
  return uses;
}

}  // namespace hatch3d::mesh::detail
