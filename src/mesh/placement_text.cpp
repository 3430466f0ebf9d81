// SPDX-License-Identifier: GPL-3.0-or-later
// The options that shape a loaded mesh as one line of text and back: the G-code keeps it, so
// that a preview of the G-code reloads every model as slice placed it, whatever options the
// preview is given.
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/setting_table.h"
#include "mesh/mesh.h"

namespace hatch3d::mesh {
namespace {

// The shortest text that reads back to the same double (settings' own number format).
std::string exact(double v) { return settings::format_number(v); }

std::vector<double> numbers(const std::string& text, std::size_t count, const std::string& key, const std::string& where) {
  std::vector<double> out;
  std::size_t at = 0;
  while (true) {
    const std::size_t comma = text.find(',', at);
    const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size()) break;
    out.push_back(v);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (out.size() != count) throw InputError(where, "placement " + key + "=" + text + ": expected " + std::to_string(count) + " numbers");
  return out;
}

bool flag(const std::string& text, const std::string& key, const std::string& where) {
  if (text == "1") return true;
  if (text == "0") return false;
  throw InputError(where, "placement " + key + "=" + text + ": expected 0 or 1");
}

}  // namespace

std::string placement_text(const LoadOptions& o) {
  return std::string("unit=") + to_string(o.unit) + " up=" + to_string(o.up) + " rotate=" + exact(o.rotate_deg[0]) + "," +
         exact(o.rotate_deg[1]) + "," + exact(o.rotate_deg[2]) + " scale=" + exact(o.scale) + " fit=" + exact(o.fit_mm) +
         " height=" + exact(o.height_mm) + " center=" + (o.center ? "1" : "0") + " plate=" + (o.place_on_plate ? "1" : "0") +
         " repair=" + (o.repair ? "1" : "0") + " at=" + exact(o.plate_offset_mm[0]) + "," + exact(o.plate_offset_mm[1]) +
         " texture=" + o.texture;
}

void parse_placement(const std::string& text, LoadOptions& o, const std::string& where) {
  std::size_t at = 0;
  while (at < text.size()) {
    if (text[at] == ' ') {
      ++at;
      continue;
    }
    const std::size_t eq = text.find('=', at);
    if (eq == std::string::npos) throw InputError(where, "placement '" + text.substr(at) + "': expected key=value");
    const std::string key = text.substr(at, eq - at);
    if (key == "texture") {  // the rest of the line: a path may hold spaces
      o.texture = text.substr(eq + 1);
      return;
    }
    const std::size_t space = text.find(' ', eq);
    const std::string value = text.substr(eq + 1, space == std::string::npos ? std::string::npos : space - eq - 1);
    at = space == std::string::npos ? text.size() : space;
    if (key == "unit") o.unit = parse_unit(value);
    else if (key == "up") o.up = parse_up_axis(value);
    else if (key == "rotate") {
      const auto v = numbers(value, 3, key, where);
      o.rotate_deg = {v[0], v[1], v[2]};
    } else if (key == "scale") o.scale = numbers(value, 1, key, where)[0];
    else if (key == "fit") o.fit_mm = numbers(value, 1, key, where)[0];
    else if (key == "height") o.height_mm = numbers(value, 1, key, where)[0];
    else if (key == "center") o.center = flag(value, key, where);
    else if (key == "plate") o.place_on_plate = flag(value, key, where);
    else if (key == "repair") o.repair = flag(value, key, where);
    else if (key == "at") {
      const auto v = numbers(value, 2, key, where);
      o.plate_offset_mm = {v[0], v[1]};
    } else {
      throw InputError(where, "placement: unknown key '" + key + "'");
    }
  }
}

}  // namespace hatch3d::mesh
