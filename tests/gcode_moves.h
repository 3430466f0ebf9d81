// SPDX-License-Identifier: GPL-3.0-or-later
// G-code text read back line by line, as a firmware would: every G0/G1 with where it starts and
// ends, the filament it moves (absolute or relative E, G92 resets), its feedrate (modal F), the
// tool, layer and ;TYPE: it belongs to; and the tool and temperature commands in order. Written
// for tests that check one move or one command at a time (gcode_read.py's gcoder totals cannot).
#pragma once
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace hatch3d::test {

// A ;TYPE: name, in either comment style (gcode_comments cura or prusa), as the report names
// the feature: WALL-OUTER, WALL-INNER, SKIN, FILL, PRIME-TOWER, SKIRT, OOZE-SHIELD, TOP-SKIN (Cura's
// style writes the top skin as SKIN).
inline std::string feature_of_type(const std::string& type) {
  static const std::map<std::string, std::string> prusa = {
      {"External perimeter", "WALL-OUTER"}, {"Perimeter", "WALL-INNER"}, {"Solid infill", "SKIN"},
      {"Internal infill", "FILL"},          {"Wipe tower", "PRIME-TOWER"}, {"Skirt/Brim", "SKIRT"},
      {"Ooze shield", "OOZE-SHIELD"}, {"Top solid infill", "TOP-SKIN"}};
  const auto it = prusa.find(type);
  return it == prusa.end() ? type : it->second;
}

struct GMove {
  std::size_t line = 0;  // 1-based line number
  int tool = -1, layer = -1;
  std::string feature;   // the last ;TYPE: before it
  double x0 = 0, y0 = 0, z0 = 0, x = 0, y = 0, z = 0;
  double de = 0;         // filament moved, mm (negative: pulled back)
  double feed = 0;       // mm/s, modal
  bool g0 = false;
  double xy_length() const { return std::hypot(x - x0, y - y0); }
  bool extrudes() const { return de > 0 && xy_length() > 0; }
  bool filament_only() const { return de != 0 && xy_length() == 0 && z == z0; }
};

// A command that is not a move: T<n>, M104 or M109 (tool: its T word, else the active tool).
struct GCommand {
  std::size_t line = 0;
  std::size_t moves_before = 0;  // index of the next move
  int layer = -1;
  std::string code;              // "T", "M104", "M109"
  int tool = -1;
  bool tool_named = false;       // the tool came from the command's own T word
  double s = NAN;                // the S word (temperatures)
};

struct GcodeText {
  std::vector<GMove> moves;
  std::vector<GCommand> commands;
};

inline GcodeText read_moves(const std::string& text) {
  GcodeText g;
  std::istringstream in(text);
  int layer = -1, tool = 0;
  std::string feature;
  bool relative_e = false;
  double x = 0, y = 0, z = 0, e = 0, f = 0;
  std::size_t number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const auto semi = line.find(';');
    const std::string comment = semi == std::string::npos ? "" : line.substr(semi + 1);
    if (comment.rfind("LAYER:", 0) == 0) layer = std::atoi(comment.c_str() + 6);
    if (comment.rfind("TYPE:", 0) == 0) feature = feature_of_type(comment.substr(5));
    std::istringstream words(line.substr(0, semi));
    std::string command;
    if (!(words >> command)) continue;
    for (char& c : command) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    std::map<char, double> w;
    for (std::string word; words >> word;)
      w[static_cast<char>(std::toupper(static_cast<unsigned char>(word[0])))] = std::strtod(word.c_str() + 1, nullptr);
    if (command.size() >= 2 && command[0] == 'T' && std::isdigit(static_cast<unsigned char>(command[1]))) {
      tool = std::atoi(command.c_str() + 1);
      g.commands.push_back({number, g.moves.size(), layer, "T", tool, true, NAN});
      continue;
    }
    if (command == "M104" || command == "M109") {
      g.commands.push_back({number, g.moves.size(), layer, command, w.count('T') ? static_cast<int>(w['T']) : tool,
                            w.count('T') > 0, w.count('S') ? w['S'] : NAN});
      continue;
    }
    if (command == "M82") relative_e = false;
    if (command == "M83") relative_e = true;
    if (command == "G92" && w.count('E')) e = w['E'];
    if (command != "G0" && command != "G1") continue;
    GMove m;
    m.line = number;
    m.tool = tool;
    m.layer = layer;
    m.feature = feature;
    m.g0 = command == "G0";
    m.x0 = x, m.y0 = y, m.z0 = z;
    if (w.count('F')) f = w['F'] / 60;
    if (w.count('X')) x = w['X'];
    if (w.count('Y')) y = w['Y'];
    if (w.count('Z')) z = w['Z'];
    if (w.count('E')) {
      m.de = relative_e ? w['E'] : w['E'] - e;
      e = relative_e ? e + w['E'] : w['E'];
    }
    m.x = x, m.y = y, m.z = z;
    m.feed = f;
    g.moves.push_back(m);
  }
  return g;
}

}  // namespace hatch3d::test
