// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/slice: outline chains, and the floating-point baseline that makes them the
// way slicers usually do (for `hatch3d study --arithmetic double`; prints use the face walk).
#pragma once
#include <cstdint>
#include <vector>

#include "slice/slice.h"

namespace hatch3d::slice::detail {

// An outline under construction: segment i runs from point i to point i + 1 (of a closed
// chain: to point 0 after the last). An open chain ends with its exit point.
struct Chain {
  std::vector<OutlinePoint> points;
  std::vector<OutlineSegment> segments;
  bool closed = false;
};

// Triangle t's unit normal (outward), or zero for a degenerate triangle.
Vec3 unit_normal(const mesh::TexturedMesh& mesh, std::uint32_t t);

// The floating-point baseline. Each of `faces` is cut by the plane z on its own: a vertex
// within kFloatingEpsilonMm of the plane counts as on it, crossing points are interpolated along
// the face's own edges (so two faces may compute an edge's crossing a rounding apart), a face
// with an edge in the plane contributes that edge when its third vertex is above. The segments,
// oriented by the face's vertex order, are then joined end to start when their ends lie within
// a join tolerance. Chains that return to their start are closed; the rest are open.
// `faces` are the layer's faces by the exact rule (lowest z < plane <= highest z), so a face
// lying within the tolerance above the plane, whose bottom edge would count as in it, is not cut.
void floating_chains(const mesh::TexturedMesh& mesh, const std::uint32_t* faces, std::size_t face_count, double z,
                     std::vector<Chain>& closed, std::vector<Chain>& open);

}  // namespace hatch3d::slice::detail
