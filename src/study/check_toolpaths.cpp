// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>

#include "study/study.h"

namespace hatch3d::study {

std::optional<Broken> check_toolpaths(const std::vector<toolpath::LayerPlan>& plans) {
  auto fine = [](const toolpath::Vec2& p) { return std::isfinite(p[0]) && std::isfinite(p[1]); };
  for (const auto& plan : plans) {
    const std::string layer = "layer " + std::to_string(plan.index);
    if (!std::isfinite(plan.z) || !std::isfinite(plan.height)) return Broken{"finite", layer + ": z is not finite"};
    for (std::size_t k = 0; k < plan.paths.size(); ++k) {
      const auto& path = plan.paths[k];
      const std::string name = layer + " path " + std::to_string(k) + " (" + toolpath::feature_name(path.feature) + ")";
      for (const auto& p : path.points)
        if (!fine(p)) return Broken{"finite", name + ": a point is not finite"};
      for (const auto& p : path.travel_via)
        if (!fine(p)) return Broken{"finite", name + ": a travel waypoint is not finite"};
      for (const double w : path.width)
        if (!std::isfinite(w)) return Broken{"finite", name + ": a width is not finite"};
      for (const double v : path.speed)
        if (!std::isfinite(v)) return Broken{"finite", name + ": a speed is not finite"};
    }
  }
  return std::nullopt;
}

}  // namespace hatch3d::study
