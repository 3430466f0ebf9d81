// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/hatch: the variable-offset engine on a plain ring of points.
#pragma once
#include "hatch/hatch.h"

namespace hatch3d::hatch {

// displace_loop on a plain ring: segment i runs from points[i] to points[i + 1].
DisplacedLoop displace_ring(const std::vector<Vec2>& points, const OffsetAt& offset, const HatchSettings& settings,
                            DisplaceStats& stats);

}  // namespace hatch3d::hatch
