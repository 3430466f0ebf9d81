// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 5, toolpaths: what each layer prints, in order. Walls along the hatched outlines,
// top and bottom skin (the outermost skin layer with horizontal hatching: line width from the
// white share wanted on the surface, speed for constant flow, DESIGN.md eq. 4-5), sparse infill,
// a prime tower and a skirt; one extruder per layer by colour; travel decisions.
//
// Input: the hatched layers (hatch::hatch_layers; or constant-offset regions for a print
// without hatching), a white-share probe for skins and ToolpathSettings. Output: LayerPlans of
// plain values in millimetres and mm/s, not yet rounded; the G-code stage rounds once.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/progress.h"
#include "core/setting_table.h"
#include "hatch/hatch.h"

namespace hatch3d::toolpath {

using Vec2 = std::array<double, 2>;

// top_skin: the outermost skin under a surface facing up, where horizontal hatching prints the
// tone (without horizontal hatching every skin is `skin`); the hatched bottom skin is `skin`.
enum class Feature : std::uint8_t { wall_outer, wall_inner, skin, fill, prime_tower, skirt, ooze_shield, top_skin };
constexpr std::size_t kFeatureCount = 8;
// The name reports use: WALL-OUTER, WALL-INNER, SKIN, FILL, PRIME-TOWER, SKIRT, OOZE-SHIELD, TOP-SKIN.
const char* feature_name(Feature feature);

// One extrusion path. Segment i runs from points[i] to points[i + 1]; a closed path has one
// more segment, from the last point back to the first.
struct Path {
  Feature feature = Feature::wall_outer;
  bool closed = false;
  std::vector<Vec2> points;
  std::vector<double> width;  // per segment: bead width, mm (0: move without extruding)
  std::vector<double> speed;  // per segment: mm/s
  // The travel from the previous path's end (or the layer's start) to points[0]:
  bool retract = false;          // it crosses an outline (leaves the part): retract first
  std::vector<Vec2> travel_via;  // waypoints of a combed travel inside the part (may be empty)

