// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 7, the print job: everything `slice`, `preview` and `study` share between reading a mesh
// and handing on layer plans. The settings read into each stage's own struct (with the checks
// that involve several settings), the tone of an outline point, and the windowed loop that
// slices, hatches and plans the layers in order, with the plain reference print and the ooze
// shield's pass beside it.
//
// Input: settings::Settings (defaults, a profile, overrides), a TexturedMesh and its MeshTones.
// Output: plain stage structs, and each layer's toolpath::LayerPlan handed to a sink in order.
// It knows every stage before it and none after (render, the CLI).
#pragma once
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/colour.h"
#include "core/progress.h"
#include "gcode/gcode.h"
#include "hatch/hatch.h"
#include "mesh/mesh.h"
#include "settings/settings.h"
#include "slice/slice.h"
#include "texture/texture.h"
#include "tone/tone.h"
#include "toolpath/toolpath.h"

namespace hatch3d::pipeline {

// ---- Profiles -----------------------------------------------------------------------------

// A profile argument as a file path: NAME (no '/', no ".json") is the shipped data/profiles/NAME.json.
// Throws InputError(name, ...) listing the shipped profiles when there is no such one.
std::string profile_path(const std::string& profile);
// The names of the shipped profiles, sorted.
std::vector<std::string> shipped_profiles();
// A shipped profile as `hatch3d profiles` lists it: its file's name, the printer's name and
// description, and what its settings say of the machine.
struct ProfileInfo {
  std::string id, name, description, flavour;
  double width = 0, depth = 0, height = 0, filament_diameter = 0;
};
// Throws InputError(file, reason) for a profile that does not read.
std::vector<ProfileInfo> shipped_profile_infos();
// The defaults, then the profile (if not empty), then each "key=value" override in order.
// Throws InputError naming the file or the override.
settings::Settings read_settings(const std::string& profile, const std::vector<std::string>& overrides);

// ---- Each stage's settings ----------------------------------------------------------------
// Each throws InputError(where the offending setting was set, reason) for settings that do not
// fit together (e.g. a layer thicker than the nozzle).

slice::SliceOptions slice_options(const settings::Settings& s);
// With a calibration that holds a sag table (the sag sweep's fit), that table is eq. 1's sag
// model unless the setting sag_table is given.
hatch::HatchSettings hatch_settings(const settings::Settings& s);
// The calibration the setting `calibration` names (read from its file), or none when it is empty.
// Throws InputError(the file, reason).
tone::Calibration calibration(const settings::Settings& s);
texture::ToneOptions tone_options(const settings::Settings& s);

// Which extruder holds the darker filament (it prints the black layers) and which the lighter,
// from extruder0.colour and extruder1.colour. Throws InputError when they are equally light.
struct Filaments {
  int dark_extruder = 0, light_extruder = 1;
  colour::Srgb dark = tone::kDefaultDark, light = tone::kDefaultLight;
};
Filaments filaments(const settings::Settings& s);
// Makes `extruder` (0 or 1) the one with the darker filament: when the other holds it, the two
// extruders' filament settings change places (colour, material and the material's three
// temperatures), each recorded with `origin` as where it was set. Throws InputError(origin, ...)
// for another extruder number.
void put_black_on(settings::Settings& s, int extruder, const std::string& origin);
// The tone model (tone_model, tone_range, the filaments' colours) for tones of `source`.
tone::ToneSettings tone_settings(const settings::Settings& s, texture::ToneSource source);
gcode::Machine machine(const settings::Settings& s);
// The prime tower's position is a bed position in the settings; here it is moved into the
// layers' frame (minus the machine's origin).
toolpath::ToolpathSettings toolpath_settings(const settings::Settings& s, const gcode::Machine& machine);
// Where the prime tower's centre goes on the bed ("auto" resolved), bed coordinates.
std::array<double, 2> prime_tower_on_bed(const settings::Settings& s);

// All of a print's stage settings, read once.
struct PrintSetup {
  settings::Settings settings;
  slice::SliceOptions slicing;
  hatch::HatchSettings hatching;  // already without_hatching when `hatched` is false
  gcode::Machine printer;
  toolpath::ToolpathSettings planning;
  bool hatched = true;  // the setting hatching
};
PrintSetup print_setup(settings::Settings s);

// A model larger than the machine is refused before the long part (the exact check of every bead
// against the build volume, nozzle offsets and all, comes when the G-code is written). Throws
// InputError(path, reason).
void check_model_fits(const mesh::TexturedMesh& mesh, const gcode::Machine& printer, const std::string& path);
// Warnings for a model too small to print as meant: under three layers tall, or under three line
// widths across (a file in metres read as mm, say), each with what to do.
std::vector<std::string> size_warnings(const mesh::TexturedMesh& mesh, const PrintSetup& setup);

// The convex hull of the mesh's vertices seen from above (x, y), in the layers' frame: every
// layer's outlines lie inside it, and every ooze shield inside it grown by the shield's distance.
std::vector<std::array<double, 2>> part_footprint(const mesh::TexturedMesh& mesh);
// How far the prime tower keeps from that footprint: skirt_distance, plus the shield's distance
// and a line width with an ooze shield.
double prime_tower_clearance(const toolpath::ToolpathSettings& planning);

struct TowerPlacement {
  std::array<double, 2> on_bed{};  // the tower's centre, bed coordinates
  std::string where;               // "given", or the place auto chose: "back right", "front left", "back" ...
  bool moved = false;              // auto chose another place than its usual (25 mm inside the back right)
};
// Puts the prime tower where it keeps prime_tower_clearance from the part on every layer (from
// every triangle's shadow; with an ooze shield, from part_footprint) and stays on the bed, and sets setup.planning's tower position. With prime_tower_x and _y auto:
// the first place that is clear of the bed's four corners (back right, back left, front right,
// front left; 25 mm in, then as close to the edge as the tower's skirt allows), then the middles
// of its edges; none clear: InputError(path, reason). A position given is only checked: too
// close, InputError naming the setting. Without a tower nothing changes.
TowerPlacement place_prime_tower(PrintSetup& setup, const mesh::TexturedMesh& mesh, const std::string& path);

// ---- Several models on one plate ---------------------------------------------------------

// A part's extent seen from above, as loaded: {min x, min y}, {max x, max y} (mm).
using PartBox = std::array<std::array<double, 2>, 2>;
// Where each part goes when several share the plate: rows of parts, part_spacing between their
// boxes, the deepest first; of the row widths that fit the bed, the one that keeps the group
// squarest on it (leaving its corners free for the prime tower), the group centred where one model
// would be (object_x, object_y). Returns each part's move in x and y (mesh::move_on_plate), in
// the layers' frame. The group keeps the skirt's (and ooze shield's) room from the bed's edges.
// Throws InputError(where, reason) when the parts do not fit side by side.
std::vector<std::array<double, 2>> arrange_parts(const std::vector<PartBox>& boxes, const PrintSetup& setup,
                                                 const std::string& where);

// ---- Tones on outlines --------------------------------------------------------------------

// The texture's tone at fraction t along an outline segment (its UV interpolated between the
// segment's end UVs, in the segment's own face); 0.5 on a segment that closes a gap (no face).
hatch::LightnessAt outline_tone(const mesh::TexturedMesh& mesh, const texture::MeshTones& tones);
// The slope and facing of a mesh triangle, for the calibration's curves; and of every triangle.
tone::Surface surface_of_triangle(const mesh::TexturedMesh& mesh, std::uint32_t triangle);
std::vector<tone::Surface> triangle_surfaces(const mesh::TexturedMesh& mesh);
// The white share wanted there: that tone through the tone model (with a calibration, for the
// surface of the segment's face).
hatch::LightnessAt white_share_on_outlines(const mesh::TexturedMesh& mesh, const texture::MeshTones& tones,
                                           const tone::ToneMap& tone_map);

// ---- The windowed print job ---------------------------------------------------------------

struct PlanTotals {
  std::size_t hatched_skin_segments = 0;
  std::size_t clamped_segments = 0;
};

using PlanSink = std::function<void(toolpath::LayerPlan&&)>;

// The layers per window of plan_layers (at least: a window holds at least twice the skin
// context, 24 layers at 0.05 mm). 16 keeps both cores as busy as 32 did (the stages are
// parallel over a window's layers) and the peak memory lower: 200k sphere 60 -> 53.5 MB, for
// about 3 % more CPU (each window rebuilds its context layers' boundary indices).
constexpr std::size_t kLayerWindow = 16;
// The layers per window for a stack whose skins look `context_layers` up and down: at least
// twice as many, so that the context layers rebuilt per window stay half the window's own.
constexpr std::size_t layer_window(std::size_t context_layers) {
  return context_layers * 2 > kLayerWindow ? context_layers * 2 : kLayerWindow;
}

// Slices, hatches and plans every layer of `slicer` and gives each plan to `sink`, in order; with
// `plain_sink`, also the same print without hatching (for the report's estimate). Layers are
// independent once sliced, except that a layer's skins look at its neighbours: a window of
// kLayerWindow layers at a time (each stage parallel over the window), with its neighbours as
// context, keeps the memory of a few windows however tall the print. Slice diagnostics go to
// `report`. `probe`, the skins' ray index of `mesh`, may be built beforehand beside other serial
// set-up work (as `slice` does beside the slicer's); without one it is built here, beside the first
// window's slicing and hatching.
PlanTotals plan_layers(const mesh::TexturedMesh& mesh, const texture::MeshTones& tones, const tone::ToneMap& tone_map,
                       const slice::Slicer& slicer, const PrintSetup& setup, const PlanSink& sink, const PlanSink& plain_sink,
                       slice::SliceReport& report, const ProgressCallback& progress,
                       const texture::VerticalProbe* probe = nullptr);

}  // namespace hatch3d::pipeline
