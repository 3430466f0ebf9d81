// SPDX-License-Identifier: GPL-3.0-or-later
// The machine's and the extruders' settings, declared once (core/setting_table.h).
#include "gcode/gcode.h"

namespace hatch3d::gcode {

const settings::Table<Machine>& settings_table() {
  static const settings::Table<Machine> table = [] {
    using M = Machine;
    settings::Table<M> t;
    t.section("travel");
    t.number("travel_speed", &M::travel_speed, "mm/s", 1, 1000, "speed of moves without extrusion");
    t.number("z_hop", &M::z_hop, "mm", 0, 10, "lift on retracted travels (0: none)");
    t.number("min_travel_for_retraction", &M::min_travel_for_retraction, "mm", 0, 100, "travels shorter than this never retract");
    t.flag("relative_extrusion", &M::relative_e, "relative E (M83, E reset every layer) instead of absolute E (M82)");

    t.section("machine");
    t.text("machine_name", &M::name, "the printer's name (for the G-code header)");
    t.choice("gcode_flavour", &M::flavour,
             {{"marlin", Flavour::marlin}, {"griffin", Flavour::griffin}, {"klipper", Flavour::klipper},
              {"reprapfirmware", Flavour::reprapfirmware}},
             "G-code dialect: marlin (RepRap/Marlin), griffin (Ultimaker 3/S5), klipper (tool changes through the "
             "printer's T<n> macros) or reprapfirmware (Duet: M568 tool temperatures, T<n> with its tool macros)");
    t.choice("gcode_comments", &M::comments,
             {{"auto", Comments::automatic}, {"prusa", Comments::prusa}, {"cura", Comments::cura}},
             "comments for G-code viewers: prusa (;LAYER_CHANGE, ;Z:, ;HEIGHT:, ;WIDTH:, ;TYPE: with PrusaSlicer's role "
             "names: PrusaSlicer's and OrcaSlicer's viewers), cura (;TYPE: with Cura's names) or auto (cura for griffin, "
             "else prusa); ;LAYER:n in both");
    t.number("machine_width", &M::width, "mm", 10, 2000, "build plate size in X");
    t.number("machine_depth", &M::depth, "mm", 10, 2000, "build plate size in Y");
    t.number("machine_height", &M::height, "mm", 10, 2000, "build height in Z");
    t.flag("machine_origin_at_center", &M::origin_at_center, "the bed's (0, 0) is its centre (false: its front-left corner)");
    // Numbers in mm that the pipeline reads with other settings (derived: no Machine field).
    const auto derived_mm = [&t](const std::string& key, const char* default_value, double min, double max, std::string meaning) {
      settings::SettingInfo i;
      i.key = key;
      i.type = settings::Type::number;
      i.unit = "mm";
      i.default_value = default_value;
      i.min = min;
      i.max = max;
      i.meaning = std::move(meaning);
      t.derived(i);
    };
    // The object's place on the bed; the pipeline turns it into origin_x/origin_y (model_origin_on_bed).
    for (const char* axis : {"x", "y"}) {
      derived_mm(std::string("object_") + axis, "0", -1000, 1000,
                 std::string(axis[0] == 'x' ? "X" : "Y") + " of the object's centre relative to the bed's centre");
    }
    // The pipeline arranges several models with it (arrange_parts).
    derived_mm("part_spacing", "10", 0, 500, "gap between the models' boxes when several share the plate (slice A B ...)");
    t.number("acceleration", &M::acceleration, "mm/s^2", 1, 100000, "acceleration of printing and travel moves (for the time estimate)");
    t.number("jerk", &M::jerk, "mm/s", 0, 1000, "largest instant speed change at a corner (classic jerk)");
    t.number("max_speed_xy", &M::max_speed_xy, "mm/s", 1, 2000, "fastest X/Y speed the machine allows");
    t.number("max_speed_z", &M::max_speed_z, "mm/s", 0.1, 1000, "fastest Z speed the machine allows");
    t.number("max_speed_e", &M::max_speed_e, "mm/s", 0.1, 1000, "fastest filament speed the machine allows");
    t.number("z_speed", &M::z_speed, "mm/s", 0.1, 1000, "speed of layer changes and z hops");
    t.flag("apply_nozzle_offsets", &M::apply_nozzle_offsets,
           "shift each tool's coordinates by its nozzle offset (false: the firmware does)");
    t.number("bed_temperature", &M::bed_temperature, "C", 0, 150, "build plate temperature (0: not heated)");
    t.number("fan_speed", &M::fan_speed, "%", 0, 100, "part cooling fan from fan_layer on", 100);
    t.integer("fan_layer", &M::fan_layer, "", 0, 100000, "first layer (from 0) with the fan on");
    t.text("thumbnails", &M::thumbnails,
           "pictures of the print in the header, WxH pixels separated by commas (e.g. 300x300,32x32; empty: none): "
           "the iso view in the filaments' colours, for hosts and printer screens");
    t.text("start_gcode", &M::start_code, "G-code run before the print, with {placeholders} (empty: the flavour's default)");
    t.text("end_gcode", &M::end_code, "G-code run after the print, with {placeholders} (empty: the flavour's default)");
    t.text("tool_change_gcode", &M::tool_change_code,
           "G-code that selects the next tool and sets its temperatures at a tool change, with {previous}, {next}, "
           "{layer}, {z}, {next_temperature}, {previous_standby_temperature} and the start code's placeholders "
           "(empty: the flavour's default; hatch3d still retracts and lifts before it)");
    return t;
  }();
  return table;
}

settings::Table<Extruder> extruder_settings_table(int index) {
  using E = Extruder;
  // The shipped defaults: a dark filament in the first extruder, a light one in the second.
  E defaults;
  defaults.material = index == 0 ? "black PLA" : index == 1 ? "white PLA" : "PLA";
  settings::Table<E> t(defaults, "extruder" + std::to_string(index) + ".");
  t.section("extruder " + std::to_string(index));
  t.number("nozzle_diameter", &E::nozzle_diameter, "mm", 0.05, 3, "diameter of this nozzle's opening");
  t.number("filament_diameter", &E::filament_diameter, "mm", 0.5, 5,
           "diameter of the filament fed to this extruder (1.75 or 2.85)");
  t.number("print_temperature", &E::print_temperature, "C", 0, 450, "nozzle temperature while this extruder prints");
  t.number("initial_temperature", &E::initial_temperature, "C", 0, 450,
           "nozzle temperature for the first layer this extruder prints");
  t.number("standby_temperature", &E::standby_temperature, "C", 0, 450,
           "nozzle temperature while the other extruder prints");
  t.number("heat_up_rate", &E::heat_up_rate, "C/s", 0.01, 100,
           "how fast the nozzle heats: when to start heating before a tool change");
  t.number("offset_x", &E::offset_x, "mm", -200, 200, "X offset of this nozzle from extruder 0's nozzle");
  t.number("offset_y", &E::offset_y, "mm", -200, 200, "Y offset of this nozzle from extruder 0's nozzle");
  t.number("retraction_distance", &E::retraction_distance, "mm", 0, 50,
           "filament pulled back before a travel that leaves the part");
  t.number("retraction_speed", &E::retraction_speed, "mm/s", 0.1, 500,
           "filament speed of retraction and of the prime after it");
  t.number("tool_change_retraction", &E::tool_change_retraction, "mm", 0, 100,
           "filament pulled back before this extruder is parked at a tool change");
  t.number("prime_after_change", &E::prime_after_change, "mm", 0, 100,
           "extra filament pushed when this extruder takes over after a tool change");
  t.text("material", &E::material, "the material loaded (for the G-code header)");
  // The filament's colour: the tone model's (the pipeline finds the darker and the lighter).
  settings::SettingInfo colour;
  colour.key = "colour";
  colour.type = settings::Type::text;
  colour.colour = true;
  colour.default_value = index == 0 ? "#333333" : "#f0f0eb";
  colour.meaning =
      "sRGB colour of this filament as seen (#rrggbb): the darker of the two prints the black layers, the "
      "lighter the white ones, and the tone model mixes their luminance";
  t.derived(colour);
  t.text("name", &E::name, "the nozzle or print core's name, e.g. \"AA 0.4\" (for the G-code header)");
  return t;
}

}  // namespace hatch3d::gcode
