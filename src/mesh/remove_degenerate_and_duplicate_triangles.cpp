// SPDX-License-Identifier: GPL-3.0-or-later
// Combinatorial repairs that cannot change the printed solid: a triangle with a repeated vertex
// has no area; of two identical triangles one is redundant; a back-to-back pair (same corners,
// opposite orientation) adds zero to the winding number everywhere, so both go.
#include <algorithm>
#include <numeric>

#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

// Rotation that puts the smallest index first: keeps the orientation.
std::array<std::uint32_t, 3> canonical(const std::array<std::uint32_t, 3>& t) {
  const int k = (t[0] <= t[1] && t[0] <= t[2]) ? 0 : (t[1] <= t[2] ? 1 : 2);
  return {t[k], t[(k + 1) % 3], t[(k + 2) % 3]};
}

std::string count_of(std::size_t n, const char* what) { return std::to_string(n) + " " + what; }

}  // namespace

void keep_triangles(TexturedMesh& mesh, const std::vector<std::uint8_t>& keep) {
  std::size_t out = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!keep[t]) continue;
    mesh.triangles[out] = mesh.triangles[t];
    mesh.corner_uv[out] = mesh.corner_uv[t];
    mesh.has_uv[out] = mesh.has_uv[t];
    mesh.triangle_material[out] = mesh.triangle_material[t];
    mesh.triangle_part[out] = mesh.triangle_part[t];
    ++out;
  }
  mesh.triangles.resize(out);
  mesh.corner_uv.resize(out);
  mesh.has_uv.resize(out);
  mesh.triangle_material.resize(out);
  mesh.triangle_part.resize(out);
}

void remove_degenerate_and_duplicate_triangles(TexturedMesh& mesh, bool repair) {
  const std::size_t n = mesh.triangles.size();
  std::vector<std::uint8_t> keep(n, 1);
  std::size_t repeated = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const auto& v = mesh.triangles[t];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
      keep[t] = 0;
      ++repeated;
    }
  }
  // Sort by the corner set; inside a group compare orientations.
  std::vector<std::array<std::uint32_t, 3>> key(n);
  for (std::size_t t = 0; t < n; ++t) {
    key[t] = mesh.triangles[t];
    std::sort(key[t].begin(), key[t].end());
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&key](std::uint32_t a, std::uint32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : a < b;
  });
  std::size_t identical = 0, back_to_back = 0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && key[order[j]] == key[order[i]]) ++j;
    if (j - i > 1 && keep[order[i]]) {
      // Net count per orientation: k copies one way, m the other leave |k - m| copies.
      std::vector<std::uint32_t> forward, backward;
      const auto reference = canonical(mesh.triangles[order[i]]);
      for (std::size_t k = i; k < j; ++k) {
        (canonical(mesh.triangles[order[k]]) == reference ? forward : backward).push_back(order[k]);
      }
      const std::size_t pairs = std::min(forward.size(), backward.size());
      back_to_back += pairs;
      for (std::size_t k = 0; k < pairs; ++k) keep[forward[k]] = keep[backward[k]] = 0;
      auto& rest = forward.size() > backward.size() ? forward : backward;
      for (std::size_t k = pairs + 1; k < rest.size(); ++k) {
        keep[rest[k]] = 0;
        ++identical;
      }
    }
    i = j;
  }
  MeshReport& r = mesh.report;
  if (!repair) {
    // A halfedge mesh cannot hold a triangle with a repeated vertex: those go even now.
    for (std::size_t t = 0; t < n; ++t) {
      const auto& v = mesh.triangles[t];
      keep[t] = !(v[0] == v[1] || v[1] == v[2] || v[0] == v[2]);
    }
    if (identical || back_to_back) {
      r.warnings.push_back(count_of(identical + back_to_back, "duplicate triangles kept (repair is off)"));
    }
    identical = back_to_back = 0;
  }
  if (repeated + identical + back_to_back == 0) return;
  keep_triangles(mesh, keep);
  r.triangles_removed += n - mesh.triangles.size();
  if (repeated) r.repairs.push_back("removed " + count_of(repeated, "triangles with a repeated vertex (zero area)"));
  if (identical) r.repairs.push_back("removed " + count_of(identical, "duplicate copies of triangles"));
  if (back_to_back) r.repairs.push_back("removed " + count_of(back_to_back, "back-to-back triangle pairs"));
}

}  // namespace hatch3d::mesh::detail
