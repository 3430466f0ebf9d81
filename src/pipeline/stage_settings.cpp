// SPDX-License-Identifier: GPL-3.0-or-later
// From settings::Settings to each stage's own settings struct, with the checks that involve
// more than one setting.
#include "pipeline/pipeline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "internal/setting_checks.h"

namespace hatch3d::pipeline {
namespace {

using settings::Settings;

using detail::BedRange;
using detail::bed_range;
using detail::blame;
using detail::extruder_key;
using detail::num;

gcode::Extruder extruder(const Settings& s, int index) { return gcode::extruder_settings_table(index).read(s); }

}  // namespace

slice::SliceOptions slice_options(const Settings& s) {
  const slice::SliceOptions o = slice::settings_table().read(s);
  // Both tools print layers: a layer thicker than a nozzle's opening cannot be pressed flat.
  for (int i = 0; i < 2; ++i) {
    const std::string nozzle_key = extruder_key(i, "nozzle_diameter");
    const double nozzle = s.number(nozzle_key);
    for (const auto& [key, height] : {std::pair<const char*, double>{"layer_height", o.layer_height},
                                      std::pair<const char*, double>{"first_layer_height", o.first_layer_height}}) {
      if (height > nozzle) {
        throw InputError(blame(s, {key, nozzle_key.c_str()}), std::string(key) + " " + num(height) +
                                                                   " mm is thicker than " + nozzle_key + " " +
                                                                   num(nozzle) + " mm");
      }
    }
  }
  return o;
}

hatch::HatchSettings hatch_settings(const Settings& s) {
  hatch::HatchSettings h = hatch::settings_table().read(s);
  // A calibration's measured sag (the sag sweep's) is eq. 1's f, unless a sag_table is set.
  if (!s.origins().count("sag_table")) {
    const tone::Calibration c = calibration(s);
    if (!c.sag_table.empty()) h.sag_table = c.sag_table;
  }
  return s.flag("hatching") ? h : hatch::without_hatching(h);
}

tone::Calibration calibration(const Settings& s) {
  const std::string file = s.text("calibration");
  return file.empty() ? tone::Calibration{} : tone::read_calibration(file);
}

texture::ToneOptions tone_options(const Settings& s) { return texture::settings_table().read(s); }

Filaments filaments(const Settings& s) {
  const colour::Srgb c0 = s.colour("extruder0.colour"), c1 = s.colour("extruder1.colour");
  const std::optional<int> lighter = tone::lighter_of(c0, c1);
  if (!lighter) {
    throw InputError(blame(s, {"extruder1.colour", "extruder0.colour"}),
                     "extruder0.colour " + s.text("extruder0.colour") + " and extruder1.colour " +
                         s.text("extruder1.colour") + " are equally light: hatching needs a darker and a lighter filament");
  }
  Filaments f;
  f.light_extruder = *lighter;
  f.dark_extruder = 1 - *lighter;
  f.dark = f.dark_extruder == 0 ? c0 : c1;
  f.light = f.light_extruder == 0 ? c0 : c1;
  return f;
}

void put_black_on(Settings& s, int extruder, const std::string& origin) {
  if (extruder != 0 && extruder != 1) throw InputError(origin, "the extruder holding black is 0 or 1, not " + std::to_string(extruder));
  if (filaments(s).dark_extruder == extruder) return;
  for (const char* name : {"colour", "material", "print_temperature", "initial_temperature", "standby_temperature"}) {
    const std::string a = extruder_key(0, name), b = extruder_key(1, name);
    const std::string va = s.value_text(a), vb = s.value_text(b);
    s.set(a, vb, origin);
    s.set(b, va, origin);
  }
}

tone::ToneSettings tone_settings(const Settings& s, texture::ToneSource source) {
  tone::ToneSettings t = tone::settings_table().read(s);
  const Filaments f = filaments(s);
  t.dark = f.dark;
  t.light = f.light;
  t.source = source;
  t.calibration = calibration(s);
  return t;
}

gcode::Machine machine(const Settings& s) {
  gcode::Machine m = gcode::settings_table().read(s);
  const double object_x = s.number("object_x"), object_y = s.number("object_y");
  if (std::abs(object_x) > m.width / 2) {
    throw InputError(blame(s, {"object_x", "machine_width"}),
                     "object_x " + num(object_x) + " mm puts the object's centre off the " + num(m.width) + " mm wide bed");
  }
  if (std::abs(object_y) > m.depth / 2) {
    throw InputError(blame(s, {"object_y", "machine_depth"}),
                     "object_y " + num(object_y) + " mm puts the object's centre off the " + num(m.depth) + " mm deep bed");
  }
  const std::array<double, 2> origin = gcode::model_origin_on_bed(m.width, m.depth, m.origin_at_center, object_x, object_y);
  m.origin_x = origin[0];
  m.origin_y = origin[1];
  m.extruders = {extruder(s, 0), extruder(s, 1)};
  return m;
}

std::array<double, 2> prime_tower_on_bed(const Settings& s) {
  // "auto": 25 mm inside the back-right corner, clear of the part (centred) on any bed
  // bigger than the part, and where both shipped printers have free plate.
  constexpr double kInset = 25;
  const BedRange bed = bed_range(s);
  const auto x = s.number_or_auto("prime_tower_x"), y = s.number_or_auto("prime_tower_y");
  return {x ? *x : bed.max_x - kInset, y ? *y : bed.max_y - kInset};
}

toolpath::ToolpathSettings toolpath_settings(const Settings& s, const gcode::Machine& m) {
  toolpath::ToolpathSettings t = toolpath::settings_table().read(s);
  const Filaments f = filaments(s);
  t.black_extruder = f.dark_extruder;
  t.white_extruder = f.light_extruder;
  // A line much narrower than the nozzle is not extruded; much wider, it is not pressed.
  for (int i = 0; i < 2; ++i) {
    const std::string nozzle_key = extruder_key(i, "nozzle_diameter");
    const double nozzle = s.number(nozzle_key);
    if (t.line_width < 0.25 * nozzle || t.line_width > 2 * nozzle) {
      throw InputError(blame(s, {"line_width", nozzle_key.c_str()}),
                       "line_width " + num(t.line_width) + " mm does not suit " + nozzle_key + " " + num(nozzle) +
                           " mm (it must lie within " + num(0.25 * nozzle) + ".." + num(2 * nozzle) + " mm)");
    }
  }
  if (!(t.min_speed < t.max_speed)) {
    throw InputError(blame(s, {"min_speed", "max_speed"}), "min_speed " + num(t.min_speed) +
                                                               " mm/s must be below max_speed " + num(t.max_speed) + " mm/s");
  }

  const std::array<double, 2> tower = prime_tower_on_bed(s);
  if (t.prime_tower) {
    const BedRange bed = bed_range(s);
    const double half = t.prime_tower_size / 2;
    const bool inside_x = tower[0] - half >= bed.min_x && tower[0] + half <= bed.max_x;
    const bool inside_y = tower[1] - half >= bed.min_y && tower[1] + half <= bed.max_y;
    if (!inside_x || !inside_y) {
      const char* axis = inside_x ? "prime_tower_y" : "prime_tower_x";
      std::ostringstream reason;
      reason << "the " << num(t.prime_tower_size) << " mm prime tower centred at (" << num(tower[0]) << ", "
             << num(tower[1]) << ") leaves the bed (x " << num(bed.min_x) << ".." << num(bed.max_x) << ", y "
             << num(bed.min_y) << ".." << num(bed.max_y) << " mm)";
      throw InputError(blame(s, {axis, "prime_tower_size", "machine_width", "machine_depth"}), reason.str());
    }
  }
  // The layers' (0, 0) lies at the machine's origin on the bed.
  t.prime_tower_x = tower[0] - m.origin_x;
  t.prime_tower_y = tower[1] - m.origin_y;
  return t;
}

}  // namespace hatch3d::pipeline
