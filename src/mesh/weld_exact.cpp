// SPDX-License-Identifier: GPL-3.0-or-later
// Exact welding with an open-addressing hash table on the coordinates' bit patterns:
// vertices merge only when all three doubles are equal (-0 and +0 are equal), so no
// tolerance ever merges two distinct points. The first occurrence in the file represents
// each position, and vertices keep the file's order.
#include <cstring>

#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

std::uint64_t bits(double x) {
  if (x == 0.0) x = 0.0;  // -0 == +0
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

std::uint64_t hash(const Vec3& p) {
  std::uint64_t h = bits(p[0]) * 0x9E3779B97F4A7C15ull;
  h ^= bits(p[1]) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
  h ^= bits(p[2]) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
  return h ^ (h >> 31);
}

}  // namespace

std::size_t weld_exact(TexturedMesh& mesh) {
  const std::size_t n = mesh.positions.size();
  std::vector<std::uint8_t> used(n, 0);
  for (const auto& t : mesh.triangles)
    for (std::uint32_t v : t) used[v] = 1;
  std::size_t capacity = 16;
  while (capacity < 2 * n) capacity *= 2;
  std::vector<std::uint32_t> table(capacity, UINT32_MAX);
  std::vector<std::uint32_t> new_index(n, UINT32_MAX);
  std::vector<Vec3> positions;
  std::vector<Rgba> colors;
  std::size_t used_count = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!used[i]) continue;
    ++used_count;
    const Vec3& p = mesh.positions[i];
    std::size_t slot = hash(p) & (capacity - 1);
    while (table[slot] != UINT32_MAX && !(mesh.positions[table[slot]] == p)) slot = (slot + 1) & (capacity - 1);
    if (table[slot] == UINT32_MAX) {
      table[slot] = i;
      new_index[i] = static_cast<std::uint32_t>(positions.size());
      positions.push_back(p);
      if (!mesh.vertex_colors.empty()) colors.push_back(mesh.vertex_colors[i]);
    } else {
      new_index[i] = new_index[table[slot]];
    }
  }
  for (auto& t : mesh.triangles)
    for (std::uint32_t& v : t) v = new_index[v];
  const std::size_t merged = used_count - positions.size();
  mesh.positions = std::move(positions);
  if (!mesh.vertex_colors.empty()) mesh.vertex_colors = std::move(colors);
  return merged;
}

}  // namespace hatch3d::mesh::detail
