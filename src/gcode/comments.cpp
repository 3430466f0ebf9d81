// SPDX-License-Identifier: GPL-3.0-or-later
// The comment style and the features' ;TYPE: names in it.
#include "gcode/gcode.h"

namespace hatch3d::gcode {

Comments comment_style(const Machine& m) {
  if (m.comments != Comments::automatic) return m.comments;
  return m.flavour == Flavour::griffin ? Comments::cura : Comments::prusa;
}

const char* type_name(toolpath::Feature feature, Comments style) {
  using toolpath::Feature;
  if (style == Comments::cura) {
    // Cura's names; the ooze shield has none of its own there, and is named as what it is; Cura
    // has no top skin of its own (its viewer and the Ultimaker firmware know SKIN).
    if (feature == Feature::top_skin) return "SKIN";
    return feature == Feature::ooze_shield ? "OOZE-SHIELD" : toolpath::feature_name(feature);
  }
  // PrusaSlicer's extrusion roles (its GCodeProcessor reads them back from ;TYPE:): the hatched
  // top skin is its top solid infill, the other skins solid infill; the ooze shield is a role of
  // its own, which the viewers list by that name.
  switch (feature) {
    case Feature::wall_outer: return "External perimeter";
    case Feature::wall_inner: return "Perimeter";
    case Feature::skin: return "Solid infill";
    case Feature::top_skin: return "Top solid infill";
    case Feature::fill: return "Internal infill";
    case Feature::prime_tower: return "Wipe tower";
    case Feature::skirt: return "Skirt/Brim";
    case Feature::ooze_shield: return "Ooze shield";
  }
  return "Custom";
}

}  // namespace hatch3d::gcode
