// SPDX-License-Identifier: GPL-3.0-or-later
// Previews of sliced layers: each layer's loops drawn in mm with every segment in the grey of
// the lightness sampled there, one HTML page with a layer slider (and optionally one SVG per
// layer), and outlines.json, the per-layer counts and areas a reader or a script can check.
//
// Input: a LayerStack from slice_mesh (or built by hand) and a SegmentTone. Output: strings, or
// files written atomically. Deterministic: the same input gives byte-identical files.
#pragma once
#include <cstddef>
#include <functional>
#include <optional>
#include <string>

#include "core/progress.h"
#include "slice/slice.h"

namespace hatch3d::preview {

// Lightness in [0, 1] at fraction t (0 its first point, 1 its last) along a segment that lies in
// a face; never asked for gap segments (triangle == slice::kNone), which are drawn dashed red.
// Short segments are asked once at t = 0.5; long ones at the middle of each of their pieces.
using SegmentTone = std::function<double(const slice::OutlineSegment&, double t)>;

// The layers to show: indices begin .. end - 1 of LayerStack::layers.
struct LayerRange {
  std::size_t begin = 0;
  std::size_t end = 0;
};

// The area every picture shows, in mm: the shown outlines' bounding box plus a margin, the same
// for all layers so that stepping through them does not shift the drawing.
struct Frame {
  double x_min = -1, y_min = -1, x_max = 1, y_max = 1;
};
Frame picture_frame(const slice::LayerStack& stack, LayerRange range);

// One layer as an <svg> element in mm with +y up: outer loops thick, holes thin, gaps dashed red.
std::string layer_svg(const slice::Layer& layer, const Frame& frame, const SegmentTone& tone);

// A self-contained page: the layers of `range` as inline SVGs, a slider to pick one.
std::string outlines_html(const slice::LayerStack& stack, LayerRange range, const SegmentTone& tone,
                          const std::string& title);

// What outlines.json says besides the layers.
struct SummaryInfo {
  std::string mesh_path;
  slice::SliceOptions settings;         // progress is ignored
  std::optional<double> mesh_volume_mm3;  // the loader's, empty for open meshes
};

// outlines.json: per layer index, z, extent, loop, point and polygon counts, signed area and
// skipped open outlines; totals over the range, sum(area * thickness) beside the mesh volume,
// and the slicer's report without its timings (they would make the file differ run to run).
std::string outlines_json(const slice::LayerStack& stack, LayerRange range, const SummaryInfo& info);

struct WriteOptions {
  bool svg_per_layer = false;  // also DIR/layer_NNNN.svg for every layer of the range
  ProgressCallback progress;
};

// Creates `dir` if missing and writes outlines.html (and layer SVGs), then outlines.json last,
// so that its presence means the set is complete. Throws InputError(dir or file, reason).
void write_outlines(const std::string& dir, const slice::LayerStack& stack, LayerRange range,
                    const SegmentTone& tone, const SummaryInfo& info, const WriteOptions& options = {});

}  // namespace hatch3d::preview
