// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to the toolpath stage: a combed travel, routed along the boundary of one region.
#pragma once
#include <optional>
#include <vector>

#include "geometry_boundary_index.h"

namespace hatch3d::toolpath::geometry {

// A travel from -> to inside region `region` of the index (both ends in it). Straight when that
// lies in the closed region (it only touches the boundary). Otherwise, where the straight
// line first meets a ring of the region it follows that ring, the shorter way round, to where
// the line last meets that ring, then carries on straight; and so for the next ring. Every leg
// is then checked to lie in the closed regions, and the route to be at most
// 3 x |to - from| + 10 mm. Returns the waypoints between from and to (empty: go straight), or
// nothing when no such route is found (the caller retracts).
std::optional<std::vector<Vec2>> comb_route(const BoundaryIndex& boundary, int region, const Vec2& from,
                                            const Vec2& to);

}  // namespace hatch3d::toolpath::geometry
