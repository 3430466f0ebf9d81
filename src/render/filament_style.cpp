// SPDX-License-Identifier: GPL-3.0-or-later
// Input: the colours of T0 and T1. Output: the bead style whose dark filament is the darker of
// them (as the slicer gives the darker colour's extruder the black layers).
#include <array>
#include <string>

#include "core/error.h"
#include "render/render.h"
#include "tone/tone.h"

namespace hatch3d::render {

BeadStyle filament_style(const std::array<Rgb, 2>& tool_colours, const std::string& where) {
  const auto lighter = tone::lighter_of(tool_colours[0], tool_colours[1]);
  if (!lighter) {
    throw InputError(where, colour::to_hex(tool_colours[0]) + " and " + colour::to_hex(tool_colours[1]) +
                                " are equally light: no tone can be made of them");
  }
  BeadStyle style;
  style.light_tool = *lighter;
  style.dark_tool = 1 - *lighter;
  style.light = tool_colours[static_cast<std::size_t>(style.light_tool)];
  style.dark = tool_colours[static_cast<std::size_t>(style.dark_tool)];
  return style;
}

}  // namespace hatch3d::render
