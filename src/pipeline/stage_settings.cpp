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

namespace hatch3d::pipeline {
namespace {

using settings::Settings;

// Numbers in messages as settings write them ("0.4", not "0.400000").
std::string num(double v) { return settings::format_number(v); }

// The origin to name for a problem between several settings: the first one that was changed
// from its default (that is what the user did), else the first key.
std::string blame(const Settings& s, std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    if (s.origins().count(key)) return s.origin(key);
  }
  return *keys.begin();
}

std::string extruder_key(int index, const std::string& name) { return "extruder" + std::to_string(index) + "." + name; }

struct BedRange {
  double min_x, max_x, min_y, max_y;
};

BedRange bed_range(const Settings& s) {
  const double w = s.number("machine_width"), d = s.number("machine_depth");
  if (s.flag("machine_origin_at_center")) return {-w / 2, w / 2, -d / 2, d / 2};
  return {0, w, 0, d};
}

gcode::Extruder extruder(const Settings& s, int index) {
  const auto k = [index](const char* name) { return extruder_key(index, name); };
  gcode::Extruder e;
  e.nozzle_diameter = s.number(k("nozzle_diameter"));
  e.filament_diameter = s.number(k("filament_diameter"));
  e.print_temperature = s.number(k("print_temperature"));
  e.initial_temperature = s.number(k("initial_temperature"));
  e.standby_temperature = s.number(k("standby_temperature"));
  e.heat_up_rate = s.number(k("heat_up_rate"));
  e.offset_x = s.number(k("offset_x"));
  e.offset_y = s.number(k("offset_y"));
  e.retraction_distance = s.number(k("retraction_distance"));
  e.retraction_speed = s.number(k("retraction_speed"));
  e.tool_change_retraction = s.number(k("tool_change_retraction"));
  e.prime_after_change = s.number(k("prime_after_change"));
  e.material = s.text(k("material"));
  e.name = s.text(k("name"));
  return e;
}

}  // namespace

slice::SliceOptions slice_options(const Settings& s) {
  slice::SliceOptions o;
  o.layer_height = s.number("layer_height");
  o.first_layer_height = s.number_or_auto("first_layer_height").value_or(o.layer_height);
  o.plane_position = s.number("plane_position");
  o.max_gap_mm = s.number("max_gap");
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
  hatch::HatchSettings h;
  h.sampling_mm = s.number("sampling");
  h.static_offset_mm = s.number("static_offset");
  h.sag_ratio = s.number("sag_ratio");
  h.sag_table = s.pairs("sag_table");
  h.diagonal_weight = s.number("diagonal_weight");
  h.max_slope_deg = s.number("max_slope");
  h.bevel_ratio = s.number("bevel_ratio");
  h.even_layers_black = s.text("first_layer_colour") == "black";
  h.vertical = s.flag("vertical_hatching");
  h.diagonal = s.flag("diagonal_hatching");
  h.blend = s.text("hatch_blend") == "sum" ? hatch::Blend::sum : hatch::Blend::seen;
  if (const auto view = s.direction("view_direction")) {
    h.view_azimuth_deg = (*view)[0];
    h.view_elevation_deg = (*view)[1];
  }
  return s.flag("hatching") ? h : hatch::without_hatching(h);
}

texture::ToneOptions tone_options(const Settings& s) {
  texture::ToneOptions t;
  const std::string& source = s.text("tone_source");
  using texture::ToneSource;
  t.source = source == "luminance" ? ToneSource::luminance
             : source == "red"     ? ToneSource::red
             : source == "green"   ? ToneSource::green
             : source == "blue"    ? ToneSource::blue
             : source == "alpha"   ? ToneSource::alpha
                                   : ToneSource::lightness;
  t.default_grey = s.number("default_grey");
  return t;
}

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

tone::ToneSettings tone_settings(const Settings& s, texture::ToneSource source) {
  tone::ToneSettings t;
  t.model = tone::parse_tone_model(s.text("tone_model"), s.origin("tone_model"));
  t.range = tone::parse_tone_range(s.text("tone_range"), s.origin("tone_range"));
  const Filaments f = filaments(s);
  t.dark = f.dark;
  t.light = f.light;
  t.source = source;
  return t;
}

