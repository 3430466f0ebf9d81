// SPDX-License-Identifier: GPL-3.0-or-later
// Input: G-code text (and a name for messages). Output: its beads in model coordinates, the
// ;Source: and ;SETTING lines, the transform that was undone, the volume per tool.
//
// Read as a printer would, not as our writer happens to write: modal G0/G1 with any subset of
// X Y Z E, absolute or relative positioning and extrusion, G92 resets, units, arcs, line numbers
// and checksums, comments in ';' and '(...)'. Our own files also end with every setting, which
// says where the model's (0, 0) went on the bed, which nozzle offsets were applied and what
// colours the filaments are.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/colour.h"
#include "core/error.h"
#include "gcode/gcode.h"
#include "render/render.h"

namespace hatch3d::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxTools = 64;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// A number as G-code writes it: optional sign (from_chars takes no '+'), digits, optional point.
bool read_number(const char*& p, const char* end, double& value) {
  const char* start = p;
  bool plus = false;
  if (p < end && *p == '+') ++p, plus = true;
  if (p < end && *p == '-' && plus) return false;
  const auto r = std::from_chars(p, end, value, std::chars_format::fixed);
  if (r.ec != std::errc() || r.ptr == p) {
    p = start;
    return false;
  }
  p = r.ptr;
  return true;
}

