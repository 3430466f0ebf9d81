// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to the toolpath stage: what each layer's area is used for.
#pragma once
#include <memory>
#include <vector>

#include "geometry_boundary_index.h"
#include "toolpath/toolpath.h"

namespace hatch3d::toolpath {

using Regions = polygon::Regions;

struct LayerAreas {
  std::vector<Regions> walls;  // per wall, outermost first: the regions whose boundaries are its centre lines
  Regions inner;               // inside the innermost wall: skin and infill go here
  Regions hatched_top;         // outermost top skin (the layer above does not cover it): horizontal hatching
  Regions hatched_bottom;      // outermost bottom skin (the layer below does not cover it)
  Regions skin;                // the rest of the skin: dense lines
  Regions infill;              // sparse infill
  // The boundary index of the layer's outline (its regions), built for the skins' containment
  // tests and kept for travel planning.
  std::shared_ptr<const geometry::BoundaryIndex> outline_index;
};

// Walls by constant insets of each layer's (hatched) outline; skin where the layers within the
// skin thicknesses above or below do not all cover; infill in the rest. In parallel.
// Only layers [begin, end) get areas (the others, context for their skins, stay empty).
std::vector<LayerAreas> layer_areas(const std::vector<hatch::HatchedLayer>& layers, const ToolpathSettings& settings,
                                    std::size_t begin = 0, std::size_t end = static_cast<std::size_t>(-1));

}  // namespace hatch3d::toolpath
