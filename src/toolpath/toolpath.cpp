// SPDX-License-Identifier: GPL-3.0-or-later
// Feature names, the bead cross-section (eq. 5) and settings checks.
#include <cmath>
#include <string>

#include "core/error.h"
#include "toolpath/toolpath.h"

namespace hatch3d::toolpath {

const char* feature_name(Feature feature) {
  switch (feature) {
    case Feature::wall_outer: return "WALL-OUTER";
    case Feature::wall_inner: return "WALL-INNER";
    case Feature::skin: return "SKIN";
    case Feature::fill: return "FILL";
    case Feature::prime_tower: return "PRIME-TOWER";
    case Feature::skirt: return "SKIRT";
  }
  return "UNKNOWN";
}

double bead_area(double width, double height) {
  constexpr double kPi = 3.14159265358979323846;
  if (width >= height) return kPi * 0.25 * height * height + height * (width - height);
  return kPi * 0.25 * width * width;
}

void validate(const ToolpathSettings& s) {
  auto require = [](bool ok, const char* name, const std::string& reason) {
    if (!ok) throw InputError(name, reason);
  };
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  require(in(s.line_width, 0.05, 5), "line_width", "must lie in [0.05, 5] mm");
  require(s.wall_count >= 1 && s.wall_count <= 50, "wall_count", "must lie in [1, 50]");
  for (const auto& [v, name] : {std::pair{s.outer_wall_speed, "outer_wall_speed"}, {s.inner_wall_speed, "inner_wall_speed"},
                                {s.skin_speed, "skin_speed"}, {s.infill_speed, "infill_speed"},
                                {s.first_layer_speed, "first_layer_speed"}, {s.min_speed, "min_speed"},
                                {s.max_speed, "max_speed"}}) {
    require(in(v, 0.1, 1000), name, "must lie in [0.1, 1000] mm/s");
  }
  require(s.min_speed < s.max_speed, "min_speed", "must be below max_speed");
  require(in(s.top_skin_thickness, 0, 100), "top_skin_thickness", "must lie in [0, 100] mm");
  require(in(s.bottom_skin_thickness, 0, 100), "bottom_skin_thickness", "must lie in [0, 100] mm");
  require(in(s.skin_angle_deg, -360, 360), "skin_angle", "must lie in [-360, 360] degrees");
  require(in(s.infill_angle_deg, -360, 360), "infill_angle", "must lie in [-360, 360] degrees");
  require(in(s.hatch_line_distance, 0.05, 10), "hatch_line_distance", "must lie in [0.05, 10] mm");
  require(in(s.hatch_sampling, 0.01, 10), "hatch_sampling", "must lie in [0.01, 10] mm");
  require(in(s.hatch_flow, 0.01, 100), "hatch_flow", "must lie in [0.01, 100] mm^3/s");
  require(in(s.infill_density, 0, 1), "infill_density", "must lie in [0, 100] %");
  require(in(s.prime_tower_size, 1, 200), "prime_tower_size", "must lie in [1, 200] mm");
  require(in(s.prime_tower_density, 0.01, 1), "prime_tower_density", "must lie in [1, 100] %");
  require(std::isfinite(s.prime_tower_x) && std::isfinite(s.prime_tower_y), "prime_tower_x", "must be finite");
  require(in(s.ooze_shield_distance, 0.1, 100), "ooze_shield_distance", "must lie in [0.1, 100] mm");
  require(in(s.ooze_shield_angle_deg, 0, 89), "ooze_shield_angle", "must lie in [0, 89] degrees");
  require(s.skirt_loops >= 0 && s.skirt_loops <= 50, "skirt_loops", "must lie in [0, 50]");
  require(in(s.skirt_distance, 0, 100), "skirt_distance", "must lie in [0, 100] mm");
  require(s.black_extruder >= 0 && s.white_extruder >= 0 && s.black_extruder < 16 && s.white_extruder < 16,
          "black_extruder", "extruder numbers must lie in [0, 15]");
}

}  // namespace hatch3d::toolpath
