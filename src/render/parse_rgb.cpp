// SPDX-License-Identifier: GPL-3.0-or-later
// Input: "#rrggbb". Output: the sRGB colour (colour::parse_hex, as settings read colours).
#include <string>

#include "core/colour.h"
#include "core/error.h"
#include "render/render.h"

namespace hatch3d::render {

Rgb parse_rgb(const std::string& text, const std::string& option) {
  if (const auto c = colour::parse_hex(text)) return *c;
  throw InputError(option, "'" + text + "' is not a colour #rrggbb (hexadecimal sRGB)");
}

}  // namespace hatch3d::render
