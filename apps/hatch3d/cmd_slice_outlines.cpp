// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d slice-outlines MESH -o DIR: slices the mesh and writes pictures of its layer outlines
// (grey by sampled lightness) and outlines.json, their counts and areas.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "apps/hatch3d/commands.h"
#include "apps/hatch3d/mesh_options.h"
#include "apps/hatch3d/progress_bar.h"
#include "core/error.h"
#include "preview/outlines.h"
#include "slice/slice.h"

namespace hatch3d::cli {
namespace {

struct SliceOutlinesOptions {
  std::string dir;
  double layer_height = 0.1;
  std::optional<double> first_layer_height;  // default: the layer height
  double plane_position = 0.5;
  double max_gap_mm = 0.5;
  std::string layers;  // "A:B", inclusive; empty: all
  bool svg = false;
  bool timings = false;
};

// Thicker than 10 mm is no FDM layer: most likely a unit mix-up (metres, or microns typed as mm).
void check_height(const char* name, double h) {
  if (!(h > 0.0 && h <= 10.0)) throw InputError(name, "must be greater than 0 and at most 10 mm");
}

slice::SliceOptions slice_options(const SliceOutlinesOptions& o) {
  slice::SliceOptions s;
  check_height("--layer-height", o.layer_height);
  s.layer_height = o.layer_height;
  s.first_layer_height = o.first_layer_height.value_or(o.layer_height);
  check_height("--first-layer-height", s.first_layer_height);
  if (!(o.plane_position >= 0.0 && o.plane_position <= 1.0)) {
    throw InputError("--plane-position", "must lie in [0, 1] (0: the layer's bottom, 1: its top)");
  }
  s.plane_position = o.plane_position;
  if (!(o.max_gap_mm >= 0.0) || !std::isfinite(o.max_gap_mm)) throw InputError("--max-gap", "must be a finite number >= 0");
  s.max_gap_mm = o.max_gap_mm;
  return s;
}

// "A:B" (both inclusive, 0-based), "A:" (A to the top), ":B", or "A" (one layer).
struct RequestedLayers {
  bool given = false;
  std::size_t first = 0;
  std::optional<std::size_t> last;
};

std::optional<std::size_t> parse_index(const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 9) return std::nullopt;
  return static_cast<std::size_t>(std::stoul(text));
}

RequestedLayers parse_layers(const std::string& text) {
  RequestedLayers r;
  if (text.empty()) return r;
  r.given = true;
  const auto colon = text.find(':');
  const std::string a = text.substr(0, colon);
  const std::string b = colon == std::string::npos ? a : text.substr(colon + 1);
  const auto bad = [&text]() {
    return InputError("--layers", "expected A:B, A:, :B or A with layer indices counted from 0, got '" + text + "'");
  };
  if (!a.empty()) {
    const auto first = parse_index(a);
    if (!first) throw bad();
    r.first = *first;
  } else if (colon == std::string::npos) {
    throw bad();
  }
  if (!b.empty()) {
    r.last = parse_index(b);
    if (!r.last) throw bad();
    if (*r.last < r.first) throw InputError("--layers", "the last layer comes before the first in '" + text + "'");
  }
  return r;
}

preview::LayerRange layer_range(const RequestedLayers& r, std::size_t count) {
  if (!r.given) return {0, count};
  if (r.first >= count || (r.last && *r.last >= count)) {
    throw InputError("--layers", "outside the layers: this mesh has " + std::to_string(count) + " layers (0 to " +
                                     std::to_string(count ? count - 1 : 0) + ")");
  }
  return {r.first, r.last ? *r.last + 1 : count};
}

int run_slice_outlines(const MeshOptions& mesh_options, const SliceOutlinesOptions& o) {
  // Every setting is checked before the (possibly long) load, and before DIR is touched.
  mesh::LoadOptions load = mesh_options.load_options();
  const texture::ToneOptions tone = mesh_options.tone_options();
  slice::SliceOptions settings = slice_options(o);
  const RequestedLayers requested = parse_layers(o.layers);
  if (o.dir.empty()) throw InputError("-o", "an output folder is required");

  mesh::TexturedMesh m;
  texture::MeshTones tones;
  slice::LayerStack stack;
  preview::LayerRange range;
  {
    ProgressBar bar(mesh_options.quiet);
    load.progress = bar.callback();
    m = mesh::load_mesh(mesh_options.path, load);
    if (load.progress) load.progress("reading textures", 1.0);
    tones = texture::prepare_tones(m, tone);
    // The same rule as slice_mesh: a bad range fails here, before slicing.
    layer_range(requested, slice::layer_planes(m.report.bbox_mm[1][2], settings).size());
    settings.progress = bar.callback();
    stack = slice::slice_mesh(m, settings);
    range = layer_range(requested, stack.layers.size());
    preview::SummaryInfo info{mesh_options.path, settings, m.report.volume_mm3};
    info.settings.progress = nullptr;
    preview::WriteOptions write;
    write.svg_per_layer = o.svg;
    write.progress = bar.callback();
    preview::write_outlines(o.dir, stack, range, preview::mesh_segment_tone(m, tones), info, write);
  }
  if (!mesh_options.quiet) {
    for (const auto& w : m.report.warnings) std::cerr << "warning: " << mesh_options.path << ": " << w << "\n";
    for (const auto& w : tones.warnings) std::cerr << "warning: " << mesh_options.path << ": " << w << "\n";
    for (const auto& d : stack.report.diagnostics) std::cerr << "warning: " << mesh_options.path << ": " << d << "\n";
  }
  if (o.timings) {
    for (const auto& [step, seconds] : m.report.timings_s) std::fprintf(stderr, "time: %-20s %8.3f s\n", step.c_str(), seconds);
    for (const auto& [step, seconds] : stack.report.timings_s) std::fprintf(stderr, "time: %-20s %8.3f s\n", step.c_str(), seconds);
  }
  return 0;
}

}  // namespace

Command add_slice_outlines_command(CLI::App& app) {
  auto mesh = std::make_shared<MeshOptions>();
  auto o = std::make_shared<SliceOutlinesOptions>();
  CLI::App* sub = app.add_subcommand(
      "slice-outlines", "Slice a mesh and write its layer outlines, grey by lightness: DIR/outlines.html and outlines.json");
  add_mesh_options(*sub, *mesh);
  sub->add_option("-o,--output", o->dir, "Output folder (created if missing)")->required();
  sub->add_option("--layer-height", o->layer_height, "Layer height in mm")->capture_default_str();
  sub->add_option_function<double>(
      "--first-layer-height", [o](const double& h) { o->first_layer_height = h; },
      "Height of the first layer in mm (default: the layer height)");
  sub->add_option("--plane-position", o->plane_position, "Where each layer is sliced: 0 its bottom, 1 its top")
      ->capture_default_str();
  sub->add_option("--max-gap", o->max_gap_mm, "Open outlines whose ends lie closer (mm) are closed")->capture_default_str();
  sub->add_option("--layers", o->layers, "Layers to draw: A:B (inclusive, from 0), A:, :B or A (default: all)");
  sub->add_flag("--svg", o->svg, "Also write DIR/layer_NNNN.svg for every layer drawn");
  sub->add_flag("--timings", o->timings, "Print the wall time of each loading and slicing step on stderr");
  return {sub, [mesh, o]() -> int {
            return run_reporting_errors_for(mesh->path, [&]() { return run_slice_outlines(*mesh, *o); });
          }};
}

}  // namespace hatch3d::cli
