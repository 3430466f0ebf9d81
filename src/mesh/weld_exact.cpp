// SPDX-License-Identifier: GPL-3.0-or-later
// Exact welding with an open-addressing hash table on the coordinates' bit patterns:
// vertices merge only when all three doubles are equal (-0 and +0 are equal), so no
// tolerance ever merges two distinct points. The first occurrence in the file represents
// each position, and vertices keep the file's order.
//
// On every core: the table is filled with compare-and-swap, one slot per distinct position
// (equal positions probe the same slots, and a slot, once taken, holds that position for
// good), and a slot keeps the lowest vertex of its position, so the representatives do not
// depend on which thread came first. Renumbering in file order is one short sequential pass
// over the representatives; the rest (finding them, the others' numbers) is parallel.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <memory>

#include "internal/atomics.h"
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

template <class Body>
void each_index(std::size_t count, Body body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1 << 14), [&body](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) body(i);
  });
}

}  // namespace

std::size_t weld_exact(TexturedMesh& mesh) {
  constexpr std::uint32_t kEmpty = UINT32_MAX;
  const std::size_t n = mesh.positions.size();
  std::vector<std::uint8_t> used(n, 0);
  each_index(mesh.triangles.size(), [&](std::size_t t) {
    for (std::uint32_t v : mesh.triangles[t]) atomic_store(used[v], std::uint8_t{1});
  });
  std::size_t capacity = 16;
  while (capacity < 2 * n) capacity *= 2;
  // Left unset by new[] and filled on every core: a vector's fill would be one core's, and its
  // first touches of fresh memory most of the fill's cost.
  const std::unique_ptr<std::uint32_t[]> table(new std::uint32_t[capacity]);
  // slot[i]: where vertex i's position sits in the table; later its new index.
  const std::unique_ptr<std::uint32_t[]> slot(new std::uint32_t[std::max<std::size_t>(n, 1)]);
  each_index(capacity, [&](std::size_t s) { table[s] = kEmpty; });
  each_index(n, [&](std::size_t i) { slot[i] = kEmpty; });
  each_index(n, [&](std::size_t k) {
    if (!used[k]) return;
    const std::uint32_t i = static_cast<std::uint32_t>(k);
    const Vec3& p = mesh.positions[i];
    for (std::size_t s = hash(p) & (capacity - 1);; s = (s + 1) & (capacity - 1)) {
      std::uint32_t held = atomic_load(table[s]);
      if (held == kEmpty && atomic_compare_exchange(table[s], held, i)) {
        slot[i] = static_cast<std::uint32_t>(s);
        return;
      }
      if (mesh.positions[held] == p) {  // `held` lost a race or was there: the lower vertex stays
        while (i < held && !atomic_compare_exchange(table[s], held, i)) {
        }
        slot[i] = static_cast<std::uint32_t>(s);
        return;
      }
    }
  });
  // used[i] = 2: vertex i represents its position (the table holds the lowest vertex).
  each_index(n, [&](std::size_t i) {
    if (used[i] && table[slot[i]] == i) used[i] = 2;
  });
  // In file order: a representative takes the next index (in place of its slot) and its
  // position moves down in place; then the others take their representative's index.
  std::uint32_t kept = 0;
  std::size_t used_count = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!used[i]) continue;
    ++used_count;
    if (used[i] != 2) continue;
    mesh.positions[kept] = mesh.positions[i];
    if (!mesh.vertex_colors.empty()) mesh.vertex_colors[kept] = mesh.vertex_colors[i];
    slot[i] = kept++;
  }
  each_index(n, [&](std::size_t i) {
    if (used[i] == 1) slot[i] = slot[table[slot[i]]];
  });
  each_index(mesh.triangles.size(), [&](std::size_t t) {
    for (std::uint32_t& v : mesh.triangles[t]) v = slot[v];
  });
  mesh.positions.resize(kept);
  if (!mesh.vertex_colors.empty()) mesh.vertex_colors.resize(kept);
  // Most STL files list every vertex once per face: do not keep six times the memory.
  if (kept < n / 2) {
    mesh.positions.shrink_to_fit();
    mesh.vertex_colors.shrink_to_fit();
  }
  return used_count - kept;
}

}  // namespace hatch3d::mesh::detail
