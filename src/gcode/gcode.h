// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 6, G-code: layer plans to a file a dual-nozzle printer runs, and the estimate of how
// long it takes. Coordinates are rounded here, once, to 1 um; E from the bead cross-section
// (DESIGN.md eq. 5) and the filament diameter; feedrates in mm/min.
//
// Input: toolpath::LayerPlans and a Machine. Output: the G-code file (written to a temporary
// and renamed: a failure leaves nothing) and an EmitSummary with the same numbers as the
// header. estimate_print gives the summary without writing anything.
#pragma once
#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/progress.h"
#include "core/setting_table.h"
#include "toolpath/toolpath.h"

namespace hatch3d::gcode {

// The firmware the file is written for: its tool changes, temperature commands, start and end
// code and header (README "Firmware flavours" names the documents each follows).
//  marlin:         T<n>, M104/M109 (T<n> for another tool), M82/M83; the RepRap/Marlin header
//  griffin:        Ultimaker 3/S5: Marlin's commands under Cura's Griffin header
//  klipper:        T<n> as the printer's own macros (Klipper has none built in), M104/M109 T<n>
//  reprapfirmware: M568 P<n> S<active> R<standby> tool temperatures, T<n> (the firmware runs
//                  its tool-change macros and puts the old tool to standby), M116 to wait
enum class Flavour { marlin, griffin, klipper, reprapfirmware };

// The comments viewers and hosts read: prusa (PrusaSlicer's and OrcaSlicer's G-code viewers:
// ;LAYER_CHANGE, ;Z:, ;HEIGHT:, ;WIDTH: and ;TYPE: with PrusaSlicer's role names) or cura (;TYPE:
// with Cura's names, as Cura's viewer and the Ultimaker firmware read them). Both keep ;LAYER:n,
// which hosts (OctoPrint's layer display) count. automatic: cura for griffin, else prusa.
enum class Comments { automatic, prusa, cura };

struct Extruder {
  double nozzle_diameter = 0.4;      // mm
  double filament_diameter = 1.75;   // mm
  double print_temperature = 210;    // C
  double initial_temperature = 210;  // C, for the first layer it prints
  double standby_temperature = 175;  // C, while the other tool prints
  double heat_up_rate = 1.4;         // C/s: when to start heating before the tool is needed
  double offset_x = 0, offset_y = 0; // nozzle offset from the first nozzle, mm
  double retraction_distance = 6.5;  // mm of filament
  double retraction_speed = 25;      // mm/s
  double tool_change_retraction = 16;  // mm of filament, before a tool change
  double prime_after_change = 0;     // extra mm of filament pushed after a tool change
  std::string material = "PLA";
  std::string name;                  // e.g. "AA 0.4"
};

struct Machine {
  Flavour flavour = Flavour::marlin;
  Comments comments = Comments::automatic;
  std::string name = "generic dual-extruder Marlin";
  double width = 220, depth = 220, height = 250;  // build volume, mm
  double origin_x = 110, origin_y = 110;  // where the layers' (0, 0) goes on the bed
  bool origin_at_center = false;  // bed x, y run from -width/2 to width/2 (-depth/2..) instead of from 0
  double acceleration = 3000;    // mm/s^2, printing and travel
  double jerk = 20;              // mm/s: the largest instant speed change at a corner (classic jerk)
  double max_speed_xy = 300, max_speed_z = 40, max_speed_e = 45;  // mm/s
  double travel_speed = 150;     // mm/s
  double z_speed = 10;           // mm/s
  double z_hop = 0;              // mm lifted on retracted travel (0: none)
  double min_travel_for_retraction = 1.5;  // mm: shorter travels never retract
  bool relative_e = false;       // M83 and G92 E0 every layer (default absolute, M82)
  bool apply_nozzle_offsets = true;  // shift each tool's coordinates by minus its offset
  double bed_temperature = 60;
  double fan_speed = 1.0;        // 0..1, from fan_layer on
  int fan_layer = 1;
  std::string start_code, end_code;  // with {placeholders}, see start_end_code.cpp
  // Replaces the flavour's tool selection and temperatures at a change (retraction, lift, the E
  // reset and, on reprapfirmware, setting back the standby temperature its pre-heat raised stay
  // hatch3d's), with {previous}, {next}, {layer}, {z}, {next_temperature},
  // {previous_standby_temperature} and the start code's placeholders; empty: the flavour's.
  std::string tool_change_code;
  // Pictures of the print for the header, "WxH,WxH" (thumbnail_sizes); empty: none.
  std::string thumbnails;
  std::vector<Extruder> extruders = std::vector<Extruder>(2);
};

// The sizes a `thumbnails` setting asks for: "300x300,32x32" gives {300, 300}, {32, 32}; empty
// text gives none. Throws InputError("thumbnails", reason) for anything else, or a side outside
// 8..1024 pixels.
std::vector<std::array<int, 2>> thumbnail_sizes(const std::string& text);

// A picture of the print, PNG bytes, written into the header in the form PrusaSlicer writes and
// hosts read (OctoPrint's thumbnail plugins, Moonraker for the slicers it knows):
// "; thumbnail begin WxH LEN", the base64 text in lines of at most 78 characters, "; thumbnail end".
struct Thumbnail {
  int width = 0, height = 0;
  std::string png;
};

// The comment style in force: `comments`, automatic resolved by the flavour.
Comments comment_style(const Machine& machine);
// A feature's ;TYPE: name in that style.
const char* type_name(toolpath::Feature feature, Comments style);

// Throws InputError(setting, reason) for absurd machines (and for plans with a tool it lacks).
void validate(const Machine& machine);

// Where the layers' (0, 0) goes on the bed: the bed's centre (0 for a bed whose origin is its
// centre) plus the object's offset from it. Written once: the writer applies it, the preview's
// G-code reader undoes it.
std::array<double, 2> model_origin_on_bed(double width, double depth, bool origin_at_center, double object_x,
                                          double object_y);

struct EmitSummary {
  std::size_t layers = 0;                      // written: up to the last layer that prints
  std::size_t tool_changes = 0;
  std::size_t lines = 0;                       // lines of G-code written
  std::size_t bytes = 0;                       // size of the file written
  double peak_lines_per_second = 0;            // the most moves in any one second of a layer
  double time_s = 0;                           // estimated print time (trapezoidal, with jerk)
  std::array<double, toolpath::kFeatureCount> feature_time_s{};  // by toolpath::Feature
  double travel_time_s = 0, retract_time_s = 0, tool_change_time_s = 0;
  std::vector<double> filament_mm, filament_mm3;  // per extruder
  std::vector<double> layer_time_s;               // per layer
  std::array<double, 3> min{}, max{};             // bounding box of extruding moves, bed coordinates
  std::size_t retractions = 0;
};

// A mesh file the print was sliced from, and how it was placed (mesh::placement_text; empty:
// not recorded), for the header's ";Source:" and ";Placement:" lines.
struct SourceFile {
  std::string path, placement;
};

struct JobInfo {
  std::vector<SourceFile> sources;     // the mesh files, in order
  std::vector<std::string> settings;   // "key = value" lines, written as comments at the end
  ProgressCallback progress;
};

// Writes G-code layer by layer, so a print of any size needs the memory of a few layers only:
// the layers' text goes to an anonymous temporary file, and finish() writes the header (which
// needs the totals), the start code, the layers and the end code into a temporary beside `path`
// that is renamed over it. Layers come in order, exactly `layer_count` of them. With an empty
// `path` nothing is written: the same numbers, for an estimate. A writer that is destroyed
// before finish() (an exception) leaves no file behind.
class GcodeWriter {
 public:
  GcodeWriter(std::string path, Machine machine, JobInfo job, std::size_t layer_count);
  ~GcodeWriter();
  GcodeWriter(const GcodeWriter&) = delete;
  GcodeWriter& operator=(const GcodeWriter&) = delete;
  // Throws InputError(path, reason) for a layer that cannot be printed.
  void add(toolpath::LayerPlan layer);
  // Throws InputError(path, reason) for a print that cannot be (nothing to print, too large).
  // `thumbnails` go into the header (pictures made from the same layers, by the caller).
  EmitSummary finish(const std::vector<Thumbnail>& thumbnails = {});

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// All at once: writes `path` (atomically). Throws InputError(path, reason) if it cannot.
EmitSummary write_gcode(const std::string& path, const std::vector<toolpath::LayerPlan>& layers,
                        const Machine& machine, const JobInfo& job);

// The same numbers without writing anything.
EmitSummary estimate_print(const std::vector<toolpath::LayerPlan>& layers, const Machine& machine);

// The machine's settings and extruder `index`'s (keys extruderN.*), declared once
// (settings_table.cpp): keys, ranges, meanings.
const settings::Table<Machine>& settings_table();
settings::Table<Extruder> extruder_settings_table(int index);

}  // namespace hatch3d::gcode
