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
#include <utility>

#include "apps/hatch3d/commands.h"
#include "apps/hatch3d/mesh_options.h"
#include "apps/hatch3d/progress_bar.h"
#include "apps/hatch3d/slice_options.h"
#include "apps/hatch3d/settings_options.h"
#include "core/error.h"
#include "preview/outlines.h"
#include "slice/slice.h"

namespace hatch3d::cli {
namespace {

struct SliceOutlinesOptions {
  std::string dir;
  SliceCliOptions slicing;
  SettingsOptions settings;
  bool svg = false;
  bool timings = false;
};

int run_slice_outlines(const MeshOptions& mesh_options, const SliceOutlinesOptions& o) {
  // Every setting is checked before the (possibly long) load, and before DIR is touched.
  const mesh::LoadOptions load = mesh_options.load_options();
  settings::Settings values = read_settings(o.settings);
  apply_tone_options(mesh_options, values);
  apply_slice_options(o.slicing, values);
  const texture::ToneOptions tone = pipeline::tone_options(values);
  slice::SliceOptions settings = pipeline::slice_options(values);
  const RequestedLayers requested = parse_layers(o.slicing.layers);
  if (o.dir.empty()) throw InputError("-o", "an output folder is required");

  mesh::TexturedMesh m;
  texture::MeshTones tones;
  slice::LayerStack stack;
  preview::LayerRange range;
  {
    ProgressBar bar(mesh_options.quiet);
    LoadedMesh loaded = load_with_tones(mesh_options, load, tone, bar.callback());
    m = std::move(loaded.mesh);
    tones = std::move(loaded.tones);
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
    preview::write_outlines(o.dir, stack, range, pipeline::outline_tone(m, tones), info, write);
  }
  print_warnings(mesh_options, m.report.warnings);
  print_warnings(mesh_options, tones.warnings);
  print_warnings(mesh_options, slice::warning_summary(stack.report));
  if (o.timings) {
    print_timings(m.report.timings_s);
    print_timings(stack.report.timings_s);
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
  add_slice_options(*sub, o->slicing, "draw");
  add_settings_options(*sub, o->settings);
  sub->add_flag("--svg", o->svg, "Also write DIR/layer_NNNN.svg for every layer drawn");
  sub->add_flag("--timings", o->timings, "Print the wall time of each loading and slicing step on stderr");
  return {sub, [mesh, o]() -> int {
            return run_reporting_errors_for(mesh->path, [&]() { return run_slice_outlines(*mesh, *o); });
          }};
}

}  // namespace hatch3d::cli
