// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d slice MESH -o OUT.gcode: the whole pipeline. Load, slice, hatch (eq. 1-3), plan
// toolpaths (walls, skins with horizontal hatching, infill, prime tower), write G-code, and on
// request a JSON report with the estimate of the same print without hatching beside it.
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/hatch3d/commands.h"
#include "apps/hatch3d/mesh_options.h"
#include "apps/hatch3d/progress_bar.h"
#include "apps/hatch3d/stage_settings.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "gcode/gcode.h"
#include "hatch/hatch.h"
#include "preview/outlines.h"
#include "slice/slice.h"
#include "toolpath/toolpath.h"

namespace hatch3d::cli {
namespace {

struct SliceCommandOptions {
  std::string output;
  std::string report;
  SettingsOptions settings;
  bool no_hatching = false;
  bool timings = false;
};

class StageClock {
 public:
  void lap(const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    laps_.emplace_back(stage, std::chrono::duration<double>(now - last_).count());
    last_ = now;
  }
  const std::vector<std::pair<std::string, double>>& laps() const { return laps_; }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::vector<std::pair<std::string, double>> laps_;
};

// The outlines as they are, for a print without hatching: the same engine with no offset.
hatch::HatchSettings plain(hatch::HatchSettings s) {
  s.vertical = false;
  s.diagonal = false;
  s.static_offset_mm = 0;
  return s;
}

nlohmann::json summary_json(const gcode::EmitSummary& s) {
  nlohmann::json features = nlohmann::json::object();
  for (std::size_t f = 0; f < toolpath::kFeatureCount; ++f)
    features[toolpath::feature_name(static_cast<toolpath::Feature>(f))] = s.feature_time_s[f];
  features["TRAVEL"] = s.travel_time_s;
  features["RETRACT"] = s.retract_time_s;
  features["TOOL-CHANGE"] = s.tool_change_time_s;
  return {{"estimated_time_s", s.time_s}, {"time_per_feature_s", features}, {"tool_changes", s.tool_changes},
          {"retractions", s.retractions}};
}

int run_slice(const MeshOptions& mesh_options, const SliceCommandOptions& o) {
  // Every setting is checked before the (possibly long) load and before any file is touched.
  if (o.output.empty()) throw InputError("-o", "an output G-code file is required");
  // The report's folder is checked now: a report that cannot be written after the G-code was
  // renamed into place would leave a file behind an error.
  if (!o.report.empty()) check_can_write(o.report);
  settings::Settings settings = read_settings(o.settings);
  if (o.no_hatching) settings.set("hatching", "false", "--no-hatching");
  const slice::SliceOptions slicing = slice_options(settings);
  const hatch::HatchSettings hatching = hatch_settings(settings);
  const gcode::Machine printer = machine(settings);
  toolpath::ToolpathSettings planning = toolpath_settings(settings, printer);
  const bool hatched = settings.flag("hatching");
  if (!hatched) planning.horizontal_hatching = false;
  const mesh::LoadOptions load = mesh_options.load_options();
  // The tone settings, unless --tone-source / --default-grey were given on the command line.
  texture::ToneOptions tone = tone_options(settings);
  {
    const texture::ToneOptions cli = mesh_options.tone_options();
    const MeshOptions defaults;
    if (mesh_options.tone_source != defaults.tone_source) tone.source = cli.source;
    if (mesh_options.default_grey != defaults.default_grey) tone.default_grey = cli.default_grey;
  }

  StageClock clock;
  mesh::TexturedMesh m;
  texture::MeshTones tones;
  slice::SliceReport slice_report;
  std::size_t hatched_skin_segments = 0, clamped = 0;
  gcode::EmitSummary summary;
  std::optional<gcode::EmitSummary> plain_summary;
  {
    ProgressBar bar(mesh_options.quiet);
    LoadedMesh loaded = load_with_tones(mesh_options, load, tone, bar.callback());
    m = std::move(loaded.mesh);
    tones = std::move(loaded.tones);
    clock.lap("load");
    // A model larger than the machine is refused before the long part (the exact check of every
    // bead against the build volume, nozzle offsets and all, comes when the G-code is written).
    {
      const auto& [lo, hi] = m.report.bbox_mm;
      const double size[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
      if (size[0] > printer.width || size[1] > printer.depth || size[2] > printer.height) {
        auto mm = [](double v) { return std::to_string(static_cast<long>(std::lround(v))); };
        throw InputError(mesh_options.path, "the model (" + mm(size[0]) + " x " + mm(size[1]) + " x " + mm(size[2]) +
                                                " mm) is larger than the build volume (" + mm(printer.width) + " x " +
                                                mm(printer.depth) + " x " + mm(printer.height) + " mm); try --scale or --unit");
      }
    }
    slice::SliceOptions s = slicing;
    s.progress = bar.callback();
    // The shared part of slicing (planes, normals, faces per layer); the layers come a window at
    // a time below.
    const slice::Slicer slicer(m, s);
    clock.lap("slice setup");
    if (slicer.layer_count() == 0) throw InputError(mesh_options.path, "the mesh has no layers to print (is it flat?)");

    const hatch::LightnessAt lightness = preview::mesh_segment_tone(m, tones);
    const slice::VerticalProbe probe(m);
    const toolpath::SkinLightness skin = [&](double x, double y, double z, bool upward) -> std::optional<double> {
      const slice::SurfaceHit hit = probe.first_hit(x, y, z, upward);
      if (hit.triangle == slice::kNone) return std::nullopt;
      return texture::tone_at(tones, m, hit.triangle, hit.barycentric);
    };

    gcode::JobInfo job;
    job.source = mesh_options.path;
    for (const auto& [key, value] : settings.values()) {
      std::string line = key + " = ";
      for (const char c : value) line += c == '\n' ? std::string("\\n") : std::string(1, c);  // one comment line each
      job.settings.push_back(line);
    }
    const std::size_t n = slicer.layer_count();
    gcode::GcodeWriter writer(o.output, printer, job, n);
    // The same print without hatching, for the time it costs (only for the report).
    std::optional<gcode::GcodeWriter> plain_writer;
    toolpath::ToolpathSettings plain_planning = planning;
    plain_planning.horizontal_hatching = false;
    if (!o.report.empty() && hatched) plain_writer.emplace("", printer, gcode::JobInfo{}, n);

    // Layers are independent once sliced, except that a layer's skins look at its neighbours:
    // a window of layers at a time (each stage in parallel over the window), with its neighbours
    // as context, keeps the memory of a few windows however tall the print.
    double thinnest = std::numeric_limits<double>::infinity();
    for (const auto& layer : slicer.planes()) thinnest = std::min(thinnest, layer.z_top - layer.z_bottom);
    const std::size_t context =
        std::max(toolpath::skin_context_layers(planning, thinnest), toolpath::skin_context_layers(plain_planning, thinnest));
    const std::size_t window = 32;
    struct Rolling {  // hatched layers [first, first + layers.size()) of the stack
      std::size_t first = 0;
      std::vector<hatch::HatchedLayer> layers;
    };
    Rolling rolling, plain_rolling;
    const hatch::HatchSettings hatch_with = hatched ? hatching : plain(hatching);
    // Slices and hatches layers up to `hi` (both ways when the estimate without hatching is
    // wanted), and forgets those below `lo`.
    auto advance = [&](std::size_t lo, std::size_t hi) {
      const std::size_t have = rolling.first + rolling.layers.size();
      if (hi > have) {
        slice::LayerStack chunk;
        chunk.layers = slicer.slice(have, hi);
        for (const auto& layer : chunk.layers) slice::add_to_report(layer, slice_report);
        const std::size_t count = chunk.layers.size();
        for (auto& layer : hatch::hatch_layers(chunk, lightness, hatch_with, 0, count)) rolling.layers.push_back(std::move(layer));
        if (plain_writer) {
          for (auto& layer : hatch::hatch_layers(chunk, lightness, plain(hatching), 0, count))
            plain_rolling.layers.push_back(std::move(layer));
        }
      }
      for (Rolling* r : {&rolling, &plain_rolling}) {
        if (lo <= r->first) continue;
        r->layers.erase(r->layers.begin(), r->layers.begin() + static_cast<std::ptrdiff_t>(std::min(lo - r->first, r->layers.size())));
        r->first = lo;
      }
    };
    toolpath::ToolpathSettings quiet = planning;
    quiet.progress = nullptr;
    plain_planning.progress = nullptr;
    for (std::size_t a = 0; a < n; a += window) {
      if (s.progress) s.progress("slicing, hatching, planning", static_cast<double>(a) / static_cast<double>(n));
      const std::size_t b = std::min(n, a + window);
      const std::size_t lo = a > context ? a - context : 0, hi = std::min(n, b + context);
      advance(lo, hi);
      for (auto& plan : toolpath::plan_toolpaths(rolling.layers, skin, quiet, a - rolling.first, b - rolling.first)) {
        hatched_skin_segments += plan.stats.hatched_skin_segments;
        clamped += plan.stats.clamped_segments;
        writer.add(std::move(plan));
      }
      if (plain_writer) {
        for (auto& plan : toolpath::plan_toolpaths(plain_rolling.layers, skin, plain_planning, a - plain_rolling.first,
                                                   b - plain_rolling.first))
          plain_writer->add(std::move(plan));
      }
    }
    if (s.progress) s.progress("slicing, hatching, planning", 1.0);
    clock.lap(plain_writer ? "slice, hatch, toolpaths and estimate without hatching" : "slice, hatch and toolpaths");
    summary = writer.finish();
    if (plain_writer) plain_summary = plain_writer->finish();
    clock.lap("gcode");
  }
  print_warnings(mesh_options, m.report.warnings);
  print_warnings(mesh_options, tones.warnings);
  print_warnings(mesh_options, slice_report.diagnostics);

  if (!o.report.empty()) {
    nlohmann::json r;
    r["file"] = mesh_options.path;
    r["gcode"] = o.output;
    r["profile"] = settings.profile_name();
    r["hatching"] = hatched;
    r["layers"] = summary.layers;
    r["layer_height_mm"] = settings.number("layer_height");
    nlohmann::json extruders = nlohmann::json::array();
    for (std::size_t e = 0; e < summary.filament_mm.size(); ++e) {
      const int index = static_cast<int>(e);
      extruders.push_back({{"extruder", e},
                           {"colour", index == planning.black_extruder ? "black" : index == planning.white_extruder ? "white" : "unused"},
                           {"filament_mm", summary.filament_mm[e]},
                           {"filament_mm3", summary.filament_mm3[e]}});
    }
    r["extruders"] = extruders;
    r.update(summary_json(summary));
    r["hatched_skin_segments"] = hatched_skin_segments;
    r["clamped_segments"] = clamped;
    r["bounding_box_mm"] = {{"min", summary.min}, {"max", summary.max}};
    if (plain_summary) {
      r["without_hatching"] = summary_json(*plain_summary);
      r["time_increase_from_hatching"] = plain_summary->time_s > 0 ? summary.time_s / plain_summary->time_s - 1 : 0.0;
    }
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [key, value] : settings.values()) values[key] = value;
    r["settings"] = values;
    nlohmann::json runtime = nlohmann::json::object();
    for (const auto& [stage, seconds] : clock.laps()) runtime[stage] = seconds;
    r["runtime_s"] = runtime;
    nlohmann::json warnings = nlohmann::json::array();
    for (const auto* list : {&m.report.warnings, &tones.warnings, &slice_report.diagnostics})
      for (const auto& w : *list) warnings.push_back(w);
    r["warnings"] = warnings;
    write_file_atomically(o.report, [&](std::ostream& out) { out << r.dump(2) << "\n"; });
  }
  if (!mesh_options.quiet) {
    const double minutes = summary.time_s / 60.0;
    std::cerr << o.output << ": " << summary.layers << " layers, " << summary.tool_changes << " tool changes, about "
              << static_cast<long>(std::lround(minutes)) << " min";
    for (std::size_t e = 0; e < summary.filament_mm.size(); ++e)
      std::cerr << ", T" << e << " " << std::lround(summary.filament_mm[e]) << " mm";
    if (clamped > 0) std::cerr << ", " << clamped << " skin segments at a speed limit";
    std::cerr << "\n";
  }
  if (o.timings) print_timings(clock.laps());
  return 0;
}

}  // namespace

Command add_slice_command(CLI::App& app) {
  auto mesh = std::make_shared<MeshOptions>();
  auto o = std::make_shared<SliceCommandOptions>();
  CLI::App* sub = app.add_subcommand("slice", "Slice a textured mesh into dual-extruder G-code with 3D hatching");
  // The whole-mesh self-intersection test costs more than the rest of the load on big meshes;
  // slicing needs only each layer's exact crossing test, which runs when the mesh is not known
  // to be free of self-intersections.
  add_mesh_options(*sub, *mesh, /*self_intersection_test=*/false);
  sub->add_option("-o,--output", o->output, "Output G-code file")->required();
  add_settings_options(*sub, o->settings);
  sub->add_option("--report", o->report, "Also write a JSON report: filament, times (with and without hatching), settings");
  sub->add_flag("--no-hatching", o->no_hatching, "Plain outlines and skins (no eq. 1-5): a reference print");
  sub->add_flag("--timings", o->timings, "Print the wall time of each stage on stderr");
  return {sub, [mesh, o]() -> int {
            return run_reporting_errors_for(mesh->path, [&]() { return run_slice(*mesh, *o); });
          }};
}

}  // namespace hatch3d::cli
