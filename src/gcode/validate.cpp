// SPDX-License-Identifier: GPL-3.0-or-later
// Machine checks: values that no printer has are mistakes in a profile, and would otherwise
// come out as NaN feedrates, divisions by zero or a nozzle driven into the bed.
#include <cmath>
#include <string>

#include "core/error.h"
#include "internal/emit.h"

namespace hatch3d::gcode {

std::array<double, 2> model_origin_on_bed(double width, double depth, bool centred, double object_x, double object_y) {
  return {(centred ? 0 : width / 2) + object_x, (centred ? 0 : depth / 2) + object_y};
}

namespace {

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

void require(bool ok, const std::string& name, const std::string& reason) {
  if (!ok) throw InputError(name, reason);
}

}  // namespace

void validate(const Machine& m) {
  settings_table().check(m);  // every number within its setting's range
  require(in(m.origin_x, -10000, 10000), "machine.origin_x", "must lie in [-10000, 10000] mm");
  require(in(m.origin_y, -10000, 10000), "machine.origin_y", "must lie in [-10000, 10000] mm");
  require(!m.extruders.empty(), "machine.extruders", "the machine needs at least one extruder");
  require(m.extruders.size() <= 16, "machine.extruders", "at most 16 extruders");
  for (std::size_t i = 0; i < m.extruders.size(); ++i) extruder_settings_table(static_cast<int>(i)).check(m.extruders[i]);
  (void)thumbnail_sizes(m.thumbnails);
  // An unknown {placeholder} in the start, end or tool-change code is a mistake in the profile: found here,
  // before any layer is planned, not when the file is finished.
  detail::BodyInfo any;
  any.used.assign(m.extruders.size(), true);
  (void)detail::start_code(m, any);
  (void)detail::end_code(m, any);
  if (m.extruders.size() > 1) (void)detail::tool_change_code(m, any, detail::ToolChange{0, 1, 1, 0.2, 210, 175});
}

}  // namespace hatch3d::gcode
