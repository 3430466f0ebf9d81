// SPDX-License-Identifier: GPL-3.0-or-later
// The hatching stage's settings, declared once (core/setting_table.h).
#include <cmath>

#include "hatch/hatch.h"

namespace hatch3d::hatch {

const settings::Table<HatchSettings>& settings_table() {
  static const settings::Table<HatchSettings> table = [] {
    using settings::SettingInfo;
    using settings::Type;
    settings::Table<HatchSettings> t;
    t.section("hatching");
    SettingInfo hatching;
    hatching.key = "hatching";
    hatching.type = Type::boolean;
    hatching.default_value = "true";
    hatching.meaning = "vary the outline offsets by tone (false: outlines at the slice outline, no offsets)";
    t.derived(hatching);  // the pipeline: without_hatching, and no horizontal hatching either
    t.number("sampling", &HatchSettings::sampling_mm, "mm", 0.001, 10, "distance between samples along the outlines");
    t.number("static_offset", &HatchSettings::static_offset_mm, "mm", -2, 2, "constant outward offset of every outline (C)");
    t.number("sag_ratio", &HatchSettings::sag_ratio, "", 0, 20,
             "the material's sag model A: an overhang of A x s mm sags s mm; vertical hatching's largest offset is "
             "a = A h / 2 for a layer h thick (1.6: 0.08 mm at 0.1 mm)");
    SettingInfo sag_table;
    sag_table.key = "sag_table";
    sag_table.type = Type::text;
    sag_table.unit = "mm";
    sag_table.pairs = true;
    sag_table.meaning = "measured sag model \"z:overhang,...\" with z increasing (empty: linear, from sag_ratio)";
    t.custom(
        sag_table, [](const settings::Values& v, HatchSettings& s) { s.sag_table = v.pairs("sag_table"); },
        [](const HatchSettings& s) {
          std::string out;
          for (const auto& [z, overhang] : s.sag_table)
            out += (out.empty() ? "" : ",") + settings::format_number(z) + ":" + settings::format_number(overhang);
          return out;
        });
    t.number("diagonal_weight", &HatchSettings::diagonal_weight, "", 0, 2,
             "hatch_blend sum: weight of diagonal hatching (eq. 2) added to vertical hatching (k)");
    t.number("max_slope", &HatchSettings::max_slope_deg, "deg", 1, 89,
             "surfaces flatter than this from vertical get this slope's offset (theta_max)");
    t.number("bevel_ratio", &HatchSettings::bevel_ratio, "", 1.01, 10,
             "outward corners moving more than this times their neighbours' offsets are bevelled (b)");
    t.choice("hatch_blend", &HatchSettings::blend, {{"seen", Blend::seen}, {"sum", Blend::sum}},
             "seen: one offset from what the eye sees of each layer's top band and side from view_direction (sag "
             "included); sum: the paper's eq. 1 + diagonal_weight x eq. 2");
    SettingInfo view;
    view.key = "view_direction";
    view.type = Type::text;
    view.unit = "deg";
    view.direction = true;
    view.meaning =
        "hatch_blend seen: where the print is made to be seen from: normal (each surface square on), an "
        "elevation EL (0 level with it, 90 from above, -90 from below; every side faced), or AZ,EL as preview "
        "--view gives it, or one of its names (one view: iso is 45,35.264)";
    t.custom(
        view,
        [](const settings::Values& v, HatchSettings& s) {
          const auto d = v.direction("view_direction");
          s.view_azimuth_deg = d ? (*d)[0] : std::nan("");
          s.view_elevation_deg = d ? (*d)[1] : std::nan("");
        },
        [](const HatchSettings& s) {
          if (std::isnan(s.view_elevation_deg)) return std::string("normal");
          if (std::isnan(s.view_azimuth_deg)) return settings::format_number(s.view_elevation_deg);
          return settings::format_number(s.view_azimuth_deg) + "," + settings::format_number(s.view_elevation_deg);
        });
    t.flag("vertical_hatching", &HatchSettings::vertical,
           "use eq. 1: offsets from the sag of overhanging beads (sides of layers); seen: rely on the sag");
    t.flag("diagonal_hatching", &HatchSettings::diagonal,
           "use eq. 2: offsets scaled by the slope (sloped surfaces); seen: rely on the layers' top bands");
    t.choice("first_layer_colour", &HatchSettings::even_layers_black, {{"black", true}, {"white", false}},
             "colour of the first layer; layers alternate from it");
    return t;
  }();
  return table;
}

}  // namespace hatch3d::hatch
