// SPDX-License-Identifier: GPL-3.0-or-later
// Border cycles and connected components from the corner adjacency (no Surface_mesh copy:
// at a million triangles it was the load's largest allocation). After orient_soup every
// vertex has at most one border fan, and remove_collinear_triangles keeps it so (it splits the
// vertices its removals pinch), so each border halfedge has exactly one successor.
//
// Components on every core: a union-find across paired edges whose links always point to a
// lower triangle, so each root ends as its component's lowest triangle whatever order the
// threads unite in; numbered by that triangle, as a flood fill from each lowest unvisited
// triangle numbers them.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <functional>
#include <stdexcept>
#include <utility>

#include "internal/atomics.h"
#include "internal/huge_pages.h"
#include "internal/topology.h"

namespace hatch3d::mesh::detail {
namespace {

// The root of x's set, halving the path on the way (safe while other threads do the same: a
// link only ever moves on to an ancestor).
std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  for (;;) {
    std::uint32_t p = atomic_load(parent[x]);
    if (p == x) return x;
    const std::uint32_t g = atomic_load(parent[p]);
    if (g != p) atomic_compare_exchange(parent[x], p, g);
    x = g;
  }
}

// Hangs the higher of the two roots under the lower (if it still is a root, else tries again).
void unite(std::vector<std::uint32_t>& parent, std::uint32_t a, std::uint32_t b) {
  for (;;) {
    a = find_root(parent, a);
    b = find_root(parent, b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    std::uint32_t root = a;
    if (atomic_compare_exchange(parent[a], root, b)) return;
  }
}

}  // namespace

Topology topology(const TexturedMesh& mesh) {
  const std::vector<std::uint32_t>& opposite = mesh.opposite_corner;
  const std::size_t n = mesh.triangles.size();
  auto from = [&mesh](std::size_t k) { return mesh.triangles[k / 3][k % 3]; };
  auto to = [&mesh](std::size_t k) { return mesh.triangles[k / 3][(k % 3 + 1) % 3]; };
  constexpr std::size_t kGrain = 1 << 14;
  Topology t;
  // Triangles united across paired edges (each pair once), borders counted on the way.
  std::vector<std::uint32_t> parent;
  reserve_faulted_in(parent, n);
  parent.resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t f = r.begin(); f < r.end(); ++f) parent[f] = static_cast<std::uint32_t>(f);
  });
  t.border_halfedges = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, kGrain), std::size_t{0},
      [&](const tbb::blocked_range<std::size_t>& r, std::size_t borders) {
        for (std::size_t f = r.begin(); f < r.end(); ++f) {
          for (std::size_t k = 3 * f; k < 3 * f + 3; ++k) {
            if (opposite[k] == kBorder) ++borders;
            else if (opposite[k] / 3 > f) unite(parent, static_cast<std::uint32_t>(f), opposite[k] / 3);
          }
        }
        return borders;
      },
      std::plus<std::size_t>());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t f = r.begin(); f < r.end(); ++f) {
      const std::uint32_t root = find_root(parent, static_cast<std::uint32_t>(f));
      atomic_store(parent[f], root);
    }
  });
  // A root is numbered before the rest of its component (it is the lowest triangle), so
  // parent[] turns into the component numbers in place, in one pass in triangle order.
  for (std::size_t f = 0; f < n; ++f) {
    if (parent[f] == f) {
      parent[f] = static_cast<std::uint32_t>(t.components++);
      t.component_open.push_back(0);
    } else {
      parent[f] = parent[parent[f]];
    }
    if (opposite[3 * f] == kBorder || opposite[3 * f + 1] == kBorder || opposite[3 * f + 2] == kBorder) {
      t.component_open[parent[f]] = 1;
    }
  }
  t.component = std::move(parent);
  if (t.border_halfedges == 0) return t;
  // The border beside corner k runs to(k) -> from(k); the next one leaves from(k).
  std::vector<std::uint32_t> border_leaving(mesh.positions.size(), kBorder);
  for (std::size_t k = 0; k < opposite.size(); ++k) {
    if (opposite[k] != kBorder) continue;
    std::uint32_t& slot = border_leaving[to(k)];
    if (slot != kBorder) throw std::logic_error("validate: a vertex has two border fans");
    slot = static_cast<std::uint32_t>(k);
  }
  std::vector<std::uint8_t> visited(opposite.size(), 0);
  for (std::size_t k = 0; k < opposite.size(); ++k) {
    if (opposite[k] != kBorder || visited[k]) continue;
    ++t.border_cycles;
    for (std::size_t b = k; !visited[b];) {
      visited[b] = 1;
      b = border_leaving[from(b)];
      if (b == kBorder) throw std::logic_error("validate: a border does not close");
    }
  }
  return t;
}

}  // namespace hatch3d::mesh::detail
