// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d hatch-outlines MESH -o DIR: slices the mesh, displaces every layer's outlines by the
// white share the tone model asks of the texture's tone (eq. 1-3), resolves them by positive
// winding, and writes pictures of the hatched layers in their colours and hatched.json, their
// statistics and areas. Settings come from --profile and --set as for `slice`; the hatching and
// slicing options below override them where given.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/hatch3d/commands.h"
#include "apps/hatch3d/mesh_options.h"
#include "apps/hatch3d/progress_bar.h"
#include "apps/hatch3d/slice_options.h"
#include "apps/hatch3d/settings_options.h"
#include "core/error.h"
#include "hatch/hatch.h"
#include "preview/hatched.h"
#include "preview/outlines.h"
#include "slice/slice.h"

namespace hatch3d::cli {
namespace {

struct HatchOutlinesOptions {
  std::string dir;
  SliceCliOptions slicing;
  SettingsOptions settings;
  // Hatching settings by key (each an option --KEY), each only when given: applied as --set would
  // be, named as typed.
  std::vector<std::pair<std::string, std::optional<std::string>>> hatching{
      {"sampling", {}}, {"static_offset", {}}, {"sag_ratio", {}}, {"diagonal_weight", {}}, {"max_slope", {}}, {"bevel_ratio", {}}};
  bool no_vertical = false;
  bool no_diagonal = false;
  bool white_first = false;
  bool svg = false;
  bool timings = false;
};

// The hatching options are settings: given, they win over the profile and --set, and an error
// names the option as it was typed.
void apply_hatch_options(const HatchOutlinesOptions& o, settings::Settings& s) {
  for (const auto& [key, value] : o.hatching) apply_setting_option(s, key, value);
  if (o.no_vertical) s.set("vertical_hatching", "false", "--no-vertical");
  if (o.no_diagonal) s.set("diagonal_hatching", "false", "--no-diagonal");
  if (o.white_first) s.set("first_layer_colour", "white", "--white-first");
}

int run_hatch_outlines(const MeshOptions& mesh_options, const HatchOutlinesOptions& o) {
  // Every setting is checked before the (possibly long) load, and before DIR is touched.
  const mesh::LoadOptions load = mesh_options.load_options();
  settings::Settings values = read_settings(o.settings);
  apply_tone_options(mesh_options, values);
  apply_hatch_options(o, values);
  apply_slice_options(o.slicing, values);
  const texture::ToneOptions tone = pipeline::tone_options(values);
  const tone::ToneMap tone_map(pipeline::tone_settings(values, tone.source));
  slice::SliceOptions settings = pipeline::slice_options(values);
  const hatch::HatchSettings hatching = pipeline::hatch_settings(values);
  const RequestedLayers requested = parse_layers(o.slicing.layers);
  if (o.dir.empty()) throw InputError("-o", "an output folder is required");

  mesh::TexturedMesh m;
  texture::MeshTones tones;
  slice::LayerStack stack;
  std::vector<hatch::HatchedLayer> hatched;
  double hatch_seconds = 0, write_seconds = 0;
  {
    ProgressBar bar(mesh_options.quiet);
    LoadedMesh loaded = load_with_tones(mesh_options, load, tone, bar.callback());
    m = std::move(loaded.mesh);
    tones = std::move(loaded.tones);
    // The same rule as slice_mesh: a bad range fails here, before slicing.
    layer_range(requested, slice::layer_planes(m.report.bbox_mm[1][2], settings).size());
    settings.progress = bar.callback();
    stack = slice::slice_mesh(m, settings);
    const preview::LayerRange range = layer_range(requested, stack.layers.size());

    // Only the layers shown are hatched; each keeps its index, so its colour is its own.
    slice::LayerStack shown;
    shown.layers.assign(stack.layers.begin() + static_cast<std::ptrdiff_t>(range.begin),
                        stack.layers.begin() + static_cast<std::ptrdiff_t>(range.end));
    const hatch::LightnessAt lightness = pipeline::white_share_on_outlines(m, tones, tone_map);
    if (load.progress) load.progress("hatching", 0.0);
    const auto t0 = std::chrono::steady_clock::now();
    hatched = hatch::hatch_layers(shown, lightness, hatching);
    const auto t1 = std::chrono::steady_clock::now();
    hatch_seconds = std::chrono::duration<double>(t1 - t0).count();

    preview::HatchedInfo info{mesh_options.path, settings, hatching};
    info.slice.progress = nullptr;
    preview::WriteOptions write;
    write.svg_per_layer = o.svg;
    write.progress = bar.callback();
    preview::write_hatched(o.dir, stack, hatched, range, info, write);
    write_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  }
  print_warnings(mesh_options, m.report.warnings);
  print_warnings(mesh_options, tones.warnings);
  print_warnings(mesh_options, slice::warning_summary(stack.report));
  if (o.timings) {
    print_timings(m.report.timings_s);
    print_timings(stack.report.timings_s);
    print_timings({{"hatch and resolve", hatch_seconds}, {"write files", write_seconds}});
  }
  return 0;
}

}  // namespace

Command add_hatch_outlines_command(CLI::App& app) {
  auto mesh = std::make_shared<MeshOptions>();
  auto o = std::make_shared<HatchOutlinesOptions>();
  CLI::App* sub = app.add_subcommand(
      "hatch-outlines",
      "Slice and hatch a mesh and write its hatched layers in their colours: DIR/hatched.html and hatched.json");
  add_mesh_options(*sub, *mesh);
  sub->add_option("-o,--output", o->dir, "Output folder (created if missing)")->required();
  add_slice_options(*sub, o->slicing, "hatch and draw");
  add_settings_options(*sub, o->settings);
  for (auto& [key, value] : o->hatching) add_setting_option(*sub, key, value);
  sub->add_flag("--no-vertical", o->no_vertical, "No vertical hatching: eq. 1 off (the setting vertical_hatching=false)");
  sub->add_flag("--no-diagonal", o->no_diagonal, "No diagonal hatching: eq. 2 off (the setting diagonal_hatching=false)");
  sub->add_flag("--white-first", o->white_first,
                "Even layers white, odd layers black (the setting first_layer_colour=white; default: even layers black)");
  sub->add_flag("--svg", o->svg, "Also write DIR/hatched_NNNN.svg for every layer drawn");
  sub->add_flag("--timings", o->timings, "Print the wall time of each loading, slicing, hatching and writing step on stderr");
  return {sub, [mesh, o]() -> int {
            return run_reporting_errors_for(mesh->path, [&]() { return run_hatch_outlines(*mesh, *o); });
          }};
}

}  // namespace hatch3d::cli