std::optional<double> setting_number(const std::map<std::string, std::string>& s, const std::string& key) {
  const auto it = s.find(key);
  if (it == s.end()) return std::nullopt;
  double v = 0;
  const std::string& t = it->second;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<bool> setting_flag(const std::map<std::string, std::string>& s, const std::string& key) {
  const auto it = s.find(key);
  if (it == s.end()) return std::nullopt;
  if (it->second == "true") return true;
  if (it->second == "false") return false;
  return std::nullopt;
}

BeadRole role_of_type(std::string_view type) {
  std::string upper(type);
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (upper.find("TOWER") != std::string::npos) return BeadRole::prime_tower;  // ours, PrusaSlicer's "Wipe tower"
  if (starts_with(upper, "SKIRT")) return BeadRole::skirt;                     // ours, "Skirt/Brim"
  if (upper.find("SHIELD") != std::string::npos) return BeadRole::skirt;       // the ooze shield: beside the part, not of it
  return BeadRole::part;
}

struct Parser {
  Parser(const std::string& w, double fallback) : where(w), fallback_diameter(fallback) {}
  const std::string& where;
  GcodeRead out;
  std::map<std::string, std::string> settings;
  std::vector<double> filament_area;  // per tool, mm^2
  double fallback_diameter = 1.75;
  // Machine state, logical (bed) coordinates in mm.
  double x = 0, y = 0, z = 0, e = 0;
  double unit = 1;          // G20: 25.4
  bool absolute = true;     // G90 / G91
  bool absolute_e = true;   // M82 / M83 (G90 / G91 set it too)
  int tool = 0;
  BeadRole role = BeadRole::part;
  std::size_t line = 0;
  // Layer heights: extrusion heights seen, um; the layer height of z is z minus the highest below.
  std::set<std::int64_t> heights;
  std::int64_t last_z_um = INT64_MIN;
  double last_height = 0;
  std::size_t low_beads = 0;   // extrusions at or below the bed, skipped
  std::size_t high_tools = 0;  // tool numbers beyond kMaxTools, ignored

  [[noreturn]] void fail(const std::string& reason) const {
    throw InputError(where, "line " + std::to_string(line) + ": " + reason);
  }

  void read_settings(const std::string& text) {
    // Our files end with ";SETTING key = value" lines and name their mesh near the top; both are
    // needed before the first move (the transform), so they are found first.
    const std::string_view all(text);
    for (std::size_t at = all.find(";SETTING "); at != std::string_view::npos; at = all.find(";SETTING ", at + 1)) {
      if (at != 0 && all[at - 1] != '\n') continue;
      std::size_t end = all.find('\n', at);
      if (end == std::string_view::npos) end = all.size();
      const std::string_view body = all.substr(at + 9, end - at - 9);
      const std::size_t eq = body.find(" = ");
      std::string key, value;
      if (eq == std::string_view::npos) {
        if (body.size() < 2 || body.substr(body.size() - 2) != " =") continue;
        key = std::string(trim(body.substr(0, body.size() - 2)));
      } else {
        key = std::string(trim(body.substr(0, eq)));
        value = std::string(trim(body.substr(eq + 3)));
      }
      if (key.empty()) continue;
      out.settings.emplace_back(key, value);
      settings[key] = value;
    }
    // The header's ;Source: lines, each perhaps followed by its ;Placement: line; they come before
    // the first move, so the search stops there.
    const std::size_t first_move = std::min(all.find("\nG1 "), all.find("\nG0 "));
    for (std::size_t at = all.find(";Source: "); at < first_move; at = all.find(";Source: ", at + 1)) {
      if (at != 0 && all[at - 1] != '\n') continue;
      std::size_t end = all.find('\n', at);
      if (end == std::string_view::npos) end = all.size();
      std::string placement;
      constexpr std::string_view kPlacement = ";Placement: ";
      if (end < all.size() && all.substr(end + 1, kPlacement.size()) == kPlacement) {
        std::size_t next = all.find('\n', end + 1);
        if (next == std::string_view::npos) next = all.size();
        placement = std::string(trim(all.substr(end + 1 + kPlacement.size(), next - end - 1 - kPlacement.size())));
      }
      out.sources.emplace_back(std::string(trim(all.substr(at + 9, end - at - 9))), placement);
    }
    if (!out.sources.empty()) out.source = out.sources.front().first;
  }

  // The transform our writer applied: bed = model + origin - nozzle offset of the tool (when
  // apply_nozzle_offsets), origin = bed centre (or 0 for a centred origin) + object offset.
  void read_transform() {
    const auto width = setting_number(settings, "machine_width");
    const auto depth = setting_number(settings, "machine_depth");
    const auto centred = setting_flag(settings, "machine_origin_at_center");
    if (!width || !depth || !centred) return;
    out.transformed = true;
    const double object_x = setting_number(settings, "object_x").value_or(0);
    const double object_y = setting_number(settings, "object_y").value_or(0);
    out.origin = gcode::model_origin_on_bed(*width, *depth, *centred, object_x, object_y);
    const bool offsets = setting_flag(settings, "apply_nozzle_offsets").value_or(true);
    for (int t = 0; t < kMaxTools; ++t) {
      const std::string k = "extruder" + std::to_string(t) + ".";
      const auto ox = setting_number(settings, k + "offset_x"), oy = setting_number(settings, k + "offset_y");
      const auto d = setting_number(settings, k + "filament_diameter");
      if (!ox && !oy && !d) break;
      out.nozzle_offset.push_back(offsets ? std::array<double, 2>{ox.value_or(0), oy.value_or(0)} : std::array<double, 2>{});
      if (d && *d > 0) {
        if (out.filament_diameter.size() <= static_cast<std::size_t>(t)) out.filament_diameter.resize(t + 1, fallback_diameter);
        out.filament_diameter[t] = *d;
      }
    }
  }

  // What the filaments look like: extruderN.colour (older files: black_extruder, white_extruder).
  void read_filaments() {
    for (std::size_t t = 0; t < out.tool_colour.size(); ++t) {
      const std::string key = "extruder" + std::to_string(t) + ".colour";
      const auto it = settings.find(key);
      if (it == settings.end()) continue;
      out.tool_colour[t] = colour::parse_hex(it->second);
      if (!out.tool_colour[t]) out.warnings.push_back(key + " = '" + it->second + "' is not a colour #rrggbb: ignored");
    }
    const auto tool = [&](const char* key) {
      const auto v = setting_number(settings, key);
      return v && (*v == 0 || *v == 1) ? static_cast<int>(*v) : -1;
    };
    out.black_tool = tool("black_extruder");
    out.white_tool = tool("white_extruder");
  }

  double area_of(int t) {
    if (filament_area.size() <= static_cast<std::size_t>(t)) {
      if (out.filament_diameter.size() <= static_cast<std::size_t>(t)) out.filament_diameter.resize(t + 1, fallback_diameter);
      filament_area.resize(t + 1, 0.0);
      for (std::size_t i = 0; i < filament_area.size(); ++i)
        filament_area[i] = kPi * 0.25 * out.filament_diameter[i] * out.filament_diameter[i];
    }
    return filament_area[static_cast<std::size_t>(t)];
  }

  Vec3 to_model(double bx, double by, double bz) const {
    if (!out.transformed) return {bx, by, bz};
    std::array<double, 2> o{};
    if (static_cast<std::size_t>(tool) < out.nozzle_offset.size()) o = out.nozzle_offset[static_cast<std::size_t>(tool)];
    return {bx - out.origin[0] + o[0], by - out.origin[1] + o[1], bz};
  }

  // The layer height at nozzle height z: the step from the highest extrusion height below it.
  double height_at(double zz) {
    const std::int64_t key = std::llround(zz * 1000);
    if (key == last_z_um) return last_height;
    auto it = heights.lower_bound(key);
    const double below = it == heights.begin() ? 0.0 : static_cast<double>(*std::prev(it)) / 1000;
    heights.insert(key);
    last_z_um = key;
    last_height = static_cast<double>(key) / 1000 - below;
    return last_height;
  }

  // E is written rounded (1e-5 mm: about 2.4e-5 mm^3 of 1.75 mm filament), which over a move
  // of 1 um is a cross-section wrong by two thirds. So consecutive beads of one run (each
  // starting where the last ended, same tool, height and role) are grouped until they are
  // kGroupMm long, and share the group's width: its volume over its length. Volume is kept.
  static constexpr double kGroupMm = 0.1;
  std::size_t group_begin = 0;
  double group_volume = 0, group_length = 0;
  bool grouping = false;

  void close_group() {
    if (!grouping) return;
    const double h = out.beads[group_begin].height;
    const double w = bead_width(group_volume / group_length, h);
    for (std::size_t i = group_begin; i < out.beads.size(); ++i) out.beads[i].width = w;
    grouping = false;
  }

  // A straight move from the current position to (nx, ny, nz) pushing `de` mm of filament.
  void segment(double nx, double ny, double nz, double de) {
    const double dx = nx - x, dy = ny - y, dz = nz - z;
    const bool xy = dx != 0 || dy != 0;
    if (de > 0 && xy) {
      const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double volume = area_of(tool) * de;
      const double h = height_at(std::max(z, nz));
      if (!(h > 0) || std::max(z, nz) <= 0) {
        ++low_beads;
        close_group();
      } else {
        Bead b;
        b.from = to_model(x, y, z);
        b.to = to_model(nx, ny, nz);
        b.height = h;
        b.tool = tool;
        b.role = role;
        if (grouping) {
          const Bead& last = out.beads.back();
          if (last.to != b.from || last.tool != b.tool || last.height != b.height || last.role != b.role) close_group();
        }
        if (!grouping) {
          grouping = true;
          group_begin = out.beads.size();
          group_volume = group_length = 0;
        }
        out.beads.push_back(b);
        group_volume += volume;
        group_length += length;
        if (group_length >= kGroupMm) close_group();
        if (out.volume_mm3.size() <= static_cast<std::size_t>(tool)) out.volume_mm3.resize(tool + 1, 0.0);
        out.volume_mm3[static_cast<std::size_t>(tool)] += volume;
      }
    } else if (xy || de != 0) {
      close_group();  // a travel, a retraction or a prime ends the run
    }
    x = nx, y = ny, z = nz;
  }

  void arc(bool clockwise, double nx, double ny, double nz, double de, const double* i, const double* j, const double* r) {
    double cx, cy;
    if (i || j) {
      cx = x + (i ? *i : 0), cy = y + (j ? *j : 0);
    } else if (r) {
      // The centre on the chord's bisector; a negative R asks for the arc longer than half a turn.
      const double mx = (x + nx) / 2, my = (y + ny) / 2, hx = (nx - x) / 2, hy = (ny - y) / 2;
      const double half = std::hypot(hx, hy);
      if (half == 0 || std::abs(*r) < half) fail("arc radius " + std::to_string(*r) + " is too small for its end point");
      const double along = std::sqrt(r[0] * r[0] - half * half);
      const double s = (clockwise ? -1 : 1) * (*r < 0 ? -1 : 1);
      cx = mx - s * hy / half * along, cy = my + s * hx / half * along;
    } else {
      fail("an arc needs I, J or R");
    }
    const double radius = std::hypot(x - cx, y - cy);
    double a0 = std::atan2(y - cy, x - cx), a1 = std::atan2(ny - cy, nx - cx);
    double sweep = a1 - a0;
    if (clockwise) {
      if (sweep >= 0) sweep -= 2 * kPi;
    } else if (sweep <= 0) {
      sweep += 2 * kPi;
    }
    // Chords within 5 um of the arc, at most 5 degrees each.
    if (!std::isfinite(radius) || !std::isfinite(sweep)) fail("the arc's centre or radius is beyond any number");
    const double step = std::min(5 * kPi / 180, radius > 0.005 ? 2 * std::acos(1 - 0.005 / radius) : kPi);
    // Clamped as a double: a radius of 1e100 mm makes the step 0 and the count infinite.
    const int n = static_cast<int>(std::clamp(std::ceil(std::abs(sweep) / step), 1.0, 100000.0));
    const double z0 = z;
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const double a = a0 + sweep * t;
      const bool last = k == n;
      segment(last ? nx : cx + radius * std::cos(a), last ? ny : cy + radius * std::sin(a), z0 + (nz - z0) * t, de / n);
    }
  }

  void parse(const std::string& text, const ProgressCallback& progress) {
    const char* p = text.data();
    const char* const end = p + text.size();
    std::size_t next_report = std::size_t(1) << 22;
    while (p < end) {
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      if (!eol) eol = end;
      ++line;
      parse_line(std::string_view(p, static_cast<std::size_t>(eol - p)));
      p = eol + 1;
      if (progress && static_cast<std::size_t>(p - text.data()) >= next_report) {
        progress("reading G-code", static_cast<double>(p - text.data()) / static_cast<double>(text.size()));
        next_report += std::size_t(1) << 22;
      }
    }
  }

  void parse_line(std::string_view raw) {
    std::string_view s = trim(raw);
    if (s.empty()) return;
    if (s.front() == ';') {
      if (starts_with(s, ";TYPE:")) role = role_of_type(trim(s.substr(6)));
      return;
    }
    // Code: up to a ';' comment or a '*' checksum; '(...)' comments are blanked below.
    const std::size_t cut = s.find_first_of(";*");
    if (cut != std::string_view::npos) s = s.substr(0, cut);
    std::string code;
    if (s.find('(') != std::string_view::npos) {
      int depth = 0;
      for (char c : s) {
        if (c == '(') ++depth;
        else if (c == ')' && depth > 0) --depth;
        else if (depth == 0) code += c;
      }
      s = code;
    }

    // Words: a letter and a number. The first G, M or T word is the command.
    char command = 0;
    double number = 0;
    bool have[26] = {};
    double value[26] = {};
    const char* q = s.data();
    const char* const end = q + s.size();
    while (q < end) {
      const char c = *q;
      if (c == ' ' || c == '\t' || c == '\r') {
        ++q;
        continue;
      }
      const char letter = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      if (letter < 'A' || letter > 'Z') fail("cannot read '" + std::string(s) + "'");
      ++q;
      while (q < end && (*q == ' ' || *q == '\t')) ++q;
      double v = 0;
      if (!read_number(q, end, v)) {
        // A bare letter (e.g. "G28 X" homes X) counts as given with no value.
        if (q < end && *q != ' ' && *q != '\t' && !std::isalpha(static_cast<unsigned char>(*q)))
          fail("cannot read the number in '" + std::string(s) + "'");
        v = std::numeric_limits<double>::quiet_NaN();
      } else if (!std::isfinite(v)) {
        fail("non-finite number in '" + std::string(s) + "'");
      }
      if (command == 0 && (letter == 'G' || letter == 'M' || letter == 'T')) {
        if (std::isnan(v)) fail("no number after " + std::string(1, letter) + " in '" + std::string(s) + "'");
        command = letter;
        number = v;
        continue;
      }
      if (letter == 'N' && command == 0) continue;  // line number
      have[letter - 'A'] = true;
      value[letter - 'A'] = v;
    }
    if (command == 0) return;  // e.g. a bare "X10" continuing a modal G1 is not written by slicers
    const auto given = [&](char l) { return have[l - 'A'] && !std::isnan(value[l - 'A']); };
    const auto val = [&](char l) { return value[l - 'A']; };
    const auto target = [&](char l, double current) {
      if (!given(l)) return current;
      return absolute ? val(l) * unit : current + val(l) * unit;
    };

    if (command == 'T') {
      if (number < 0 || number != std::floor(number)) fail("bad tool number in '" + std::string(s) + "'");
      if (number >= kMaxTools) {
        ++high_tools;
        return;
      }
      tool = static_cast<int>(number);
      return;
    }
    if (command == 'M') {
      if (number == 82) absolute_e = true;
      if (number == 83) absolute_e = false;
      return;
    }
    // G. Numbers beyond any G code (G4444…1: found by fuzzing) would not fit an int.
    if (!(number >= 0 && number < 1000)) return;
    const int g = static_cast<int>(std::floor(number));
    if (number != g) return;  // G29.1 and the like: nothing that moves the head here
    switch (g) {
      case 0:
      case 1:
      case 2:
      case 3: {
        const double nx = target('X', x), ny = target('Y', y), nz = target('Z', z);
        double de = 0;
        if (given('E')) de = absolute_e ? val('E') * unit - e : val('E') * unit;
        e += de;
        if (g <= 1) {
          segment(nx, ny, nz, de);
        } else {
          const double i = given('I') ? val('I') * unit : 0, j = given('J') ? val('J') * unit : 0;
          const double r = given('R') ? val('R') * unit : 0;
          arc(g == 2, nx, ny, nz, de, given('I') ? &i : nullptr, given('J') ? &j : nullptr, given('R') ? &r : nullptr);
        }
        return;
      }
      case 20: unit = 25.4; return;
      case 21: unit = 1; return;
      case 28: {
        const bool any = have['X' - 'A'] || have['Y' - 'A'] || have['Z' - 'A'];
        if (!any || have['X' - 'A']) x = 0;
        if (!any || have['Y' - 'A']) y = 0;
        if (!any || have['Z' - 'A']) z = 0;
        return;
      }
      case 90: absolute = absolute_e = true; return;
      case 91: absolute = absolute_e = false; return;
      case 92: {
        const bool any = have['X' - 'A'] || have['Y' - 'A'] || have['Z' - 'A'] || have['E' - 'A'];
        if (given('X')) x = val('X') * unit;
        if (given('Y')) y = val('Y') * unit;
        if (given('Z')) z = val('Z') * unit;
        if (given('E')) e = val('E') * unit;
        if (!any) x = y = z = e = 0;
        return;
      }
      default: return;
    }
  }
};

}  // namespace

