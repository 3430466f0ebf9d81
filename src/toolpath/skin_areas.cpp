// SPDX-License-Identifier: GPL-3.0-or-later
// Walls, skins and infill areas per layer. The skin rule is the usual one (a point of a layer is
// skin unless every layer within the skin thickness above, and below, covers it), decided by the
// exact region arithmetic of the hatch stage; horizontal hatching goes on the part the very
// next layer does not cover, which is what is seen from outside.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "toolpath/areas.h"

namespace hatch3d::toolpath {

std::vector<LayerAreas> layer_areas(const std::vector<hatch::HatchedLayer>& layers, const ToolpathSettings& s) {
  const std::size_t n = layers.size();
  std::vector<LayerAreas> areas(n);
  // Constant insets need no sampling along straight pieces: the outline already has a point
  // every sampling distance where it bends.
  hatch::HatchSettings inset;
  inset.sampling_mm = 10;
  const double w = s.line_width;
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    LayerAreas& a = areas[i];
    for (int k = 0; k < s.wall_count; ++k) {
      const Regions& from = k == 0 ? layers[i].regions : a.walls.back();
      Regions wall = hatch::offset_regions(from, k == 0 ? -0.5 * w : -w, inset);
      if (wall.empty()) break;
      a.walls.push_back(std::move(wall));
    }
    // Skin and infill lines end where they overlap the innermost wall by 15 % of a line.
    if (a.walls.size() == static_cast<std::size_t>(s.wall_count)) a.inner = hatch::offset_regions(a.walls.back(), -0.85 * w, inset);
  });

  auto layers_for = [&](double thickness, std::size_t i) {
    const double h = std::max(layers[i].z_top - layers[i].z_bottom, 1e-6);
    std::size_t count = static_cast<std::size_t>(std::ceil(thickness / h - 1e-9));
    if (s.horizontal_hatching && s.dense_under_hatched_skin) count = std::max<std::size_t>(count, 2);
    return count;
  };
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    LayerAreas& a = areas[i];
    if (a.inner.empty()) return;
    // Top: covered by every one of the next `up` layers (none beyond the last layer).
    const std::size_t up = layers_for(s.top_skin_thickness, i), down = layers_for(s.bottom_skin_thickness, i);
    auto cover = [&](std::size_t count, bool above) -> Regions {
      if (count == 0) return a.inner;
      if (above ? i + count >= n : i < count) return {};
      std::vector<const Regions*> sets;
      for (std::size_t j = 1; j <= count; ++j) sets.push_back(&layers[above ? i + j : i - j].regions);
      return hatch::covered_by_all(sets);
    };
    const Regions top_cover = cover(up, true), bottom_cover = cover(down, false);
    Regions solid = hatch::unite_regions(hatch::subtract_regions(a.inner, top_cover),
                                         hatch::subtract_regions(a.inner, bottom_cover));
    if (s.horizontal_hatching) {
      static const Regions none;
      a.hatched_top = hatch::subtract_regions(a.inner, i + 1 < n ? layers[i + 1].regions : none);
      a.hatched_bottom = hatch::subtract_regions(a.inner, i > 0 ? layers[i - 1].regions : none);
      // Where a layer is both a top and a bottom (a one-layer plate), the top is hatched.
      a.hatched_bottom = hatch::subtract_regions(a.hatched_bottom, a.hatched_top);
      solid = hatch::subtract_regions(hatch::subtract_regions(solid, a.hatched_top), a.hatched_bottom);
    }
    a.skin = std::move(solid);
    Regions not_infill = hatch::unite_regions(a.skin, hatch::unite_regions(a.hatched_top, a.hatched_bottom));
    a.infill = hatch::subtract_regions(a.inner, not_infill);
  });
  return areas;
}

}  // namespace hatch3d::toolpath
