// SPDX-License-Identifier: GPL-3.0-or-later
// Private to the polygon stage: the resolution of rings that are each known to be simple.
#pragma once
#include <vector>

#include "polygon/polygon.h"

namespace hatch3d::polygon::detail {

// resolve_winding_at_least (polygon.h) of rings that are each simple, as the rings of resolved
// region sets are (the Boolean operations' inputs): no ring is checked against itself, every
// pair of rings is, so the meetings found, and the output, are exactly the full resolution's.
// Exact arithmetic; a ring that is not simple gives an undefined (but finite) answer.
std::vector<Ring> resolve_simple_rings(const std::vector<Ring>& rings, int min_winding);

}  // namespace hatch3d::polygon::detail