GcodeRead parse_gcode(const std::string& text, const std::string& where, const GcodeOptions& options) {
  if (!(options.filament_diameter > 0) || !std::isfinite(options.filament_diameter) || options.filament_diameter > 10) {
    throw InputError("--filament-diameter", "must be a positive number of mm (at most 10)");
  }
  Parser parser(where, options.filament_diameter);
  parser.read_settings(text);
  parser.read_transform();
  parser.read_filaments();
  parser.parse(text, options.progress);
  parser.close_group();
  GcodeRead out = std::move(parser.out);
  if (out.beads.empty()) {
    throw InputError(where, "no extrusion to show: not a G-code file, or it only moves (no G0/G1 with X or Y and "
                            "a growing E)");
  }
  out.layers = parser.heights.size();
  if (parser.low_beads > 0) {
    out.warnings.push_back(std::to_string(parser.low_beads) + " extrusions at or below z = 0 were left out");
  }
  if (parser.high_tools > 0) {
    out.warnings.push_back(std::to_string(parser.high_tools) + " tool changes to tools beyond T" +
                           std::to_string(kMaxTools - 1) + " were ignored");
  }
  if (!out.transformed) {
    char diameter[32];
    std::snprintf(diameter, sizeof diameter, "%g", options.filament_diameter);
    out.warnings.push_back(std::string("no hatch3d settings at the end of the file: coordinates are the bed's, filament ") +
                           diameter + " mm");
  }
  return out;
}

}  // namespace hatch3d::render
