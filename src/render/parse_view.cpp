// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a view's name or "AZ,EL". Output: its azimuth and elevation (see render.h).
#include <charconv>
#include <cmath>
#include <string>

#include "core/error.h"
#include "render/render.h"

namespace hatch3d::render {
namespace {

bool number(const std::string& text, double& value) {
  std::size_t b = 0, e = text.size();
  while (b < e && text[b] == ' ') ++b;
  while (e > b && text[e - 1] == ' ') --e;
  if (b < e && text[b] == '+') ++b;
  const auto r = std::from_chars(text.data() + b, text.data() + e, value);
  return r.ec == std::errc() && r.ptr == text.data() + e && b < e;
}

}  // namespace

View parse_view(const std::string& text) {
  if (text == "front") return {0, 0};
  if (text == "right") return {90, 0};
  if (text == "back") return {180, 0};
  if (text == "left") return {270, 0};
  if (text == "top") return {0, 90};
  // The true isometric elevation: the three axes foreshortened alike.
  if (text == "iso") return {45, std::atan(1 / std::sqrt(2.0)) * 180 / 3.14159265358979323846};
  const std::size_t comma = text.find(',');
  double az = 0, el = 0;
  if (comma == std::string::npos || !number(text.substr(0, comma), az) || !number(text.substr(comma + 1), el)) {
    throw InputError("--view", "'" + text + "' is not front, back, left, right, top, iso or AZ,EL in degrees");
  }
  if (!std::isfinite(az) || std::abs(az) > 3600) throw InputError("--view", "the azimuth must be a finite number of degrees");
  if (!(el >= -90 && el <= 90)) throw InputError("--view", "the elevation must lie in [-90, 90] degrees");
  return {az, el};
}

}  // namespace hatch3d::render
