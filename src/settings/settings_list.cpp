// SPDX-License-Identifier: GPL-3.0-or-later
// The list of every setting: key, type, unit, default, valid range and meaning, in listing
// order. Defaults are the paper's (DESIGN.md, "Paper's experimental settings"); ranges refuse
// values no FDM printer uses (mostly unit mix-ups) but allow every real one.
#include <string>
#include <utility>
#include <vector>

#include "settings/settings.h"

namespace hatch3d::settings {
namespace {

// Appends settings under the current section heading.
class Registry {
 public:
  void section(std::string name) { section_ = std::move(name); }

  void number(std::string key, std::string unit, std::string def, double min, double max, std::string meaning) {
    add(std::move(key), Type::number, std::move(unit), std::move(def), min, max, std::move(meaning));
  }
  void integer(std::string key, std::string unit, std::string def, double min, double max, std::string meaning) {
    add(std::move(key), Type::integer, std::move(unit), std::move(def), min, max, std::move(meaning));
  }
  void boolean(std::string key, std::string def, std::string meaning) {
    add(std::move(key), Type::boolean, "", std::move(def), 0, 0, std::move(meaning));
  }
  void text(std::string key, std::string def, std::string meaning) {
    add(std::move(key), Type::text, "", std::move(def), 0, 0, std::move(meaning));
  }
  void choice(std::string key, std::vector<std::string> choices, std::string meaning) {
    const std::string def = choices.front();  // the first choice is the default
    add(std::move(key), Type::choice, "", def, 0, 0, std::move(meaning));
    list_.back().choices = std::move(choices);
  }
  // Text that is "auto" or a number in [min, max].
  void number_or_auto(std::string key, std::string unit, double min, double max, std::string meaning,
                      std::string word = "auto") {
    add(std::move(key), Type::text, std::move(unit), word, min, max, std::move(meaning));
    list_.back().or_auto = true;
    list_.back().auto_word = std::move(word);
  }
  // Text holding "normal", an elevation or "AZ,EL".
  void direction(std::string key, std::string def, std::string meaning) {
    add(std::move(key), Type::text, "deg", std::move(def), 0, 0, std::move(meaning));
    list_.back().direction = true;
  }
  // Text holding an sRGB colour "#rrggbb".
  void colour(std::string key, std::string def, std::string meaning) {
    add(std::move(key), Type::text, "", std::move(def), 0, 0, std::move(meaning));
    list_.back().colour = true;
  }
  // Text holding "a:b,c:d,..." pairs.
  void pairs(std::string key, std::string unit, std::string meaning) {
    add(std::move(key), Type::text, std::move(unit), "", 0, 0, std::move(meaning));
    list_.back().pairs = true;
  }

  std::vector<SettingInfo> take() { return std::move(list_); }

 private:
  void add(std::string key, Type type, std::string unit, std::string def, double min, double max,
           std::string meaning) {
    SettingInfo info;
    info.key = std::move(key);
    info.type = type;
    info.unit = std::move(unit);
    info.default_value = std::move(def);
    info.meaning = std::move(meaning);
    info.min = min;
    info.max = max;
    info.section = section_;
    list_.push_back(std::move(info));
  }

