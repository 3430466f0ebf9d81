// SPDX-License-Identifier: GPL-3.0-or-later
// Exact polygon arithmetic: the regions of positive winding number of a set of closed rings.
//
// Input: rings (closed polylines, any orientation, may cross, overlap, repeat or touch), each
// edge tagged with an id of the caller's. Output: the boundary of the region where the
// winding number is > 0, as rings that are simple and properly nested: outer boundaries
// counter-clockwise, holes clockwise, every edge tagged with the id of the input edge it lies
// on. Every intersection is decided exactly (CGAL's arrangement over Epeck); points where
// input edges cross are rounded to double once, on output.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace hatch3d::polygon {

using Vec2 = std::array<double, 2>;

struct Ring {
  std::vector<Vec2> points;       // edge i runs from points[i] to points[(i + 1) % n]
  std::vector<std::uint32_t> ids;  // per edge: the caller's id (e.g. which outline segment)
};

// The boundary rings of the positive-winding region of `rings`. Zero-length edges are ignored.
std::vector<Ring> resolve_positive_winding(const std::vector<Ring>& rings);

// Signed area (counter-clockwise positive) of a ring, in double.
double signed_area(const Ring& ring);

}  // namespace hatch3d::polygon
