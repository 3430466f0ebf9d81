// SPDX-License-Identifier: GPL-3.0-or-later
// Previews of hatched layers: each layer's resolved regions filled in the layer's colour (black
// or white) over the mid-blue background, its slice outline as a thin orange line and its
// displaced loops before resolution dotted red; one HTML page with a layer slider (and
// optionally one SVG per layer), and hatched.json, the per-layer hatching statistics and areas.
//
// Input: a LayerStack from slice_mesh and the HatchedLayers hatch_layers made of the layers of a
// range (hatched[k] is stack.layers[range.begin + k]). Output: strings, or files written
// atomically. Deterministic: the same input gives byte-identical files.
#pragma once
#include <string>
#include <vector>

#include "core/progress.h"
#include "hatch/hatch.h"
#include "preview/outlines.h"
#include "slice/slice.h"

namespace hatch3d::preview {

// The range clamped to the stack. Throws std::invalid_argument unless `hatched` holds one layer
// per layer of the clamped range, with the same indices.
LayerRange hatched_range(const slice::LayerStack& stack, const std::vector<hatch::HatchedLayer>& hatched, LayerRange range);

// The area every hatched picture shows: slice outlines, displaced loops and regions of the
// range, with picture_frame's margin.
Frame hatched_frame(const slice::LayerStack& stack, const std::vector<hatch::HatchedLayer>& hatched, LayerRange range);

// One hatched layer as an <svg> element in mm with +y up. `slice_layer` is the layer it was made
// from (its outline is drawn thin), or nullptr.
std::string hatched_layer_svg(const hatch::HatchedLayer& layer, const slice::Layer* slice_layer, const Frame& frame);

// A self-contained page: the hatched layers as inline SVGs, a slider to pick one, a checkbox to
// hide the displaced loops. Throws std::invalid_argument unless hatched has one layer per range layer.
std::string hatched_html(const slice::LayerStack& stack, const std::vector<hatch::HatchedLayer>& hatched,
                         LayerRange range, const std::string& title);

// What hatched.json says besides the layers.
struct HatchedInfo {
  std::string mesh_path;
  slice::SliceOptions slice;  // progress is ignored
  hatch::HatchSettings hatch;
};

// Signed area of the resolved regions (outers minus holes), in mm^2.
double regions_area(const std::vector<hatch::Region>& regions);

// hatched.json: per layer index, z, extent, colour, the displacement statistics (samples,
// shortcut and bevelled corners, dropped samples, collapsed loops, offset range), displaced
// loops, resolved rings, regions and holes, the resolved area beside the slice's; totals over
// the range. Throws std::invalid_argument unless hatched has one layer per range layer.
std::string hatched_json(const slice::LayerStack& stack, const std::vector<hatch::HatchedLayer>& hatched,
                         LayerRange range, const HatchedInfo& info);

// Creates `dir` if missing and writes hatched.html (and DIR/hatched_NNNN.svg per layer with
// svg_per_layer), then hatched.json last, so that its presence means the set is complete.
// Throws InputError(dir or file, reason).
void write_hatched(const std::string& dir, const slice::LayerStack& stack, const std::vector<hatch::HatchedLayer>& hatched,
                   LayerRange range, const HatchedInfo& info, const WriteOptions& options = {});

}  // namespace hatch3d::preview
