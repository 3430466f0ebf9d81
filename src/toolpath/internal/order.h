// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to the toolpath stage: line joining and travel ordering.
#pragma once
#include <array>
#include <vector>

#include "geometry_boundary_index.h"
#include "toolpath/toolpath.h"

namespace hatch3d::toolpath {

// Joins clipped segments (clip_lines' output for one region set, in its order) into zig-zag
// polylines: the end of one line is joined to the nearer end of a neighbouring line when the
// joining segment is at most max_join long and crosses no boundary of the regions.
// Input: segments, the regions they were clipped to, max_join (mm). Output: polylines (>= 2 points).
std::vector<std::vector<Vec2>> connect_lines(const std::vector<std::array<Vec2, 2>>& segments,
                                             const std::vector<polygon::Region>& regions, double max_join);

struct TravelSettings {
  bool combing = true;  // route travels inside the part instead of retracting, where possible
};

// Orders `paths` to shorten travel (nearest neighbour from `start`; a closed path may begin at
// any of its vertices, rotated with its widths and speeds; an open path may be reversed) and
// sets each path's retract / travel_via for the travel that reaches it: a straight travel that
// crosses no boundary of `part` needs nothing; with combing, one that would cross is routed
// along the part's boundaries (travel_via) when both ends lie in the same region; otherwise
// it retracts. Paths in `fixed_first` count are kept first and in order (the prime tower).
// Returns the end point of the last path (or start if there are none).
Vec2 order_paths(std::vector<Path>& paths, std::size_t fixed_first, const Vec2& start,
                 const std::vector<polygon::Region>& part, const TravelSettings& settings);
// The same against the part's boundary index, built once for several calls.
Vec2 order_paths(std::vector<Path>& paths, std::size_t fixed_first, const Vec2& start,
                 const geometry::BoundaryIndex& part, const TravelSettings& settings);

}  // namespace hatch3d::toolpath
