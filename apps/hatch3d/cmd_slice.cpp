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
#include <tbb/task_group.h>

#include "apps/hatch3d/commands.h"
#include "apps/hatch3d/stage_clock.h"
#include "apps/hatch3d/mesh_options.h"
#include "apps/hatch3d/plate.h"
#include "apps/hatch3d/progress_bar.h"
#include "apps/hatch3d/settings_options.h"
#include "apps/hatch3d/slice_command.h"
#include "core/atomic_file.h"
#include "core/wait_on_unwind.h"
#include "core/error.h"
#include "gcode/gcode.h"
#include "hatch/hatch.h"
#include "preview/outlines.h"
#include "render/render.h"
#include "slice/slice.h"
#include "toolpath/toolpath.h"

namespace hatch3d::cli {
namespace {

nlohmann::json summary_json(const gcode::EmitSummary& s) {
  nlohmann::json features = nlohmann::json::object();
  for (std::size_t f = 0; f < toolpath::kFeatureCount; ++f)
    features[toolpath::feature_name(static_cast<toolpath::Feature>(f))] = s.feature_time_s[f];
  features["TRAVEL"] = s.travel_time_s;
  features["RETRACT"] = s.retract_time_s;
  features["TOOL-CHANGE"] = s.tool_change_time_s;
  // Lines per second at the planned speeds: over the whole print, and in its busiest second.
  const double mean_rate = s.time_s > 0 ? static_cast<double>(s.lines) / s.time_s : 0.0;
  return {{"estimated_time_s", s.time_s},
          {"time_per_feature_s", features},
          {"tool_changes", s.tool_changes},
          {"retractions", s.retractions},
          {"gcode_lines", s.lines},
          {"gcode_bytes", s.bytes},
          {"lines_per_second", {{"mean", mean_rate}, {"peak", s.peak_lines_per_second}}}};
}

}  // namespace

int run_slice(const std::vector<MeshOptions>& parts, const SliceCommandOptions& o) {
  const MeshOptions& mesh_options = parts.front();  // the options every model shares, and the first one's path
  // Every setting is checked before the (possibly long) load and before any file is touched.
  if (o.output.empty()) throw InputError("-o", "an output G-code file is required");
  // The report's folder is checked now: a report that cannot be written after the G-code was
  // renamed into place would leave a file behind an error.
  if (!o.report.empty()) check_can_write(o.report);
  pipeline::PrintSetup setup = print_setup(o.settings, mesh_options, o.slicing, o.no_hatching);
  const settings::Settings& settings = setup.settings;
  const toolpath::ToolpathSettings& planning = setup.planning;
  const bool hatched = setup.hatched;
  const texture::ToneOptions tone = pipeline::tone_options(settings);
  const tone::ToneMap tone_map(pipeline::tone_settings(settings, tone.source));
  const pipeline::Filaments filament = pipeline::filaments(settings);

  StageClock clock;
  Plate plate;
  const mesh::TexturedMesh& m = plate.mesh;
  const texture::MeshTones& tones = plate.tones;
  slice::SliceReport slice_report;
  pipeline::PlanTotals totals;
  gcode::EmitSummary summary;
  std::optional<gcode::EmitSummary> plain_summary;
  pipeline::TowerPlacement tower;
  {
    ProgressBar bar(mesh_options.quiet);
    for (const MeshOptions& part : parts) part.load_options();  // every model's option errors before the first load
    plate = load_plate_models(parts, setup, bar.callback());
    clock.lap("load");
    slice::SliceOptions s = setup.slicing;
    s.progress = bar.callback();
    // The shared part of slicing (planes, normals, faces per layer), set up while the textures
    // are decoded and the skins' ray index is built: side by side, neither core waits for the
    // serial parts. The layers come a window at a time in plan_layers.
    std::optional<slice::Slicer> slicing;
    std::optional<texture::VerticalProbe> probe;
    {
      if (const ProgressCallback progress = bar.callback()) progress("reading textures", 1.0);
      tbb::task_group decoding;
      const core::WaitOnUnwind guard{decoding};
      decoding.run([&] { probe.emplace(m); });
      decoding.run([&] { plate.tones = texture::prepare_tones(m, tone); });
      tower = pipeline::place_prime_tower(setup, m, m.source_path);
      slicing.emplace(m, s);
      decoding.wait();
    }
    const slice::Slicer& slicer = *slicing;
    clock.lap("slice setup and textures");
    if (slicer.layer_count() == 0) throw InputError(m.source_path, "the mesh has no layers to print (is it flat?)");

    gcode::JobInfo job;
    job.sources = plate.sources;
    for (const auto& [key, value] : settings.values()) {
      std::string line = key + " = ";
      for (const char c : value) line += c == '\n' ? std::string("\\n") : std::string(1, c);  // one comment line each
      job.settings.push_back(line);
    }
    const std::size_t n = slicer.layer_count();
    gcode::GcodeWriter writer(o.output, setup.printer, job, n);
    const std::vector<std::array<int, 2>> thumbnail_sizes = gcode::thumbnail_sizes(setup.printer.thumbnails);
    std::vector<render::Bead> thumbnail_beads;
    // The same print without hatching, for the time it costs (only for the report).
    std::optional<gcode::GcodeWriter> plain_writer;
    if (!o.report.empty() && hatched) plain_writer.emplace("", setup.printer, gcode::JobInfo{}, n);
    pipeline::PlanSink plain_sink;
    if (plain_writer) plain_sink = [&](toolpath::LayerPlan&& plan) { plain_writer->add(std::move(plan)); };
    totals = pipeline::plan_layers(m, tones, tone_map, slicer, setup, [&](toolpath::LayerPlan&& plan) {
                                     if (!thumbnail_sizes.empty()) render::append_plan_beads(plan, thumbnail_beads, render::seen_in_thumbnail);
                                     writer.add(std::move(plan));
                                   },
                         plain_sink, slice_report, s.progress, &*probe);
    clock.lap(plain_writer ? "slice, hatch, toolpaths and estimate without hatching" : "slice, hatch and toolpaths");
    std::vector<gcode::Thumbnail> thumbnails;
    if (!thumbnail_sizes.empty()) {
      render::BeadStyle style = render::filament_style(
          {settings.colour("extruder0.colour"), settings.colour("extruder1.colour")}, "extruder0.colour");
      style.sag_ratio = settings.number("sag_ratio");
      const std::vector<render::Image> images = render::thumbnail_images(thumbnail_beads, style, thumbnail_sizes);
      for (const render::Image& image : images) thumbnails.push_back({image.width, image.height, render::encode_png(image, "thumbnails")});
      thumbnail_beads = {};
      clock.lap("thumbnails");
    }
    summary = writer.finish(thumbnails);
    if (plain_writer) plain_summary = plain_writer->finish();
    clock.lap("gcode");
  }
  const std::size_t hatched_skin_segments = totals.hatched_skin_segments, clamped = totals.clamped_segments;
  // Each model's own warnings name it; the tones' and the layers' name the plate.
  for (const auto& [path, line] : plate.warnings) {
    if (!mesh_options.quiet) std::cerr << "warning: " << path << ": " << line << "\n";
  }
  MeshOptions plate_options = mesh_options;
  plate_options.path = m.source_path;
  print_warnings(plate_options, tones.warnings);
  const std::vector<std::string> slice_warnings = slice::warning_summary(slice_report);
  print_warnings(plate_options, slice_warnings);
  if (tower.moved && !mesh_options.quiet) {
    std::cerr << "note: prime tower at the " << tower.where << " of the bed, centred at (" << settings::format_number(tower.on_bed[0])
              << ", " << settings::format_number(tower.on_bed[1]) << "): the part is in the way of the usual place\n";
  }

  if (!o.report.empty()) {
    nlohmann::json r;
    if (planning.prime_tower) r["prime_tower"] = {{"x_mm", tower.on_bed[0]}, {"y_mm", tower.on_bed[1]}, {"placed", tower.where}};
    r["file"] = m.source_path;
    if (parts.size() > 1) {
      nlohmann::json files = nlohmann::json::array();
      for (const gcode::SourceFile& source : plate.sources) files.push_back({{"file", source.path}, {"placement", source.placement}});
      r["files"] = files;
    }
    r["gcode"] = o.output;
    r["profile"] = settings.profile_name();
    r["hatching"] = hatched;
    r["layers"] = summary.layers;
    r["layer_height_mm"] = settings.number("layer_height");
    nlohmann::json extruders = nlohmann::json::array();
    for (std::size_t e = 0; e < summary.filament_mm.size(); ++e) {
      const int index = static_cast<int>(e);
      const std::string key = "extruder" + std::to_string(e) + ".colour";
      const colour::Srgb c = settings.colour(key);
      const double y = colour::relative_luminance(c);
      extruders.push_back({{"extruder", e},
                           {"colour", index == planning.black_extruder ? "black" : index == planning.white_extruder ? "white" : "unused"},
                           {"filament_colour", settings.text(key)},
                           {"luminance", y},
                           {"lightness", colour::lightness_of_luminance(y)},
                           {"filament_mm", summary.filament_mm[e]},
                           {"filament_mm3", summary.filament_mm3[e]}});
    }
    r["extruders"] = extruders;
    // What the tone model makes of the texture: the filaments' range and a few tones' shares.
    nlohmann::json shares = nlohmann::json::array();
    for (const double t : {0.0, 0.25, 0.5, 0.75, 1.0})
      shares.push_back({{"tone", t}, {"target_lightness", tone_map.target_lightness(t)}, {"white_share", tone_map.white_share(t)}});
    r["tone"] = {{"model", tone::to_string(tone_map.settings().model)},
                 {"range", tone::to_string(tone_map.settings().range)},
                 {"source", texture::to_string(tone.source)},
                 {"dark_extruder", filament.dark_extruder},
                 {"light_extruder", filament.light_extruder},
                 {"dark_lightness", tone_map.dark_lightness()},
                 {"light_lightness", tone_map.light_lightness()},
                 {"white_share_of_tone", shares}};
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
    for (const auto& [path, line] : plate.warnings) warnings.push_back(parts.size() > 1 ? path + ": " + line : line);
    for (const std::vector<std::string>* list : {&tones.warnings, &slice_warnings})
      for (const auto& w : *list) warnings.push_back(w);
    r["warnings"] = warnings;
    nlohmann::json skipped = nlohmann::json::array();  // every one, where the warning counts them
    for (const slice::SkippedOutline& s : slice_report.skipped)
      skipped.push_back({{"layer", s.layer}, {"z_mm", s.z}, {"points", s.points}, {"gap_mm", s.gap_mm}});
    r["skipped_outlines"] = skipped;
    write_file_atomically(o.report, [&](std::ostream& out) { out << r.dump(2) << "\n"; });
  }
  if (!mesh_options.quiet) {
    const double minutes = summary.time_s / 60.0;
    std::cerr << o.output << ": " << summary.layers << " layers, " << summary.tool_changes << " tool changes, about "
              << static_cast<long>(std::lround(minutes)) << " min";
    for (std::size_t e = 0; e < summary.filament_mm.size(); ++e) {
      const bool black = static_cast<int>(e) == filament.dark_extruder, white = static_cast<int>(e) == filament.light_extruder;
      std::cerr << ", T" << e << (black ? " black " : white ? " white " : " ") << std::lround(summary.filament_mm[e]) << " mm";
    }
    if (clamped > 0) std::cerr << ", " << clamped << " skin segments at a speed limit";
    std::cerr << "\n";
  }
  if (o.timings) print_timings(clock.laps());
  return 0;
}

Command add_slice_command(CLI::App& app) {
  auto mesh = std::make_shared<MeshOptions>();
  auto o = std::make_shared<SliceCommandOptions>();
  CLI::App* sub = app.add_subcommand("slice", "Slice a textured mesh into dual-extruder G-code with 3D hatching");
  // The whole-mesh self-intersection test costs more than the rest of the load on big meshes;
  // slicing needs only each layer's exact crossing test, which runs when the mesh is not known
  // to be free of self-intersections.
  add_mesh_options(*sub, *mesh, /*self_intersection_test=*/false, /*several=*/true);
  sub->add_option("-o,--output", o->output, "Output G-code file")->required();
  add_settings_options(*sub, o->settings);
  add_slice_options(*sub, o->slicing);
  sub->add_option("--report", o->report, "Also write a JSON report: filament, times (with and without hatching), settings");
  sub->add_flag("--no-hatching", o->no_hatching, "Plain outlines and skins (no eq. 1-5): a reference print");
  sub->add_flag("--timings", o->timings, "Print the wall time of each stage on stderr");
  return {sub, [sub, mesh, o]() -> int {
            return run_reporting_errors_for(mesh->path, [&]() { return run_slice(part_options(*sub, *mesh), *o); });
          }};
}

}  // namespace hatch3d::cli