  std::size_t segment_count() const { return points.size() < 2 ? 0 : points.size() - (closed ? 0 : 1); }
};

struct LayerStats {
  std::size_t hatched_skin_segments = 0;  // horizontal-hatching segments (width from lightness)
  std::size_t clamped_segments = 0;       // of those, speed clamped to [min_speed, max_speed]
  std::size_t retractions = 0;
  double travel_mm = 0;
};

struct LayerPlan {
  std::size_t index = 0;
  double z = 0;       // nozzle height: the layer's top, mm
  double height = 0;  // layer thickness, mm
  hatch::Colour colour = hatch::Colour::black;
  int extruder = 0;         // the one tool of this layer
  std::vector<Path> paths;  // in print order (the prime tower first, so the new tool is primed)
  LayerStats stats;
};

enum class InfillPattern { lines, grid };

struct ToolpathSettings {
  double line_width = 0.35;           // walls, skin and infill, mm
  int wall_count = 2;
  double outer_wall_speed = 15;       // mm/s (the paper's value)
  double inner_wall_speed = 25;
  double skin_speed = 25;
  double infill_speed = 40;
  double first_layer_speed = 15;      // every feature of layer 0 at most this
  double top_skin_thickness = 0.6;    // mm
  double bottom_skin_thickness = 0.6;
  double skin_angle_deg = 45;         // skin lines alternate +angle / -angle by layer
  // Horizontal hatching on the outermost skin layer (eq. 4-5).
  bool horizontal_hatching = true;
  double hatch_line_distance = 0.7;   // d, mm
  double hatch_sampling = 0.4;        // s_h, mm along a line
  double hatch_flow = 0.875;          // c, mm^3/s
  double min_speed = 5, max_speed = 150;  // machine limits for hatched skin lines, mm/s
  bool dense_under_hatched_skin = true;   // the layer under a hatched skin is dense skin
  double infill_density = 0.10;       // 0..1
  InfillPattern infill_pattern = InfillPattern::lines;
  double infill_angle_deg = 45;
  bool connect_infill = true;         // join neighbouring infill lines where the join is inside
  bool combing = true;                // travel inside the part where possible, without retraction
  // Every path is simplified within this distance once it is planned (simplify_path), the outer
  // wall within a tenth of it (there a deviation is an error of the hatching offset, so of the
  // tone: a tenth of the default is the G-code's 1 um); 0: every point of the outlines is printed.
  double max_deviation = 0.01;        // mm
  // Prime tower: a square printed on every layer by that layer's tool, before the part.
  bool prime_tower = true;
  double prime_tower_x = 0, prime_tower_y = 0;  // its centre, in the same frame as the layers
  double prime_tower_size = 15;       // side, mm
  double prime_tower_density = 0.2;   // 0..1: share of its half-width filled with loops, outside in
  // Skirt: loops around the first layer's parts (and the tower).
  int skirt_loops = 1;
  double skirt_distance = 3;          // mm from the parts
  // Ooze shield: one wall around the part on every layer, printed by the layer's tool right
  // after the tower, so what the idle nozzle oozes lands on it, not on the part.
  bool ooze_shield = false;
  double ooze_shield_distance = 2;     // mm outside the convex hull of each layer's outlines
  double ooze_shield_angle_deg = 60;   // steepest lean of the shield wall from vertical
  // Which tool prints which colour: black the darker filament, white the lighter.
  int black_extruder = 0, white_extruder = 1;
  ProgressCallback progress;
};

// Throws InputError(setting, reason) for absurd settings.
void validate(const ToolpathSettings& settings);

// Eq. 5: cross-section of a bead of width w and height h: pi (h/2)^2 + h (w - h) for w >= h,
// pi (w/2)^2 for w < h. mm^2.
double bead_area(double width, double height);

// The white share wanted (DESIGN.md's L: what shows of the light filament; tone::ToneMap of the
// texture's tone) at (x, y) on the surface nearest above (upward) or below z, by a vertical ray;
// nullopt where the ray meets nothing (then 0.5).
using SkinLightness = std::function<std::optional<double>(double x, double y, double z, bool upward)>;

// Per layer index: the ooze shield's ring (convex, counter-clockwise; empty: none).
using OozeShields = std::vector<std::vector<Vec2>>;

// Plans layers [begin, end) of `layers` (all of them by default), in parallel after the skin
// areas are known, and returns their plans. A layer's skin depends on the layers around it:
// for the plans of a range to equal those of the whole stack, `layers` must hold at least
// skin_context_layers() layers on each side of the range, wherever the stack has them. The
// skirt goes on the layer whose index is 0 (around the shield too). With settings.ooze_shield,
// `shields` gives every layer's shield (ooze_shields over the whole stack); if null, they are
// made from `layers` alone, which is right only when `layers` is the whole stack.
std::vector<LayerPlan> plan_toolpaths(const std::vector<hatch::HatchedLayer>& layers, const SkinLightness& lightness,
                                      const ToolpathSettings& settings, std::size_t begin = 0,
                                      std::size_t end = static_cast<std::size_t>(-1), const OozeShields* shields = nullptr);

// The ooze shield of every layer of a stack from the points of each layer's outlines
// (layer_points[i], layer i's, bottom up) and the layers' heights: each shield holds its
// layer's convex hull grown by ooze_shield_distance and, from the top down, the shield above
// shrunk by that layer's height · tan(ooze_shield_angle), so the wall stands on itself.
// Layers with nothing at or above them get no shield.
OozeShields ooze_shields(const std::vector<std::vector<Vec2>>& layer_points, const std::vector<double>& layer_heights,
                         const ToolpathSettings& settings);

// Convex hull of points, counter-clockwise (decided with exact predicates).
std::vector<Vec2> convex_hull(const std::vector<Vec2>& points);

// How many layers above and below a layer decide its skins, for layers no thinner than
// `thinnest_layer` mm.
std::size_t skin_context_layers(const ToolpathSettings& settings, double thinnest_layer);

// Building blocks, public for tests and the preview.

// Parallel lines at `angle_deg` spaced `spacing` apart (one passes through `phase` along the
// normal), clipped to the regions: the pieces inside, as 2-point segments ordered along each line.
std::vector<std::array<Vec2, 2>> clip_lines(const std::vector<polygon::Region>& regions, double angle_deg,
                                            double spacing, double phase = 0);

// Drops the points of `path` that lie within max_deviation (mm) of the path without them
// (Douglas-Peucker): the first and last points and every point where the width or the speed
// changes stay, and no old point ends farther than max_deviation from the new path. A loop that
// would keep fewer than three points, and max_deviation <= 0, leave the path as it is.
void simplify_path(Path& path, double max_deviation);

// Whether the straight travel a -> b crosses any boundary of the regions.
bool crosses_boundary(const std::vector<polygon::Region>& regions, const Vec2& a, const Vec2& b);

// The toolpath settings, declared once (settings_table.cpp): keys, ranges, meanings.
const settings::Table<ToolpathSettings>& settings_table();

}  // namespace hatch3d::toolpath
