// SPDX-License-Identifier: GPL-3.0-or-later
// Start and end code: the machine's own text with {placeholders}, or a default per flavour.
#include <cctype>
#include <cmath>
#include <string>

#include "core/error.h"
#include "internal/emit.h"

namespace hatch3d::gcode::detail {

namespace {

std::string number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

// The value of one placeholder, or false if there is no such placeholder.
bool lookup(const std::string& name, const Machine& m, const BodyInfo& info, std::string& value) {
  if (name == "bed_temperature") return value = number(m.bed_temperature), true;
  if (name == "first_tool") return value = std::to_string(info.first_tool), true;
  if (name == "layer_height") return value = number(info.layer_height), true;
  if (name == "machine_width") return value = number(m.width), true;
  if (name == "machine_depth") return value = number(m.depth), true;
  if (name == "machine_height") return value = number(m.height), true;
  // Per extruder: {print_temperature_N}, {initial_temperature_N}, {standby_temperature_N}.
  for (const char* stem : {"print_temperature_", "initial_temperature_", "standby_temperature_"}) {
    const std::string s = stem;
    if (name.compare(0, s.size(), s) != 0 || name.size() == s.size() || name.size() > s.size() + 2) continue;
    std::size_t n = 0;
    for (std::size_t i = s.size(); i < name.size(); ++i) {
      if (!std::isdigit(static_cast<unsigned char>(name[i]))) return false;
      n = n * 10 + static_cast<std::size_t>(name[i] - '0');
    }
    if (n >= m.extruders.size()) return false;
    const Extruder& x = m.extruders[n];
    value = number(s[0] == 'p' ? x.print_temperature : s[0] == 'i' ? x.initial_temperature : x.standby_temperature);
    return true;
  }
  return false;
}

// Replaces every {identifier}; other braces are left as they are. `which` names the setting.
std::string substitute(const std::string& code, const char* which, const Machine& m, const BodyInfo& info) {
  std::string out;
  out.reserve(code.size() + 64);
  for (std::size_t i = 0; i < code.size();) {
    if (code[i] == '{') {
      std::size_t j = i + 1;
      while (j < code.size() && (std::isalnum(static_cast<unsigned char>(code[j])) || code[j] == '_')) ++j;
      if (j < code.size() && code[j] == '}' && j > i + 1) {
        const std::string name = code.substr(i + 1, j - i - 1);
        std::string value;
        if (!lookup(name, m, info, value)) {
          throw InputError(which, "unknown placeholder {" + name + "} (known: {bed_temperature}, {print_temperature_N}, "
                                  "{initial_temperature_N}, {standby_temperature_N}, {first_tool}, {layer_height}, "
                                  "{machine_width}, {machine_depth}, {machine_height}; N below " +
                                      std::to_string(m.extruders.size()) + ")");
        }
        out += value;
        i = j + 1;
        continue;
      }
    }
    out += code[i++];
  }
  if (!out.empty() && out.back() != '\n') out += '\n';
  return out;
}

}  // namespace

std::string start_code(const Machine& m, const BodyInfo& info) {
  if (!m.start_code.empty()) return substitute(m.start_code, "start_gcode", m, info);
  const int first = info.first_tool;
  const Extruder& x = m.extruders[static_cast<std::size_t>(first)];
  std::string s;
  // The other tools wait at standby: the pre-heat before each change assumes they start there.
  auto standby_others = [&] {
    for (std::size_t i = 0; i < m.extruders.size(); ++i) {
      if (static_cast<int>(i) == first || !info.used[i]) continue;
      s += "M104 T" + std::to_string(i) + " S" + number(m.extruders[i].standby_temperature) + "\n";
    }
  };
  if (m.flavour == Flavour::griffin) {
    // As Cura for Ultimaker: the printer heats the bed from the header; select and wait here.
    s += "T" + std::to_string(first) + "\n";
    s += "M140 S" + number(m.bed_temperature) + "\n";
    standby_others();
    s += "M109 S" + number(x.initial_temperature) + "\n";
  } else {
    s += "M140 S" + number(m.bed_temperature) + "\n";
    s += "M104 T" + std::to_string(first) + " S" + number(x.initial_temperature) + "\n";
    standby_others();
    s += "M190 S" + number(m.bed_temperature) + "\n";
    s += "M109 T" + std::to_string(first) + " S" + number(x.initial_temperature) + "\n";
    s += "G28 ;home\n";
    s += "T" + std::to_string(first) + "\n";
  }
  // Relative E resets at every layer; absolute E starts from zero here.
  if (!m.relative_e) s += "G92 E0\n";
  return s;
}

std::string end_code(const Machine& m, const BodyInfo& info) {
  if (!m.end_code.empty()) return substitute(m.end_code, "end_gcode", m, info);
  std::string s;
  for (std::size_t i = 0; i < m.extruders.size(); ++i) s += "M104 T" + std::to_string(i) + " S0\n";
  s += "M140 S0\n";
  if (m.flavour == Flavour::marlin) s += "M84 ;motors off\n";
  return s;
}

}  // namespace hatch3d::gcode::detail