  std::string section_;
  std::vector<SettingInfo> list_;
};

void add_extruder(Registry& r, int index, const std::string& material, const std::string& colour) {
  const std::string p = "extruder" + std::to_string(index) + ".";
  r.section("extruder " + std::to_string(index));
  r.number(p + "nozzle_diameter", "mm", "0.4", 0.05, 3, "diameter of this nozzle's opening");
  r.number(p + "filament_diameter", "mm", "1.75", 0.5, 5, "diameter of the filament fed to this extruder (1.75 or 2.85)");
  r.number(p + "print_temperature", "C", "210", 0, 450, "nozzle temperature while this extruder prints");
  r.number(p + "initial_temperature", "C", "210", 0, 450, "nozzle temperature for the first layer this extruder prints");
  r.number(p + "standby_temperature", "C", "175", 0, 450, "nozzle temperature while the other extruder prints");
  r.number(p + "heat_up_rate", "C/s", "1.4", 0.01, 100, "how fast the nozzle heats: when to start heating before a tool change");
  r.number(p + "offset_x", "mm", "0", -200, 200, "X offset of this nozzle from extruder 0's nozzle");
  r.number(p + "offset_y", "mm", "0", -200, 200, "Y offset of this nozzle from extruder 0's nozzle");
  r.number(p + "retraction_distance", "mm", "6.5", 0, 50, "filament pulled back before a travel that leaves the part");
  r.number(p + "retraction_speed", "mm/s", "25", 0.1, 500, "filament speed of retraction and of the prime after it");
  r.number(p + "tool_change_retraction", "mm", "16", 0, 100, "filament pulled back before this extruder is parked at a tool change");
  r.number(p + "prime_after_change", "mm", "0", 0, 100, "extra filament pushed when this extruder takes over after a tool change");
  r.text(p + "material", material, "the material loaded (for the G-code header)");
  r.colour(p + "colour", colour,
           "sRGB colour of this filament as seen (#rrggbb): the darker of the two prints the black layers, the "
           "lighter the white ones, and the tone model mixes their luminance");
  r.text(p + "name", "", "the nozzle or print core's name, e.g. \"AA 0.4\" (for the G-code header)");
}

std::vector<SettingInfo> make_list() {
  Registry r;
  r.section("mesh & slicing");
  r.number("layer_height", "mm", "0.1", 0.01, 2, "thickness of every layer after the first (h)");
  r.number_or_auto("first_layer_height", "mm", 0.01, 2, "thickness of the first layer (auto: the layer height)");
  r.number("plane_position", "", "0.5", 0, 1, "where each layer is sliced: 0 its bottom, 1 its top");
  r.number("max_gap", "mm", "0.5", 0, 10, "open outlines whose ends lie closer than this are closed");
  r.choice("tone_source", {"lightness", "luminance", "red", "green", "blue", "alpha"},
           "what of the texture's colour becomes the grey tone");
  r.number("default_grey", "", "0.5", 0, 1, "tone of faces with neither texture, vertex colour nor material colour");

  r.section("tone");
  r.choice("tone_model", {"luminance", "paper"},
           "luminance: the white share that shows the target when the eye mixes the filaments' light (Murray-Davies); "
           "paper: the tone itself is the white share, as in the paper");
  r.choice("tone_range", {"filaments", "clip"},
           "how the texture's L* 0..100 maps into what the filaments show: filaments scales it linearly between their "
           "L*, clip keeps it and clips");

  r.section("hatching");
  r.boolean("hatching", "true", "vary the outline offsets by tone (false: outlines at the slice outline, no offsets)");
  r.number("sampling", "mm", "0.1", 0.001, 10, "distance between samples along the outlines");
  r.number("static_offset", "mm", "0.1", -2, 2, "constant outward offset of every outline (C)");
  r.number("sag_ratio", "", "1.6", 0, 20,
           "the material's sag model A: an overhang of A x s mm sags s mm; vertical hatching's largest offset is "
           "a = A h / 2 for a layer h thick (1.6: 0.08 mm at 0.1 mm)");
  r.pairs("sag_table", "mm", "measured sag model \"z:overhang,...\" with z increasing (empty: linear, from sag_ratio)");
  r.number("diagonal_weight", "", "0.95", 0, 2, "hatch_blend sum: weight of diagonal hatching (eq. 2) added to vertical hatching (k)");
  r.number("max_slope", "deg", "80", 1, 89, "surfaces flatter than this from vertical get this slope's offset (theta_max)");
  r.number("bevel_ratio", "", "1.1", 1.01, 10, "outward corners moving more than this times their neighbours' offsets are bevelled (b)");
  r.choice("hatch_blend", {"seen", "sum"},
           "seen: one offset from what the eye sees of each layer's top band and side from view_direction (sag "
           "included); sum: the paper's eq. 1 + diagonal_weight x eq. 2");
  r.direction("view_direction", "normal",
              "hatch_blend seen: where the print is made to be seen from: normal (each surface square on), an "
              "elevation EL (0 level with it, 90 from above, -90 from below; every side faced), or AZ,EL as preview "
              "--view gives it, or one of its names (one view: iso is 45,35.264)");
  r.boolean("vertical_hatching", "true", "use eq. 1: offsets from the sag of overhanging beads (sides of layers); seen: rely on the sag");
  r.boolean("diagonal_hatching", "true", "use eq. 2: offsets scaled by the slope (sloped surfaces); seen: rely on the layers' top bands");
  r.choice("first_layer_colour", {"black", "white"}, "colour of the first layer; layers alternate from it");

  r.section("walls & skin");
  r.number("line_width", "mm", "0.35", 0.05, 5, "width of walls, skin and infill lines");
  r.integer("wall_count", "", "2", 1, 20, "walls per layer, the outer one along the hatched outline");
  r.number("outer_wall_speed", "mm/s", "15", 1, 1000, "speed of the outer wall, the one that shows the tone");
  r.number("inner_wall_speed", "mm/s", "25", 1, 1000, "speed of the inner walls");
  r.number("skin_speed", "mm/s", "25", 1, 1000, "speed of top and bottom skin lines (not horizontally hatched ones)");
  r.number("infill_speed", "mm/s", "40", 1, 1000, "speed of sparse infill");
  r.number("first_layer_speed", "mm/s", "15", 1, 1000, "highest speed of anything on the first layer");
  r.number("top_skin_thickness", "mm", "0.6", 0, 20, "solid layers under top surfaces");
  r.number("bottom_skin_thickness", "mm", "0.6", 0, 20, "solid layers over bottom surfaces");
  r.number("skin_angle", "deg", "45", -180, 180, "direction of skin lines; alternate layers use minus this");

  r.section("horizontal hatching");
  r.boolean("horizontal_hatching", "true", "modulate the outermost skin's line width by tone at constant flow (eq. 4-5)");
  r.number("hatch_line_distance", "mm", "0.7", 0.05, 10, "distance between horizontal hatching lines (d)");
  r.number("hatch_sampling", "mm", "0.4", 0.01, 10, "texture sampling distance along a hatching line (s_h)");
  r.number("hatch_flow", "mm^3/s", "0.875", 0.01, 100, "constant flow of hatching lines; speed = flow / bead area (c)");
  r.number("min_speed", "mm/s", "5", 0.1, 1000, "slowest speed of a hatching line (wide beads are clamped here)");
  r.number("max_speed", "mm/s", "150", 0.1, 1000, "fastest speed of a hatching line (thin beads are clamped here)");
  r.boolean("dense_under_hatched_skin", "true", "print the layer under a hatched skin as dense skin, to carry the gaps");

  r.section("infill");
  r.number("infill_density", "%", "10", 0, 100, "share of the inside filled with sparse infill lines");
  r.choice("infill_pattern", {"lines", "grid"}, "lines: one direction, alternating by layer; grid: both every layer");
  r.number("infill_angle", "deg", "45", -180, 180, "direction of infill lines");
  r.boolean("connect_infill", "true", "join neighbouring infill lines where the join lies inside");

  r.section("travel");
  r.boolean("combing", "true", "travel inside the part where possible, without retracting");
  r.number("travel_speed", "mm/s", "150", 1, 1000, "speed of moves without extrusion");
  r.number("z_hop", "mm", "0", 0, 10, "lift on retracted travels (0: none)");
  r.number("min_travel_for_retraction", "mm", "1.5", 0, 100, "travels shorter than this never retract");
  r.boolean("relative_extrusion", "false", "relative E (M83, E reset every layer) instead of absolute E (M82)");

  r.section("prime tower & skirt");
  r.boolean("prime_tower", "true", "print a tower with each layer's tool first, so it is primed before the part");
  r.number_or_auto("prime_tower_x", "mm", -1000, 1000,
                   "X of the tower's centre on the bed (auto: 25 mm inside the bed's back-right corner)");
  r.number_or_auto("prime_tower_y", "mm", -1000, 1000,
                   "Y of the tower's centre on the bed (auto: 25 mm inside the bed's back-right corner)");
  r.number("prime_tower_size", "mm", "15", 1, 100, "side of the square tower");
  r.number("prime_tower_density", "%", "20", 1, 100, "share of the tower's half-width filled with concentric loops, from the outside in");
  r.boolean("ooze_shield", "false", "print one wall around the part on every layer, with that layer's tool, to catch what the idle nozzle oozes");
  r.number("ooze_shield_distance", "mm", "2", 0.1, 50, "distance of the ooze shield from the convex hull of each layer's outlines");
  r.number("ooze_shield_angle", "deg", "60", 0, 89, "steepest lean of the ooze shield's wall from vertical (it follows the part inward above its widest layer)");
  r.integer("skirt_loops", "", "1", 0, 20, "loops around the first layer's parts and tower (0: no skirt)");
  r.number("skirt_distance", "mm", "3", 0, 50, "distance of the skirt from the parts");

  r.section("machine");
  r.text("machine_name", "generic dual-extruder Marlin", "the printer's name (for the G-code header)");
  r.choice("gcode_flavour", {"marlin", "griffin"}, "G-code dialect: marlin (RepRap/Marlin) or griffin (Ultimaker 3/S5)");
  r.number("machine_width", "mm", "220", 10, 2000, "build plate size in X");
  r.number("machine_depth", "mm", "220", 10, 2000, "build plate size in Y");
  r.number("machine_height", "mm", "250", 10, 2000, "build height in Z");
  r.boolean("machine_origin_at_center", "false", "the bed's (0, 0) is its centre (false: its front-left corner)");
  r.number("object_x", "mm", "0", -1000, 1000, "X of the object's centre relative to the bed's centre");
  r.number("object_y", "mm", "0", -1000, 1000, "Y of the object's centre relative to the bed's centre");
  r.number("acceleration", "mm/s^2", "3000", 1, 100000, "acceleration of printing and travel moves (for the time estimate)");
  r.number("jerk", "mm/s", "20", 0, 1000, "largest instant speed change at a corner (classic jerk)");
  r.number("max_speed_xy", "mm/s", "300", 1, 2000, "fastest X/Y speed the machine allows");
  r.number("max_speed_z", "mm/s", "40", 0.1, 1000, "fastest Z speed the machine allows");
  r.number("max_speed_e", "mm/s", "45", 0.1, 1000, "fastest filament speed the machine allows");
  r.number("z_speed", "mm/s", "10", 0.1, 1000, "speed of layer changes and z hops");
  r.boolean("apply_nozzle_offsets", "true", "shift each tool's coordinates by its nozzle offset (false: the firmware does)");
  r.number("bed_temperature", "C", "60", 0, 150, "build plate temperature (0: not heated)");
  r.number("fan_speed", "%", "100", 0, 100, "part cooling fan from fan_layer on");
  r.integer("fan_layer", "", "1", 0, 100000, "first layer (from 0) with the fan on");
  r.text("start_gcode", "", "G-code run before the print, with {placeholders} (empty: the flavour's default)");
  r.text("end_gcode", "", "G-code run after the print, with {placeholders} (empty: the flavour's default)");

  add_extruder(r, 0, "black PLA", "#333333");
  add_extruder(r, 1, "white PLA", "#f0f0eb");
  return r.take();
}

}  // namespace

const std::vector<SettingInfo>& all_settings() {
  static const std::vector<SettingInfo> list = make_list();
  return list;
}

}  // namespace hatch3d::settings
