// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/gcode: the moves of one layer as the printer sees them (already rounded),
// the motion planner that times them, the text of the body and the header.
#pragma once
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "gcode/gcode.h"

namespace hatch3d::gcode::detail {

// Moves hold integers: positions in um, E in 1e-5 mm, F in 0.1 mm/min. What is printed and
// what is timed are then the same numbers, and "-0.000" or drift cannot arise.
constexpr double kUnitsPerMm = 1000;    // coordinates
constexpr double kEUnitsPerMm = 1e5;    // filament
constexpr double kFUnitsPerMmS = 600;   // feedrate: mm/s -> 0.1 mm/min
constexpr double kMinSpeed = 0.01;      // mm/s: slower would print as F0

enum class Kind : std::uint8_t {
  travel,   // G0 X Y
  lift,     // G0 Z
  extrude,  // G1 X Y E
  plain,    // G1 X Y: a width-0 segment of a path
  filament  // G1 E: retraction, un-retraction, prime
};

// Timing categories: toolpath::Feature values first, then these.
constexpr std::uint8_t kTravel = toolpath::kFeatureCount;
constexpr std::uint8_t kRetract = toolpath::kFeatureCount + 1;
constexpr std::size_t kCategories = toolpath::kFeatureCount + 2;

struct Move {
  std::int64_t x = 0, y = 0, z = 0;  // target, um, bed coordinates
  std::int64_t e = 0;    // the E word as printed (absolute target or relative amount), 1e-5 mm
  std::int64_t f = 0;    // feedrate, 0.1 mm/min
  double de = 0;         // filament moved, mm (signed), for the E speed limit
  double time = 0;       // s, filled by plan_moves
  Kind kind = Kind::travel;
  std::uint8_t category = kTravel;
};

// Times every move of one layer starting at rest at (x0, y0, z0) um and ending at rest:
// trapezoidal speed profiles, classic-jerk junctions, filament-only moves at their speed.
void plan_moves(std::vector<Move>& moves, std::int64_t x0, std::int64_t y0, std::int64_t z0,
                const Machine& machine);

// Appends `value / 10^decimals` with trailing zeros (and a bare point) dropped.
inline void append_fixed(std::string& out, std::int64_t value, int decimals, bool strip = true) {
  char buf[32];
  char* end = buf + sizeof buf;
  char* p = end;
  const bool negative = value < 0;
  std::uint64_t v = negative ? 0 - static_cast<std::uint64_t>(value) : static_cast<std::uint64_t>(value);
  int digits = 0;
  bool significant = !strip;  // once a non-zero fraction digit is seen, keep the rest
  for (; digits < decimals; ++digits) {
    const char d = static_cast<char>('0' + v % 10);
    v /= 10;
    if (d != '0') significant = true;
    if (significant) *--p = d;
  }
  if (p != end) *--p = '.';
  do {
    *--p = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  if (negative) *--p = '-';
  out.append(p, static_cast<std::size_t>(end - p));
}

// Rounds a finite double to `decimals` and appends it as above.
void append_number(std::string& out, double value, int decimals = 3);

// Everything the header needs besides the summary.
struct BodyInfo {
  std::vector<bool> used;               // per extruder: prints at least one layer
  int first_tool = 0;
  double layer_height = 0;
};

// The body, a layer at a time: each layer's text goes to `sink` (none: only the numbers) as soon
// as what follows it is known. finish() gives the text before the layers (start code, extrusion
// mode, first tool, layer count) and after them (end code, settings comments) and completes the
// summary. Throws InputError(where, reason) for plans it cannot print.
class Emitter {
 public:
  Emitter(const Machine& machine, const JobInfo& job, std::string where, std::size_t layer_count, std::FILE* sink);
  ~Emitter();
  Emitter(const Emitter&) = delete;
  Emitter& operator=(const Emitter&) = delete;
  void add(toolpath::LayerPlan layer);
  void finish(std::string& prefix, std::string& suffix);
  // The prefix finish() will give if every announced layer prints and the tools used and the
  // common layer height stay those of the layers so far (empty before the first printing
  // layer): a digest of the file can begin with it while the layers come (GcodeWriter).
  std::string likely_prefix() const;
  EmitSummary& summary();
  const BodyInfo& info() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// FNV-1a over the body's bytes, from two bases: the slice's UUID depends only on the body.
struct BodyDigest {
  std::uint64_t a = 14695981039346656037ull, b = 0x84222325cbf29ce4ull;
  void update(const char* data, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) {
      a = (a ^ static_cast<unsigned char>(data[i])) * 1099511628211ull;
      b = (b ^ static_cast<unsigned char>(data[i])) * 1099511628211ull;
    }
  }
};

// The flavour's header for a finished body.
std::string make_header(const BodyDigest& body, const Machine& machine, const JobInfo& job,
                        const EmitSummary& summary, const BodyInfo& info, const std::vector<Thumbnail>& thumbnails);

// The thumbnails' comment blocks (Thumbnail's form), each followed by a bare ";" line.
std::string thumbnail_blocks(const std::vector<Thumbnail>& thumbnails);

// Start and end code with {placeholders} substituted (the flavour's default when empty).
std::string start_code(const Machine& machine, const BodyInfo& info);
std::string end_code(const Machine& machine, const BodyInfo& info);

// A tool change: from `previous` to `next` at layer `layer` (from 0), height z mm.
struct ToolChange {
  int previous = 0, next = 0;
  std::size_t layer = 0;
  double z = 0;
  double next_temperature = 0, previous_standby_temperature = 0;
};
// What selects the next tool and sets the temperatures, in the flavour's form (or the machine's
// tool_change_gcode), in two parts: `select` before the E reset, `temperatures` after it.
struct ToolChangeText {
  std::string select, temperatures;
};
ToolChangeText tool_change_code(const Machine& machine, const BodyInfo& info, const ToolChange& change);
// Heats `tool`, which waits at standby, to `temperature` ahead of its change.
std::string preheat_code(const Machine& machine, int tool, double temperature);
// Sets the active `tool`'s temperature (its first layer done: from initial to print).
std::string active_temperature_code(const Machine& machine, int tool, double temperature);

// For comments: one line, no control characters.
std::string one_line(const std::string& text);

}  // namespace hatch3d::gcode::detail
