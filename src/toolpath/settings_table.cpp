// SPDX-License-Identifier: GPL-3.0-or-later
// The toolpath stage's settings, declared once (core/setting_table.h).
#include "toolpath/toolpath.h"

namespace hatch3d::toolpath {

const settings::Table<ToolpathSettings>& settings_table() {
  static const settings::Table<ToolpathSettings> table = [] {
    using S = ToolpathSettings;
    settings::Table<S> t;
    t.section("walls & skin");
    t.number("line_width", &S::line_width, "mm", 0.05, 5, "width of walls, skin and infill lines");
    t.integer("wall_count", &S::wall_count, "", 1, 20, "walls per layer, the outer one along the hatched outline");
    t.number("outer_wall_speed", &S::outer_wall_speed, "mm/s", 1, 1000, "speed of the outer wall, the one that shows the tone");
    t.number("inner_wall_speed", &S::inner_wall_speed, "mm/s", 1, 1000, "speed of the inner walls");
    t.number("skin_speed", &S::skin_speed, "mm/s", 1, 1000, "speed of top and bottom skin lines (not horizontally hatched ones)");
    t.number("infill_speed", &S::infill_speed, "mm/s", 1, 1000, "speed of sparse infill");
    t.number("first_layer_speed", &S::first_layer_speed, "mm/s", 1, 1000, "highest speed of anything on the first layer");
    t.number("top_skin_thickness", &S::top_skin_thickness, "mm", 0, 20, "solid layers under top surfaces");
    t.number("bottom_skin_thickness", &S::bottom_skin_thickness, "mm", 0, 20, "solid layers over bottom surfaces");
    t.number("skin_angle", &S::skin_angle_deg, "deg", -180, 180, "direction of skin lines; alternate layers use minus this");

    t.section("horizontal hatching");
    t.flag("horizontal_hatching", &S::horizontal_hatching,
           "modulate the outermost skin's line width by tone at constant flow (eq. 4-5)");
    t.number("hatch_line_distance", &S::hatch_line_distance, "mm", 0.05, 10, "distance between horizontal hatching lines (d)");
    t.number("hatch_sampling", &S::hatch_sampling, "mm", 0.01, 10, "texture sampling distance along a hatching line (s_h)");
    t.number("hatch_flow", &S::hatch_flow, "mm^3/s", 0.01, 100, "constant flow of hatching lines; speed = flow / bead area (c)");
    t.number("min_speed", &S::min_speed, "mm/s", 0.1, 1000, "slowest speed of a hatching line (wide beads are clamped here)");
    t.number("max_speed", &S::max_speed, "mm/s", 0.1, 1000, "fastest speed of a hatching line (thin beads are clamped here)");
    t.flag("dense_under_hatched_skin", &S::dense_under_hatched_skin,
           "print the layer under a hatched skin as dense skin, to carry the gaps");

    t.section("infill");
    t.number("infill_density", &S::infill_density, "%", 0, 100, "share of the inside filled with sparse infill lines", 100);
    t.choice("infill_pattern", &S::infill_pattern, {{"lines", InfillPattern::lines}, {"grid", InfillPattern::grid}},
             "lines: one direction, alternating by layer; grid: both every layer");
    t.number("infill_angle", &S::infill_angle_deg, "deg", -180, 180, "direction of infill lines");
    t.flag("connect_infill", &S::connect_infill, "join neighbouring infill lines where the join lies inside");

    t.section("travel");
    t.flag("combing", &S::combing, "travel inside the part where possible, without retracting");
    t.number("max_deviation", &S::max_deviation, "mm", 0, 1,
             "simplify every path within this distance, the outer wall (which carries the tone) within a tenth of it: "
             "fewer G-code lines, the hatching intact; 0: off");

    t.section("prime tower & skirt");
    t.flag("prime_tower", &S::prime_tower, "print a tower with each layer's tool first, so it is primed before the part");
    // Bed coordinates; the pipeline moves them into the layers' frame with the machine's origin.
    for (const char* axis : {"x", "y"}) {
      settings::SettingInfo position;
      position.key = std::string("prime_tower_") + axis;
      position.type = settings::Type::text;
      position.unit = "mm";
      position.default_value = "auto";
      position.min = -1000;
      position.max = 1000;
      position.or_auto = true;
      position.meaning = std::string(axis[0] == 'x' ? "X" : "Y") +
                         " of the tower's centre on the bed (auto: 25 mm inside the bed's back-right corner)";
      t.derived(position);
    }
    t.number("prime_tower_size", &S::prime_tower_size, "mm", 1, 100, "side of the square tower");
    t.number("prime_tower_density", &S::prime_tower_density, "%", 1, 100,
             "share of the tower's half-width filled with concentric loops, from the outside in", 100);
    t.flag("ooze_shield", &S::ooze_shield,
           "print one wall around the part on every layer, with that layer's tool, to catch what the idle nozzle oozes");
    t.number("ooze_shield_distance", &S::ooze_shield_distance, "mm", 0.1, 50,
             "distance of the ooze shield from the convex hull of each layer's outlines");
    t.number("ooze_shield_angle", &S::ooze_shield_angle_deg, "deg", 0, 89,
             "steepest lean of the ooze shield's wall from vertical (it follows the part inward above its widest layer)");
    t.integer("skirt_loops", &S::skirt_loops, "", 0, 20, "loops around the first layer's parts and tower (0: no skirt)");
    t.number("skirt_distance", &S::skirt_distance, "mm", 0, 50, "distance of the skirt from the parts");
    return t;
  }();
  return table;
}

}  // namespace hatch3d::toolpath
