// SPDX-License-Identifier: GPL-3.0-or-later
// Input: "#rrggbb". Output: the sRGB colour.
#include <cctype>
#include <string>

#include "core/error.h"
#include "render/render.h"

namespace hatch3d::render {

Rgb parse_rgb(const std::string& text, const std::string& option) {
  const std::string hex = !text.empty() && text[0] == '#' ? text.substr(1) : text;
  bool ok = hex.size() == 6;
  for (char c : hex) ok = ok && std::isxdigit(static_cast<unsigned char>(c));
  if (!ok) throw InputError(option, "'" + text + "' is not a colour #rrggbb (hexadecimal sRGB)");
  const auto byte = [&](int i) { return std::stoi(hex.substr(static_cast<std::size_t>(2 * i), 2), nullptr, 16) / 255.0; };
  return {byte(0), byte(1), byte(2)};
}

}  // namespace hatch3d::render
