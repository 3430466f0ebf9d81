// SPDX-License-Identifier: GPL-3.0-or-later
// Zero-area triangles with three distinct corners (needles and caps) are removed without
// moving any point: for a triangle whose corner m lies exactly on the segment ab (decided by
// CGAL's exact predicates), the neighbour across ab, (b, a, d), is split at m into (b, m, d)
// and (m, a, d), which take over the two short edges; then the zero-area triangle goes. The
// neighbour's UV at m is interpolated along its own edge, so texture seams stay intact.
// A needle with no neighbour across ab lies along a border and simply goes; if its two short
// edges had faces on both sides and m was already on a border, m is left with two fans (a
// pinch), so such vertices are then split as orient_soup splits non-manifold ones: validation
// and the Surface_mesh builder rely on every vertex having at most one border fan. A split
// that would add an edge m-d that already exists (giving it three faces) is not made.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <numeric>
#include <set>
#include <unordered_map>

#include "internal/edge_pairs.h"
#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

std::uint64_t edge_key(std::uint32_t from, std::uint32_t to) { return (std::uint64_t(from) << 32) | to; }

K::Point_3 point(const TexturedMesh& m, std::uint32_t v) {
  const Vec3& p = m.positions[v];
  return {p[0], p[1], p[2]};
}

void append_triangle(TexturedMesh& m, std::size_t like, std::array<std::uint32_t, 3> v, std::array<Vec2, 3> uv) {
  m.triangles.push_back(v);
  m.corner_uv.push_back(uv);
  m.has_uv.push_back(m.has_uv[like]);
  m.triangle_material.push_back(m.triangle_material[like]);
  m.triangle_part.push_back(m.triangle_part[like]);
}

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Gives every fan of faces around a vertex but the first a copy of the vertex of its own (the
// corners of one vertex that meet across an edge with two faces belong to one fan). Returns
// the number of copies; `pinched` counts the vertices that had several fans.
std::size_t split_pinched_vertices(TexturedMesh& m, std::size_t& pinched) {
  const std::size_t n = m.triangles.size();
  const std::vector<EdgeUse> uses = sorted_edge_uses(m.triangles);
  std::vector<std::uint32_t> parent(3 * n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto next = [](std::uint32_t corner) { return 3 * (corner / 3) + (corner % 3 + 1) % 3; };
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i + 1;
    while (j < uses.size() && uses[j].same_edge(uses[i])) ++j;
    if (j - i == 2 && uses[i].reversed() != uses[i + 1].reversed()) {
      // Corner c runs from -> to; its partner runs to -> from.
      const std::uint32_t c = uses[i].corner, o = uses[i + 1].corner;
      parent[find(parent, c)] = find(parent, next(o));
      parent[find(parent, next(c))] = find(parent, o);
    }
    i = j;
  }
  const std::size_t original_count = m.positions.size();
  std::vector<std::uint32_t> owner(original_count, UINT32_MAX);  // the fan (root) keeping the index
  std::unordered_map<std::uint32_t, std::uint32_t> copy_for_root;
  std::set<std::uint32_t> split;
  for (std::uint32_t corner = 0; corner < 3 * n; ++corner) {
    std::uint32_t& v = m.triangles[corner / 3][corner % 3];
    const std::uint32_t root = find(parent, corner);
    if (owner[v] == UINT32_MAX) owner[v] = root;
    if (owner[v] == root) continue;
    auto it = copy_for_root.find(root);
    if (it == copy_for_root.end()) {
      const std::uint32_t copy = static_cast<std::uint32_t>(m.positions.size());
      m.positions.push_back(m.positions[v]);
      if (!m.vertex_colors.empty()) m.vertex_colors.push_back(m.vertex_colors[v]);
      it = copy_for_root.emplace(root, copy).first;
      split.insert(v);
    }
    v = it->second;
  }
  pinched = split.size();
  return m.positions.size() - original_count;
}

}  // namespace

