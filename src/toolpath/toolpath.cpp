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
    case Feature::ooze_shield: return "OOZE-SHIELD";
    case Feature::top_skin: return "TOP-SKIN";
  }
  return "UNKNOWN";
}

double bead_area(double width, double height) {
  constexpr double kPi = 3.14159265358979323846;
  if (width >= height) return kPi * 0.25 * height * height + height * (width - height);
  return kPi * 0.25 * width * width;
}

void validate(const ToolpathSettings& s) {
  settings_table().check(s);  // every number within its setting's range
  auto require = [](bool ok, const char* name, const std::string& reason) {
    if (!ok) throw InputError(name, reason);
  };
  require(s.min_speed < s.max_speed, "min_speed", "must be below max_speed");
  require(std::isfinite(s.prime_tower_x) && std::isfinite(s.prime_tower_y), "prime_tower_x", "must be finite");
  require(s.black_extruder >= 0 && s.white_extruder >= 0 && s.black_extruder < 16 && s.white_extruder < 16,
          "black_extruder", "extruder numbers must lie in [0, 15]");
}

}  // namespace hatch3d::toolpath
