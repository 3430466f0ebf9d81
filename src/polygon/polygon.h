// SPDX-License-Identifier: GPL-3.0-or-later
// Exact polygon arithmetic: the regions of positive winding number of a set of closed rings.
//
// Input: rings (closed polylines, any orientation, may cross, overlap, repeat or touch), each
// edge tagged with an id of the caller's. Output: the boundary of the region where the
// winding number is > 0, as rings that are simple and properly nested (they may touch at
// points, never cross): outer boundaries counter-clockwise, holes clockwise, every edge tagged
// with the id of the input edge it lies on (the smallest, where input edges coincide). Every
// intersection is decided exactly (CGAL's filtered predicates, GMP rationals where the filters
// fail; no arrangement); points where input edges cross are rounded once, to the nearest double.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/arithmetic.h"

namespace hatch3d::polygon {

using Vec2 = std::array<double, 2>;

struct Ring {
  std::vector<Vec2> points;       // edge i runs from points[i] to points[(i + 1) % n]
  std::vector<std::uint32_t> ids;  // per edge: the caller's id (e.g. which outline segment)
};

// What a resolution found (for statistics; nothing depends on it).
struct ResolveStats {
  std::size_t crossings = 0;       // pairs of input edges that meet (consecutive ones: only if folding back)
  std::size_t crossing_rings = 0;  // input rings that meet another ring or themselves
  std::size_t resolved_edges = 0;  // input edges that meet another (the rest are kept or dropped whole)
};

// The boundary rings of the positive-winding region of `rings`. Zero-length edges are ignored.
// Rings that meet nothing are kept or dropped whole (by exact winding numbers), in input order,
// before the rings traced from those that meet. Thread-safe; each thread keeps its working
// memory for the next call (inputs up to 2^18 points). With Arithmetic::floating_point every
// decision is a double evaluation with a tolerance instead (the robustness studies' baseline:
// outputs may then cross, and std::runtime_error is thrown where its decisions contradict
// each other so that the boundary cannot be traced).
std::vector<Ring> resolve_positive_winding(const std::vector<Ring>& rings, ResolveStats* stats = nullptr,
                                           Arithmetic arithmetic = Arithmetic::exact);

// The same for the region of winding number >= min_winding (>= 1). With rings that each bound
// a region of winding 1 (resolved outputs), min_winding = n gives the intersection of n of them;
// reversing one set's rings and resolving with 1 gives a difference.
std::vector<Ring> resolve_winding_at_least(const std::vector<Ring>& rings, int min_winding,
                                           ResolveStats* stats = nullptr, Arithmetic arithmetic = Arithmetic::exact);

// What is wrong with `rings` as the boundary of a region (empty if nothing), decided exactly
// (CGAL's predicates): every ring has 3 or more points and is simple (no two non-adjacent edges
// meet, consecutive ones only at their shared vertex); no two rings cross or share a segment
// (touching at points is allowed); and they are properly nested: around every vertex that lies
// on no other ring, the other rings wind 0 times if its ring is counter-clockwise (an outer)
// and once if it is clockwise (a hole). For tests and debugging: quadratic in the worst case.
std::string boundary_problem(const std::vector<Ring>& rings);

// Signed area (counter-clockwise positive) of a ring, in double (relative to its first point).
double signed_area(const Ring& ring);

}  // namespace hatch3d::polygon
