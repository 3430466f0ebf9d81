// SPDX-License-Identifier: GPL-3.0-or-later
// Combinatorial repairs that cannot change the printed solid: a triangle with a repeated vertex
// has no area; of two identical triangles one is redundant; a back-to-back pair (same corners,
// opposite orientation) adds zero to the winding number everywhere, so both go.
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <functional>

#include "internal/bucket_sort.h"
#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

// Rotation that puts the smallest index first: keeps the orientation.
std::array<std::uint32_t, 3> canonical(const std::array<std::uint32_t, 3>& t) {
  const int k = (t[0] <= t[1] && t[0] <= t[2]) ? 0 : (t[1] <= t[2] ? 1 : 2);
  return {t[k], t[(k + 1) % 3], t[(k + 2) % 3]};
}

std::string count_of(std::size_t n, const char* what) { return std::to_string(n) + " " + what; }

// A triangle's corners in increasing order, and the triangle: sorted by both, the copies of a
// triangle are adjacent and in file order.
struct CornerSet {
  std::array<std::uint32_t, 3> key;
  std::uint32_t triangle;
  bool operator<(const CornerSet& o) const { return key != o.key ? key < o.key : triangle < o.triangle; }
};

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
  mesh.opposite_corner.clear();
}

void remove_degenerate_and_duplicate_triangles(TexturedMesh& mesh, bool repair) {
  const std::size_t n = mesh.triangles.size();
  std::vector<std::uint8_t> keep(n, 1);
  // The highest vertex (the buckets below) and the faces with a repeated vertex, on every core.
  struct Scan {
    std::uint32_t top = 0;
    std::size_t repeated = 0;
  };
  const Scan scan = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, 1 << 14), Scan{},
      [&](const tbb::blocked_range<std::size_t>& r, Scan s) {
        for (std::size_t t = r.begin(); t < r.end(); ++t) {
          const auto& v = mesh.triangles[t];
          s.top = std::max({s.top, v[0], v[1], v[2]});
          if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
            keep[t] = 0;
            ++s.repeated;
          }
        }
        return s;
      },
      [](Scan a, const Scan& b) { return Scan{std::max(a.top, b.top), a.repeated + b.repeated}; });
  const std::size_t repeated = scan.repeated;
  const std::uint32_t top = scan.top;
  // Sort by the corner set, then the triangle (a bucket sort by the smallest corner, on every
  // core); inside a group compare orientations.
  const std::vector<CornerSet> sorted = bucket_sort<CornerSet>(
      n, n == 0 ? 0 : std::size_t{top} + 1,
      [&mesh](std::size_t t) {
        CornerSet s{mesh.triangles[t], static_cast<std::uint32_t>(t)};
        std::sort(s.key.begin(), s.key.end());
        return s;
      },
      [](const CornerSet& s) { return s.key[0]; }, std::less<CornerSet>());
  // Groups of equal corner sets, in slices of the sorted list that start and end at group
  // boundaries, on every core (each face is in one group: its keep flag has one writer).
  auto group_start_at_or_after = [&sorted, n](std::size_t i) {
    while (i > 0 && i < n && sorted[i].key == sorted[i - 1].key) ++i;
    return std::min(i, n);
  };
  struct Counts {
    std::size_t identical = 0, back_to_back = 0;
  };
  const Counts counts = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, 1 << 14), Counts{},
      [&](const tbb::blocked_range<std::size_t>& r, Counts c) {
        const std::size_t to = group_start_at_or_after(r.end());
        for (std::size_t i = group_start_at_or_after(r.begin()); i < to;) {
          std::size_t j = i + 1;
          while (j < n && sorted[j].key == sorted[i].key) ++j;
          if (j - i > 1 && keep[sorted[i].triangle]) {
            // Net count per orientation: k copies one way, m the other leave |k - m| copies.
            std::vector<std::uint32_t> forward, backward;
            const auto reference = canonical(mesh.triangles[sorted[i].triangle]);
            for (std::size_t k = i; k < j; ++k) {
              (canonical(mesh.triangles[sorted[k].triangle]) == reference ? forward : backward).push_back(sorted[k].triangle);
            }
            const std::size_t pairs = std::min(forward.size(), backward.size());
            c.back_to_back += pairs;
            for (std::size_t k = 0; k < pairs; ++k) keep[forward[k]] = keep[backward[k]] = 0;
            auto& rest = forward.size() > backward.size() ? forward : backward;
            for (std::size_t k = pairs + 1; k < rest.size(); ++k) {
              keep[rest[k]] = 0;
              ++c.identical;
            }
          }
          i = j;
        }
        return c;
      },
      [](Counts a, const Counts& b) { return Counts{a.identical + b.identical, a.back_to_back + b.back_to_back}; });
  std::size_t identical = counts.identical, back_to_back = counts.back_to_back;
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