gcode::Machine machine(const Settings& s) {
  gcode::Machine m;
  m.flavour = s.text("gcode_flavour") == "griffin" ? gcode::Flavour::griffin : gcode::Flavour::marlin;
  m.name = s.text("machine_name");
  m.width = s.number("machine_width");
  m.depth = s.number("machine_depth");
  m.height = s.number("machine_height");
  const bool centred = s.flag("machine_origin_at_center");
  const double object_x = s.number("object_x"), object_y = s.number("object_y");
  if (std::abs(object_x) > m.width / 2) {
    throw InputError(blame(s, {"object_x", "machine_width"}),
                     "object_x " + num(object_x) + " mm puts the object's centre off the " + num(m.width) + " mm wide bed");
  }
  if (std::abs(object_y) > m.depth / 2) {
    throw InputError(blame(s, {"object_y", "machine_depth"}),
                     "object_y " + num(object_y) + " mm puts the object's centre off the " + num(m.depth) + " mm deep bed");
  }
  const std::array<double, 2> origin = gcode::model_origin_on_bed(m.width, m.depth, centred, object_x, object_y);
  m.origin_x = origin[0];
  m.origin_y = origin[1];
  m.origin_at_center = centred;
  m.acceleration = s.number("acceleration");
  m.jerk = s.number("jerk");
  m.max_speed_xy = s.number("max_speed_xy");
  m.max_speed_z = s.number("max_speed_z");
  m.max_speed_e = s.number("max_speed_e");
  m.travel_speed = s.number("travel_speed");
  m.z_speed = s.number("z_speed");
  m.z_hop = s.number("z_hop");
  m.min_travel_for_retraction = s.number("min_travel_for_retraction");
  m.relative_e = s.flag("relative_extrusion");
  m.apply_nozzle_offsets = s.flag("apply_nozzle_offsets");
  m.bed_temperature = s.number("bed_temperature");
  m.fan_speed = s.number("fan_speed") / 100.0;
  m.fan_layer = s.integer("fan_layer");
  m.start_code = s.text("start_gcode");
  m.end_code = s.text("end_gcode");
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
  toolpath::ToolpathSettings t;
  t.line_width = s.number("line_width");
  t.wall_count = s.integer("wall_count");
  t.outer_wall_speed = s.number("outer_wall_speed");
  t.inner_wall_speed = s.number("inner_wall_speed");
  t.skin_speed = s.number("skin_speed");
  t.infill_speed = s.number("infill_speed");
  t.first_layer_speed = s.number("first_layer_speed");
  t.top_skin_thickness = s.number("top_skin_thickness");
  t.bottom_skin_thickness = s.number("bottom_skin_thickness");
  t.skin_angle_deg = s.number("skin_angle");
  t.horizontal_hatching = s.flag("horizontal_hatching");
  t.hatch_line_distance = s.number("hatch_line_distance");
  t.hatch_sampling = s.number("hatch_sampling");
  t.hatch_flow = s.number("hatch_flow");
  t.min_speed = s.number("min_speed");
  t.max_speed = s.number("max_speed");
  t.dense_under_hatched_skin = s.flag("dense_under_hatched_skin");
  t.infill_density = s.number("infill_density") / 100.0;
  t.infill_pattern = s.text("infill_pattern") == "grid" ? toolpath::InfillPattern::grid : toolpath::InfillPattern::lines;
  t.infill_angle_deg = s.number("infill_angle");
  t.connect_infill = s.flag("connect_infill");
  t.combing = s.flag("combing");
  t.prime_tower = s.flag("prime_tower");
  t.prime_tower_size = s.number("prime_tower_size");
  t.prime_tower_density = s.number("prime_tower_density") / 100.0;
  t.ooze_shield = s.flag("ooze_shield");
  t.ooze_shield_distance = s.number("ooze_shield_distance");
  t.ooze_shield_angle_deg = s.number("ooze_shield_angle");
  t.skirt_loops = s.integer("skirt_loops");
  t.skirt_distance = s.number("skirt_distance");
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
