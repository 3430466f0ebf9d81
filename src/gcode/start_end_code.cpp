// SPDX-License-Identifier: GPL-3.0-or-later
// Start, end and tool-change code: the machine's own text with {placeholders}, or a default per
// flavour (marlin and griffin as Marlin documents its G-codes, klipper as Klipper's G-Codes.md,
// reprapfirmware as Duet's RepRapFirmware G-code dictionary for 3.3 and later: see README).
#include <cctype>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "internal/emit.h"

namespace hatch3d::gcode::detail {

namespace {

std::string number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

// Temperatures in the body, as the layers have always written them: to 0.1 C.
std::string temperature(double c) {
  std::string s;
  append_number(s, c, 1);
  return s;
}

using Extra = std::vector<std::pair<std::string, std::string>>;

// The value of one placeholder, or false if there is no such placeholder.
bool lookup(const std::string& name, const Machine& m, const BodyInfo& info, const Extra& extra, std::string& value) {
  for (const auto& [key, v] : extra)
    if (key == name) return value = v, true;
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
std::string substitute(const std::string& code, const char* which, const Machine& m, const BodyInfo& info,
                       const Extra& extra = {}) {
  std::string out;
  out.reserve(code.size() + 64);
  for (std::size_t i = 0; i < code.size();) {
    if (code[i] == '{') {
      std::size_t j = i + 1;
      while (j < code.size() && (std::isalnum(static_cast<unsigned char>(code[j])) || code[j] == '_')) ++j;
      if (j < code.size() && code[j] == '}' && j > i + 1) {
        const std::string name = code.substr(i + 1, j - i - 1);
        std::string value;
        if (!lookup(name, m, info, extra, value)) {
          std::string known;
          for (const auto& [key, v] : extra) known += "{" + key + "}, ";
          throw InputError(which, "unknown placeholder {" + name + "} (known: " + known +
                                      "{bed_temperature}, {print_temperature_N}, {initial_temperature_N}, "
                                      "{standby_temperature_N}, {first_tool}, {layer_height}, {machine_width}, "
                                      "{machine_depth}, {machine_height}; N below " +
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
  } else if (m.flavour == Flavour::reprapfirmware) {
    // Each tool's active and standby temperatures (M568), the others to standby (A1); selecting
    // the first tool (T) makes it active, M116 waits for every heater.
    s += "M140 S" + number(m.bed_temperature) + "\n";
    for (std::size_t i = 0; i < m.extruders.size(); ++i) {
      if (!info.used[i]) continue;
      const Extruder& e = m.extruders[i];
      s += "M568 P" + std::to_string(i) + " S" + number(e.initial_temperature) + " R" + number(e.standby_temperature) +
           (static_cast<int>(i) == first ? "" : " A1") + "\n";
    }
    s += "M190 S" + number(m.bed_temperature) + "\n";
    s += "G28 ;home\n";
    s += "T" + std::to_string(first) + "\n";
    s += "M116 ;wait for the tools' and the bed's temperatures\n";
  } else {
    // Marlin, and Klipper (whose M104/M109 take T<n>; T<n> itself is the printer's macro).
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
  for (std::size_t i = 0; i < m.extruders.size(); ++i)
    s += m.flavour == Flavour::reprapfirmware ? "M568 P" + std::to_string(i) + " A0\n" : "M104 T" + std::to_string(i) + " S0\n";
  s += "M140 S0\n";
  if (m.flavour != Flavour::griffin) s += "M84 ;motors off\n";
  return s;
}

ToolChangeText tool_change_code(const Machine& m, const BodyInfo& info, const ToolChange& c) {
  ToolChangeText t;
  const std::string next = std::to_string(c.next), previous = std::to_string(c.previous);
  if (!m.tool_change_code.empty()) {
    t.select = substitute(m.tool_change_code, "tool_change_gcode", m, info,
                          {{"previous", previous},
                           {"next", next},
                           {"layer", std::to_string(c.layer)},
                           {"z", number(c.z)},
                           {"next_temperature", temperature(c.next_temperature)},
                           {"previous_standby_temperature", temperature(c.previous_standby_temperature)}});
    // On RepRapFirmware the pre-heat raised the next tool's standby temperature: set it back,
    // whatever the macro does, so that the tool cools when it goes to standby again.
    if (m.flavour == Flavour::reprapfirmware)
      t.temperatures = "M568 P" + next + " R" + temperature(m.extruders[static_cast<std::size_t>(c.next)].standby_temperature) + "\n";
    return t;
  }
  switch (m.flavour) {
    case Flavour::marlin:
    case Flavour::griffin:
      t.select = "T" + next + "\n";
      t.temperatures = "M109 S" + temperature(c.next_temperature) + "\nM104 T" + previous + " S" +
                       temperature(c.previous_standby_temperature) + "\n";
      break;
    case Flavour::klipper:
      t.select = "T" + next + "\n";
      t.temperatures = "M109 T" + next + " S" + temperature(c.next_temperature) + "\nM104 T" + previous + " S" +
                       temperature(c.previous_standby_temperature) + "\n";
      break;
    case Flavour::reprapfirmware: {
      // The old tool goes to its standby temperature (R) by itself when the next is selected; the
      // next's standby is set back after its pre-heat raised it, and M116 waits for it.
      const Extruder& x = m.extruders[static_cast<std::size_t>(c.next)];
      t.select = "M568 P" + next + " S" + temperature(c.next_temperature) + "\nT" + next + "\n";
      t.temperatures = "M568 P" + next + " R" + temperature(x.standby_temperature) + "\nM116 P" + next + "\n";
      break;
    }
  }
  return t;
}

std::string preheat_code(const Machine& m, int tool, double degrees) {
  if (m.flavour == Flavour::reprapfirmware)  // a tool at standby heats to its standby temperature
    return "M568 P" + std::to_string(tool) + " R" + temperature(degrees) + "\n";
  return "M104 T" + std::to_string(tool) + " S" + temperature(degrees) + "\n";
}

std::string active_temperature_code(const Machine& m, int tool, double degrees) {
  if (m.flavour == Flavour::reprapfirmware) return "M568 P" + std::to_string(tool) + " S" + temperature(degrees) + "\n";
  return "M104 S" + temperature(degrees) + "\n";
}

}  // namespace hatch3d::gcode::detail