std::size_t remove_collinear_triangles(TexturedMesh& m, bool repair) {
  std::size_t removed = 0, split = 0;
  std::vector<std::uint8_t> alive(m.triangles.size(), 1);
  std::vector<std::uint32_t> needles;
  // Each face tested on any core, the needles then listed in face order.
  std::vector<std::uint8_t> is_needle;
  auto find_needles = [&m, &alive, &needles, &is_needle]() {
    needles.clear();
    is_needle.assign(m.triangles.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m.triangles.size(), 1 << 14), [&](const auto& r) {
      for (std::size_t t = r.begin(); t < r.end(); ++t) {
        const auto& v = m.triangles[t];
        is_needle[t] = alive[t] && K::Collinear_3()(point(m, v[0]), point(m, v[1]), point(m, v[2]));
      }
    });
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      if (is_needle[t]) needles.push_back(static_cast<std::uint32_t>(t));
  };
  find_needles();
  for (int round = 0; repair && round < 8 && !needles.empty(); ++round) {
    // Only meshes with needles pay for the edge map.
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> by_edge;
    by_edge.reserve(3 * m.triangles.size());
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      if (!alive[t]) continue;
      const auto& v = m.triangles[t];
      for (int c = 0; c < 3; ++c) by_edge[edge_key(v[c], v[(c + 1) % 3])].push_back(static_cast<std::uint32_t>(t));
    }
    // Faces still alive along from -> to (splits add faces, removals end some).
    auto faces_along = [&by_edge, &alive](std::uint32_t from, std::uint32_t to) {
      std::vector<std::uint32_t> faces;
      const auto it = by_edge.find(edge_key(from, to));
      if (it != by_edge.end())
        for (std::uint32_t f : it->second)
          if (alive[f]) faces.push_back(f);
      return faces;
    };
    std::vector<std::uint8_t> touched(m.triangles.size(), 0);
    bool changed = false;
    for (std::uint32_t t : needles) {
      if (touched[t]) continue;
      const auto v = m.triangles[t];
      // The middle corner k lies strictly between the other two (positions are distinct: welded).
      int k = -1;
      for (int c = 0; c < 3; ++c) {
        if (K::Collinear_are_strictly_ordered_along_line_3()(point(m, v[(c + 1) % 3]), point(m, v[c]),
                                                              point(m, v[(c + 2) % 3]))) {
          k = c;
        }
      }
      if (k < 0) continue;
      const std::uint32_t mid = v[k], a = v[(k + 1) % 3], b = v[(k + 2) % 3];  // long edge a -> b
      const std::vector<std::uint32_t> across = faces_along(b, a);
      const std::size_t neighbours = across.size();
      if (neighbours > 1) continue;  // non-manifold edge: leave it to the report
      // Another face along a -> b means the edge is not a simple border: removing would open it.
      if (faces_along(a, b).size() > 1) continue;
      if (neighbours == 1) {
        const std::uint32_t n = across[0];
        if (touched[n] || n == t) continue;
        const auto w = m.triangles[n];
        int j = 0;  // corner of n that is b (then a follows)
        while (w[j] != b) ++j;
        const std::uint32_t d = w[(j + 2) % 3];
        // The split adds the edge m-d: not if it exists (it would have three or four faces).
        if (d == mid || !faces_along(mid, d).empty() || !faces_along(d, mid).empty()) continue;
        const Vec2 uv_b = m.corner_uv[n][j], uv_a = m.corner_uv[n][(j + 1) % 3], uv_d = m.corner_uv[n][(j + 2) % 3];
        const Vec3 &pa = m.positions[a], &pb = m.positions[b], &pm = m.positions[mid];
        const double length = std::sqrt((pb[0] - pa[0]) * (pb[0] - pa[0]) + (pb[1] - pa[1]) * (pb[1] - pa[1]) +
                                        (pb[2] - pa[2]) * (pb[2] - pa[2]));
        const double s = std::sqrt((pm[0] - pa[0]) * (pm[0] - pa[0]) + (pm[1] - pa[1]) * (pm[1] - pa[1]) +
                                   (pm[2] - pa[2]) * (pm[2] - pa[2])) / length;
        const Vec2 uv_m{uv_a[0] + s * (uv_b[0] - uv_a[0]), uv_a[1] + s * (uv_b[1] - uv_a[1])};
        append_triangle(m, n, {b, mid, d}, {uv_b, uv_m, uv_d});
        append_triangle(m, n, {mid, a, d}, {uv_m, uv_a, uv_d});
        alive.push_back(1);
        alive.push_back(1);
        for (std::size_t f = m.triangles.size() - 2; f < m.triangles.size(); ++f) {
          const auto& v2 = m.triangles[f];
          for (int c = 0; c < 3; ++c) by_edge[edge_key(v2[c], v2[(c + 1) % 3])].push_back(static_cast<std::uint32_t>(f));
        }
        touched.push_back(1);
        touched.push_back(1);
        alive[n] = 0;
        touched[n] = 1;
        ++split;
      }
      alive[t] = 0;
      touched[t] = 1;
      ++removed;
      changed = true;
    }
    if (!changed) break;
    find_needles();
  }
  const std::size_t remaining = needles.size();
  if (removed == 0) return remaining;
  m.report.triangles_removed += removed + split;  // each split neighbour is replaced by two
  m.report.triangles_added += 2 * split;
  keep_triangles(m, alive);
  m.report.repairs.push_back("removed " + std::to_string(removed) + " zero-area triangles (corners exactly collinear), " +
                             "splitting " + std::to_string(split) + " neighbours at the middle corner");
  std::size_t pinched = 0;
  const std::size_t copies = split_pinched_vertices(m, pinched);
  if (copies > 0) {
    m.report.repairs.push_back("split " + std::to_string(pinched) + " vertices left with several fans by that removal into " +
                               std::to_string(copies) + " copies");
  }
  std::size_t left = 0;  // compaction renumbered the triangles: count again
  for (const auto& v : m.triangles) left += K::Collinear_3()(point(m, v[0]), point(m, v[1]), point(m, v[2])) ? 1 : 0;
  return left;
}

}  // namespace hatch3d::mesh::detail
