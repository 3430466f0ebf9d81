// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/hatch: the variable-offset engine on a plain ring of points.
#pragma once
#include "hatch/hatch.h"
#include "polygon/polygon.h"

namespace hatch3d::hatch {

// displace_loop on a plain ring: segment i runs from points[i] to points[i + 1].
DisplacedLoop displace_ring(const std::vector<Vec2>& points, const OffsetAt& offset, const HatchSettings& settings,
                            DisplaceStats& stats);

// Resolved rings (simple, non-crossing, inside on the left) into regions: each clockwise ring
// is a hole of the smallest counter-clockwise ring around it.
std::vector<Region> nest_rings(const std::vector<polygon::Ring>& rings);

}  // namespace hatch3d::hatch
