// SPDX-License-Identifier: GPL-3.0-or-later
// Machine checks: values that no printer has are mistakes in a profile, and would otherwise
// come out as NaN feedrates, divisions by zero or a nozzle driven into the bed.
#include <cmath>
#include <string>

#include "core/error.h"
#include "gcode/emit.h"

namespace hatch3d::gcode {

std::array<double, 2> model_origin_on_bed(double width, double depth, bool centred, double object_x, double object_y) {
  return {(centred ? 0 : width / 2) + object_x, (centred ? 0 : depth / 2) + object_y};
}

namespace {

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }
bool positive(double v, double hi) { return std::isfinite(v) && v > 0 && v <= hi; }
// Feedrates are printed in 0.1 mm/min: anything slower would print as F0.
bool speed(double v) { return in(v, detail::kMinSpeed, 10000); }

void require(bool ok, const std::string& name, const std::string& reason) {
  if (!ok) throw InputError(name, reason);
}

}  // namespace

void validate(const Machine& m) {
  require(positive(m.width, 10000), "machine.width", "must lie in (0, 10000] mm");
  require(positive(m.depth, 10000), "machine.depth", "must lie in (0, 10000] mm");
  require(positive(m.height, 10000), "machine.height", "must lie in (0, 10000] mm");
  require(in(m.origin_x, -10000, 10000), "machine.origin_x", "must lie in [-10000, 10000] mm");
  require(in(m.origin_y, -10000, 10000), "machine.origin_y", "must lie in [-10000, 10000] mm");
  require(positive(m.acceleration, 1e6), "machine.acceleration", "must lie in (0, 1e6] mm/s^2");
  require(in(m.jerk, 0, 1000), "machine.jerk", "must lie in [0, 1000] mm/s");
  require(speed(m.max_speed_xy), "machine.max_speed_xy", "must lie in [0.01, 10000] mm/s");
  require(speed(m.max_speed_z), "machine.max_speed_z", "must lie in [0.01, 10000] mm/s");
  require(speed(m.max_speed_e), "machine.max_speed_e", "must lie in [0.01, 10000] mm/s");
  require(speed(m.travel_speed), "machine.travel_speed", "must lie in [0.01, 10000] mm/s");
  require(speed(m.z_speed), "machine.z_speed", "must lie in [0.01, 10000] mm/s");
  require(in(m.z_hop, 0, 100), "machine.z_hop", "must lie in [0, 100] mm");
  require(in(m.min_travel_for_retraction, 0, 10000), "machine.min_travel_for_retraction", "must lie in [0, 10000] mm");
  require(in(m.bed_temperature, 0, 400), "machine.bed_temperature", "must lie in [0, 400] C");
  require(in(m.fan_speed, 0, 1), "machine.fan_speed", "must lie in [0, 100] %");
  require(m.fan_layer >= 0, "machine.fan_layer", "must not be negative");
  require(!m.extruders.empty(), "machine.extruders", "the machine needs at least one extruder");
  require(m.extruders.size() <= 16, "machine.extruders", "at most 16 extruders");
  for (std::size_t i = 0; i < m.extruders.size(); ++i) {
    const Extruder& x = m.extruders[i];
    const std::string p = "extruder" + std::to_string(i) + ".";
    require(positive(x.nozzle_diameter, 10), p + "nozzle_diameter", "must lie in (0, 10] mm");
    require(positive(x.filament_diameter, 10), p + "filament_diameter", "must lie in (0, 10] mm");
    require(in(x.print_temperature, 0, 400), p + "print_temperature", "must lie in [0, 400] C");
    require(in(x.initial_temperature, 0, 400), p + "initial_temperature", "must lie in [0, 400] C");
    require(in(x.standby_temperature, 0, 400), p + "standby_temperature", "must lie in [0, 400] C");
    require(positive(x.heat_up_rate, 1000), p + "heat_up_rate", "must lie in (0, 1000] C/s");
    require(in(x.offset_x, -1000, 1000), p + "offset_x", "must lie in [-1000, 1000] mm");
    require(in(x.offset_y, -1000, 1000), p + "offset_y", "must lie in [-1000, 1000] mm");
    require(in(x.retraction_distance, 0, 100), p + "retraction_distance", "must lie in [0, 100] mm");
    require(speed(x.retraction_speed), p + "retraction_speed", "must lie in [0.01, 10000] mm/s");
    require(in(x.tool_change_retraction, 0, 200), p + "tool_change_retraction", "must lie in [0, 200] mm");
    require(in(x.prime_after_change, 0, 200), p + "prime_after_change", "must lie in [0, 200] mm");
  }
  // An unknown {placeholder} in the start or end code is a mistake in the profile: found here,
  // before any layer is planned, not when the file is finished.
  detail::BodyInfo any;
  any.used.assign(m.extruders.size(), true);
  (void)detail::start_code(m, any);
  (void)detail::end_code(m, any);
}

}  // namespace hatch3d::gcode
