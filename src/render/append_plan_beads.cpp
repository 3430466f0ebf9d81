// SPDX-License-Identifier: GPL-3.0-or-later
// Input: one toolpath::LayerPlan. Output: its extruding segments as beads, appended.
#include "render/render.h"

namespace hatch3d::render {

// The plans are in the model's frame already (the G-code stage adds the machine transform), so
// this is what the G-code would say before it rounds coordinates to 1 um and E to 1e-5 mm.
void append_plan_beads(const toolpath::LayerPlan& plan, std::vector<Bead>& beads, bool (*keep)(toolpath::Feature)) {
  if (!(plan.height > 0)) return;
  for (const toolpath::Path& path : plan.paths) {
    if (keep && !keep(path.feature)) continue;
    const std::size_t n = path.segment_count();
    if (n == 0 || path.width.size() < n) continue;
    // The ooze shield is drawn as the skirt is: beside the part, shown with --show-tower.
    const bool beside = path.feature == toolpath::Feature::skirt || path.feature == toolpath::Feature::ooze_shield;
    const BeadRole role = path.feature == toolpath::Feature::prime_tower ? BeadRole::prime_tower
                          : beside                                        ? BeadRole::skirt
                                                                          : BeadRole::part;
    for (std::size_t k = 0; k < n; ++k) {
      if (!(path.width[k] > 0)) continue;
      const toolpath::Vec2& a = path.points[k];
      const toolpath::Vec2& b = path.points[(k + 1) % path.points.size()];
      if (a == b) continue;
      Bead bead;
      bead.from = {a[0], a[1], plan.z};
      bead.to = {b[0], b[1], plan.z};
      bead.width = path.width[k];
      bead.height = plan.height;
      bead.tool = plan.extruder;
      bead.role = role;
      beads.push_back(bead);
    }
  }
}

}  // namespace hatch3d::render
