// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d preview IN -o OUT.png: what a print looks like. IN is a G-code file (its beads read
// back as a printer would move) or a mesh (sliced, hatched and planned in memory with the same
// settings as `slice`, no G-code written). --texture-only draws the textured mesh instead (the
// target); --compare draws both with one camera and writes target | print | tone error and a
// JSON of metrics after the eye model's blur.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/hatch3d/commands.h"
#include "apps/hatch3d/stage_clock.h"
#include "apps/hatch3d/mesh_options.h"
#include "apps/hatch3d/print_pipeline.h"
#include "apps/hatch3d/progress_bar.h"
#include "apps/hatch3d/stage_settings.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "render/render.h"
#include "settings/settings.h"
#include "slice/slice.h"

namespace hatch3d::cli {
namespace {

struct PreviewOptions {
  std::string output;
  std::string view = "iso";
  std::optional<double> px_per_mm;
  std::optional<double> dpi;
  bool show_tower = false;
  SettingsOptions settings;
  bool no_hatching = false;
  bool texture_only = false;
  bool compare = false;
  std::string mesh;
  double viewing_distance = 300;
  std::string metrics;
  std::string lightness;
  std::string frame;
  double filament_diameter = 1.75;
  std::string colors;
  std::string black_color = "#333333";
  std::string white_color = "#f0f0eb";
  int supersampling = 3;
  double margin = 1;
  bool no_sag = false;
  double sag_ratio = 1.6;
  bool timings = false;
};

bool is_gcode(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".gcode" || ext == ".gco" || ext == ".g" || ext == ".nc" || ext == ".ngc";
}

// OUT.png -> OUT.json (or OUT + .json).
std::string metrics_path(const std::string& output) {
  std::filesystem::path p(output);
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") return p.replace_extension(".json").string();
  return output + ".json";
}

render::Box parse_frame(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      while (used < item.size() && item[used] == ' ') ++used;
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("--frame", "'" + item + "' is not a number (give X0,Y0,Z0,X1,Y1,Z1 in mm)");
    }
  }
  if (v.size() != 6) throw InputError("--frame", "needs six numbers X0,Y0,Z0,X1,Y1,Z1 (mm)");
  render::Box b{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(b.min[a]) || !std::isfinite(b.max[a]) || !(b.min[a] <= b.max[a]))
      throw InputError("--frame", "each minimum must be finite and at most its maximum");
  }
  return b;
}

bool empty(const render::Box& b) { return !(b.min[0] <= b.max[0] && b.min[1] <= b.max[1] && b.min[2] <= b.max[2]); }

// The G-code's own settings as a Settings (unknown keys and values this version does not take
// are skipped: they say nothing the preview needs).
settings::Settings settings_of(const render::GcodeRead& g, const std::string& where) {
  settings::Settings s;
  for (const auto& [key, value] : g.settings) {
    if (!settings::find_setting(key)) continue;
    try {
      s.set(key, value, where);
    } catch (const InputError&) {
    }
  }
  return s;
}

// A ;Source: path as written at slicing time: relative to where slice ran, or failing that to
// the G-code's folder.
std::string resolve_source(const std::string& source, const std::string& gcode) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (source.empty() || fs::path(source).is_absolute() || fs::exists(source, ec)) return source;
  const fs::path beside = fs::path(gcode).parent_path() / source;
  if (fs::exists(beside, ec)) return beside.string();
  return source;
}

std::string json_number(double v) { return nlohmann::json(v).dump(); }
std::string json_text(const std::string& v) { return nlohmann::json(v).dump(); }

int run_preview(const MeshOptions& mesh_options, const PreviewOptions& o) {
  // Every option is checked before the (possibly long) work and before any file is touched.
  if (o.output.empty()) throw InputError("-o", "an output PNG file is required");
  if (o.texture_only && o.compare) throw InputError("--compare", "draws the target itself: leave out --texture-only");
  if (!o.metrics.empty() && !o.compare) throw InputError("--metrics", "only with --compare");
  if (!o.lightness.empty() && o.compare) throw InputError("--lightness", "not with --compare (it writes its own picture and metrics)");
  const bool gcode_input = is_gcode(mesh_options.path);
  if (gcode_input && (!o.settings.profile.empty() || !o.settings.overrides.empty() || o.no_hatching)) {
    throw InputError(o.no_hatching ? "--no-hatching" : !o.settings.profile.empty() ? "--profile" : "--set",
                     "applies to a mesh input: a G-code file was sliced already");
  }
  if (!gcode_input && !o.mesh.empty()) throw InputError("--mesh", "only for a G-code input (the input is the mesh)");
  if (o.px_per_mm && o.dpi) throw InputError("--dpi", "give --dpi or --px-per-mm, not both");
  double ppm = render::kDefaultPxPerMm;
  if (o.dpi) {
    if (!(*o.dpi > 0) || !std::isfinite(*o.dpi)) throw InputError("--dpi", "must be a positive number of dots per inch");
    ppm = *o.dpi / 25.4;
  }
  if (o.px_per_mm) {
    if (!(*o.px_per_mm > 0) || !std::isfinite(*o.px_per_mm))
      throw InputError("--px-per-mm", "must be a positive number of pixels per mm (300 dpi is 11.81)");
    ppm = *o.px_per_mm;
  }
  const render::View view = render::parse_view(o.view);
  if (o.supersampling < 1 || o.supersampling > 8) throw InputError("--supersampling", "must lie in [1, 8]");
  if (!(o.margin >= 0 && o.margin <= 1000)) throw InputError("--margin", "must lie in [0, 1000] mm");
  if (!(o.viewing_distance > 0 && o.viewing_distance <= 10000))
    throw InputError("--viewing-distance", "must be a positive number of mm (at most 10 m)");
  std::optional<render::Box> frame;
  if (!o.frame.empty()) frame = parse_frame(o.frame);
  render::BeadStyle style;
  style.black = render::parse_rgb(o.black_color, "--black-color");
  style.white = render::parse_rgb(o.white_color, "--white-color");
  style.show_support = o.show_tower;
  if (!(o.sag_ratio > 0 && o.sag_ratio <= 100))
    throw InputError("--sag-ratio", "must lie in (0, 100]: mm of overhang per mm of sag (the paper's 1.6)");
  style.sag = !o.no_sag;
  style.sag_ratio = o.sag_ratio;
  bool colors_given = false;
  if (!o.colors.empty() && !gcode_input) {
    throw InputError("--colors", "only for a G-code input (for a mesh, black_extruder and white_extruder say)");
  }
  if (!o.colors.empty()) {
    if (o.colors == "black,white") {
      style.black_tool = 0, style.white_tool = 1;
    } else if (o.colors == "white,black") {
      style.black_tool = 1, style.white_tool = 0;
    } else {
      throw InputError("--colors", "'" + o.colors + "' is not black,white or white,black (the filaments of T0,T1)");
    }
    colors_given = true;
  }
  if (!(o.filament_diameter > 0 && o.filament_diameter <= 10))
    throw InputError("--filament-diameter", "must be a positive number of mm (at most 10)");
  const mesh::LoadOptions load = mesh_options.load_options();
  mesh_options.tone_options();  // its errors now, not after the work
  // Mesh-input settings (a G-code brings its own).
  std::optional<PrintSetup> setup;
  if (!gcode_input) setup = print_setup(o.settings, o.no_hatching);
  const std::string metrics = o.compare ? (o.metrics.empty() ? metrics_path(o.output) : o.metrics) : std::string();
  check_can_write(o.output);
  if (!metrics.empty()) {
    check_can_write(metrics);
    if (std::filesystem::path(metrics) == std::filesystem::path(o.output))
      throw InputError("--metrics", "is the output picture itself");
  }
  if (!o.lightness.empty()) check_can_write(o.lightness);

  StageClock clock;
  std::vector<std::pair<std::string, std::string>> warnings;  // (file, text)
  render::Render print, target;
  bool have_print = false;
  std::size_t bead_count = 0;
  double max_slope = 80;
  std::string mesh_path;
  render::Camera camera;
  std::optional<render::Comparison> comparison;
  render::Shading shading;
  shading.supersampling = o.supersampling;
  {
    ProgressBar bar(mesh_options.quiet);
    shading.progress = bar.callback();
    std::vector<render::Bead> beads;
    std::optional<render::GcodeRead> gcode;
    settings::Settings settings;
    const bool want_mesh = o.texture_only || o.compare;
    if (gcode_input) {
      render::GcodeOptions go;
      go.filament_diameter = o.filament_diameter;
      go.progress = bar.callback();
      gcode = render::read_gcode(mesh_options.path, go);
      clock.lap("read G-code");
      for (const auto& w : gcode->warnings) warnings.emplace_back(mesh_options.path, w);
      settings = settings_of(*gcode, mesh_options.path);
      if (!colors_given) {
        if (gcode->black_tool >= 0) style.black_tool = gcode->black_tool;
        if (gcode->white_tool >= 0) style.white_tool = gcode->white_tool;
      }
      beads = std::move(gcode->beads);
      if (want_mesh) {
        mesh_path = !o.mesh.empty() ? o.mesh : resolve_source(gcode->source, mesh_options.path);
        if (mesh_path.empty()) {
          throw InputError(mesh_options.path, "names no mesh (no ;Source: line): give the textured mesh with --mesh FILE");
        }
      }
    } else {
      settings = setup->settings;
      mesh_path = mesh_options.path;
      style.black_tool = setup->planning.black_extruder;
      style.white_tool = setup->planning.white_extruder;
    }
    if (settings::find_setting("max_slope")) max_slope = settings.number("max_slope");

    mesh::TexturedMesh m;
    texture::MeshTones tones;
    texture::ToneOptions tone_source;
    if (want_mesh || !gcode_input) {
      MeshOptions mo = mesh_options;
      mo.path = mesh_path;
      tone_source = resolved_tone_options(settings, mesh_options);
      LoadedMesh loaded = load_with_tones(mo, load, tone_source, bar.callback());
      m = std::move(loaded.mesh);
      tones = std::move(loaded.tones);
      clock.lap("load mesh");
      for (const auto& w : m.report.warnings) warnings.emplace_back(mesh_path, w);
      for (const auto& w : tones.warnings) warnings.emplace_back(mesh_path, w);
    }
    if (!gcode_input && !o.texture_only) {
      slice::SliceOptions s = setup->slicing;
      s.progress = bar.callback();
      const slice::Slicer slicer(m, s);
      if (slicer.layer_count() == 0) throw InputError(mesh_options.path, "the mesh has no layers to print (is it flat?)");
      slice::SliceReport report;
      const tone::ToneMap tone_map(tone_settings(settings, tone_source.source));
      plan_layers(m, tones, tone_map, slicer, *setup, [&](toolpath::LayerPlan&& plan) { render::append_plan_beads(plan, beads); },
                  {}, report, bar.callback());
      for (const auto& w : report.diagnostics) warnings.emplace_back(mesh_path, w);
      clock.lap("slice, hatch and toolpaths");
      if (beads.empty()) throw InputError(mesh_options.path, "nothing to print: no layer has a bead");
    }
    bead_count = beads.size();

    // A G-code of another slicer has no transform: its part is centred over the mesh.
    const bool draw_print = !o.texture_only;
    render::Box part = render::bead_box(beads, o.show_tower);
    if (draw_print && empty(part)) throw InputError(mesh_options.path, "no bead of the part to show (only prime tower and skirt: try --show-tower)");
    if (o.compare && gcode_input) {
      const render::Box model = render::mesh_box(m);
      const render::Box printed = render::bead_box(beads, false);
      if (!gcode->transformed && !empty(printed)) {
        const double dx = (model.min[0] + model.max[0] - printed.min[0] - printed.max[0]) / 2;
        const double dy = (model.min[1] + model.max[1] - printed.min[1] - printed.max[1]) / 2;
        for (auto& b : beads) b.from[0] += dx, b.to[0] += dx, b.from[1] += dy, b.to[1] += dy;
        warnings.emplace_back(mesh_options.path, "the G-code has no hatch3d settings: its part was centred over the mesh in x and y");
        part = render::bead_box(beads, o.show_tower);
      } else if (!empty(printed)) {
        double worst = 0;
        for (int a = 0; a < 3; ++a)
          worst = std::max({worst, std::abs(printed.min[a] - model.min[a]), std::abs(printed.max[a] - model.max[a])});
        if (worst > 1) {
          char text[200];
          std::snprintf(text, sizeof text,
                        "the print's extent differs from the mesh's by up to %.1f mm: was it sliced with other --unit, "
                        "--scale, --up or placement options?",
                        worst);
          warnings.emplace_back(mesh_options.path, text);
        }
      }
    }
    if (frame) {
      camera = render::make_camera(view, ppm, *frame);
    } else {
      render::Box box = draw_print ? part : render::mesh_box(m);
      if (want_mesh) box = render::unite(box, render::mesh_box(m));
      camera = render::make_camera(view, ppm, render::grow(box, o.margin));
    }
    if (draw_print) {
      print = render::render_beads(beads, camera, style, shading);
      have_print = true;
      clock.lap("render print");
    }
    if (want_mesh) {
      target = render::render_mesh(m, tones, camera, shading);
      clock.lap("render target");
    }
    if (o.compare) {
      render::EyeModel eye;
      eye.viewing_distance_mm = o.viewing_distance;
      const int diagonal = static_cast<int>(std::ceil(std::hypot(camera.width, camera.height)));
      const render::BlurKernel kernel = render::eye_kernel(eye, ppm, diagonal);
      comparison = render::compare_renders(target, print, kernel, max_slope);
      clock.lap("compare");
      std::vector<std::pair<std::string, std::string>> extra = {
          {"input", json_text(mesh_options.path)},
          {"mesh", json_text(mesh_path)},
          {"view", nlohmann::json({{"azimuth_deg", view.azimuth_deg}, {"elevation_deg", view.elevation_deg}}).dump()},
          {"px_per_mm", json_number(ppm)},
          {"width_px", std::to_string(camera.width)},
          {"height_px", std::to_string(camera.height)},
          {"viewing_distance_mm", json_number(o.viewing_distance)},
          {"eye_kernel", nlohmann::json({{"a_mm", kernel.a_mm}, {"radius_px", kernel.radius_px}}).dump()},
          {"max_slope_deg", json_number(max_slope)}};
      if (!gcode_input) extra.emplace_back("hatching", setup->hatched ? "true" : "false");
      const std::string text = render::comparison_json(*comparison, extra);
      write_file_atomically(metrics, [&](std::ostream& out) { out << text; });
      render::write_png(o.output, render::comparison_image(target, print, *comparison, shading.background));
    } else {
      const render::Render& shown = have_print ? print : target;
      if (!o.lightness.empty()) render::write_png(o.lightness, render::lightness_image(shown));
      render::write_png(o.output, render::shaded_image(shown));
    }
    clock.lap("write");
  }
  if (!mesh_options.quiet) {
    for (const auto& [file, w] : warnings) std::cerr << "warning: " << file << ": " << w << "\n";
    std::cerr << o.output << ": " << camera.width << " x " << camera.height << " px";
    if (have_print) std::cerr << ", " << bead_count << " beads";
    if (comparison && comparison->all.mae) {
      char text[160];
      std::snprintf(text, sizeof text, ", tone error %.3f", *comparison->all.mae);
      std::cerr << text;
      if (comparison->all.correlation) {
        std::snprintf(text, sizeof text, ", correlation %.3f", *comparison->all.correlation);
        std::cerr << text;
      }
      std::cerr << " (" << metrics << ")";
    }
    std::cerr << "\n";
  }
  if (o.timings) print_timings(clock.laps());
  return 0;
}

const char* kFooter = R"(Inputs:
  IN.gcode (.gcode, .gco, .g, .nc, .ngc)  read as a printer would: G0/G1 X Y Z E, G2/G3 arcs,
    G92, M82/M83, G90/G91, G20/G21, T0/T1. A bead is a move with X/Y motion that pushes filament;
    its cross-section is filament area x E / length, its width eq. 5 inverted with the layer's Z
    step as height. hatch3d's own files end with ;SETTING lines: they give the filament
    diameters, which tool is black, and the machine transform (origin, object_x/y, nozzle
    offsets), which is undone so that the picture is in the mesh's frame. Other G-code: bed
    coordinates, --filament-diameter and --colors.
  MESH  sliced, hatched and planned in memory as `hatch3d slice` would with the same --profile,
    --set and --no-hatching (no G-code is written).

Views (--view): front looks along +y at the model's -y face (x right, z up); right, back, left
  turn the eye about z by 90, 180, 270 degrees; top looks down (x right, y up); iso is
  AZ,EL = 45,35.26; "AZ,EL" gives any azimuth and elevation in degrees (EL > 0 from above).
  Beads sag (--no-sag: rigid): the side of a bead that overhangs the layer below hangs down
  over it by min(overhang / A, layer height), A = --sag-ratio (DESIGN.md eq. 1's linear model:
  1.6, 0.16 mm of overhang sags 0.1 mm), so vertical hatching shows also seen straight from the
  front, as on the printer. Rigid beads show every layer's full height at elevation 0: vertical
  hatching then shows only from above or below (iso, "0,30").

Pictures: 8-bit sRGB PNG. Beads are their eq. 5 cross-sections (flat top and bottom, round
  sides) swept along the moves, with round joints; the black extruder's filament dark grey,
  the white one near-white (--black-color, --white-color); diffuse light from the eye, 20
  degrees above. --texture-only draws the mesh in the grey of its tone L (as the hatching reads
  the texture, --tone-source). Prime tower and skirt are hidden unless --show-tower.

--compare: target | print | tone error in one PNG, and metrics in JSON. Both lightness buffers
  (the target's L; the print's filament: 0 black, 1 white, so its blur is the share of white
  seen, which the hatching makes equal to L) are first blurred by a model of the
  eye at --viewing-distance: Naesaenen's contrast sensitivity H(f) = exp(-f / (c ln L + d)),
  c = 0.525, d = 3.91, L = 11 cd/m^2, f in cycles per degree, applied as its point spread
  a / (2 pi (a^2 + r^2)^(3/2)) with 2 pi a = (mm per degree at the distance) / (c ln L + d)
  (a = 0.16 mm at 300 mm), cut where the weight outside is below 1 % and normalised to 1; each
  buffer is weighted by its own coverage, so the background does not bleed in. Metrics over
  the pixels both cover: mean absolute difference (mae) and Pearson correlation of the blurred
  lightness, for the whole view and per surface class of the target's normal: vertical
  (within 10 degrees of horizontal), horizontal (rising more than max_slope, 80 degrees by
  default), diagonal between; a class with no pixels has pixels 0 and null metrics. The error
  map is white where print and target agree, red where the print is lighter, blue where darker
  (full colour at 0.5).

Errors are one line on stderr, "error: PATH: reason", exit code 2, and no file is written.)";

}  // namespace

Command add_preview_command(CLI::App& app) {
  auto mesh = std::make_shared<MeshOptions>();
  auto o = std::make_shared<PreviewOptions>();
  CLI::App* sub = app.add_subcommand("preview", "Render what a print (G-code or mesh) looks like, its target, or both compared");
  add_mesh_options(*sub, *mesh, /*self_intersection_test=*/false);
  sub->get_option("MESH")->description(
      "Input: a G-code file (.gcode, .gco, .g, .nc, .ngc) or a textured mesh (OBJ(+MTL), glTF, PLY, STL, 3MF, OFF, ...); "
      "the mesh options below apply to the mesh, also the one --compare reads for a G-code");
  sub->add_option("-o,--output", o->output, "Output PNG file (8-bit sRGB)")->required();
  sub->add_option("--view", o->view, "front, back, left, right, top, iso, or AZ,EL in degrees (see below)")->capture_default_str();
  sub->add_option("--px-per-mm", o->px_per_mm, "Pixels per mm of the model (default 11.81 = 300 dpi)");
  sub->add_option("--dpi", o->dpi, "Pixels per inch of the model instead (300 = 11.81 px/mm)");
  sub->add_option("--frame", o->frame,
                  "The box the picture covers, X0,Y0,Z0,X1,Y1,Z1 in mm (model frame; write --frame=-20,... when X0 is "
                  "negative); default the part's (and mesh's) box plus --margin. The same box gives pictures that line "
                  "up pixel for pixel");
  sub->add_option("--margin", o->margin, "Around the default frame, mm")->capture_default_str();
  sub->add_flag("--show-tower", o->show_tower, "Also draw the prime tower and skirt");
  add_settings_options(*sub, o->settings);
  sub->add_flag("--no-hatching", o->no_hatching, "Mesh input: the reference print without hatching (no eq. 1-5)");
  sub->add_flag("--texture-only", o->texture_only, "Draw the textured mesh (the target) in the grey of its tone instead");
  sub->add_flag("--compare", o->compare, "Draw target | print | tone error and write the metrics (see below)");
  sub->add_option("--mesh", o->mesh, "G-code input with --compare or --texture-only: the textured mesh (default: the "
                                      "file's ;Source: line)");
  sub->add_option("--viewing-distance", o->viewing_distance, "--compare: the eye's distance from the print, mm")
      ->capture_default_str();
  sub->add_option("--metrics", o->metrics, "--compare: the JSON of metrics (default: OUT.png with .json)");
  sub->add_option("--lightness", o->lightness,
                  "Also write the unshaded lightness buffer as a PNG: grey = lightness x 255, alpha = coverage");
  sub->add_option("--filament-diameter", o->filament_diameter,
                  "G-code without hatch3d settings: filament diameter of every tool, mm")
      ->capture_default_str();
  sub->add_option("--colors", o->colors,
                  "Filaments of T0,T1: black,white or white,black (default: the G-code's black_extruder and "
                  "white_extruder settings, else black,white)");
  sub->add_option("--black-color", o->black_color, "How the black filament is drawn, #rrggbb sRGB")->capture_default_str();
  sub->add_option("--white-color", o->white_color, "How the white filament is drawn, #rrggbb sRGB")->capture_default_str();
  sub->add_option("--supersampling", o->supersampling,
                  "Jittered samples per pixel along each axis, 1..8 (layers about a pixel high alias into moire bands "
                  "without)")
      ->capture_default_str();
  sub->add_flag("--no-sag", o->no_sag,
                "Rigid beads: do not hang the side of a bead that overhangs the layer below down over it");
  sub->add_option("--sag-ratio", o->sag_ratio,
                  "The sag model's A: an overhang of A x s mm sags s mm (linear, DESIGN.md eq. 1; the paper's 0.16 mm "
                  "for 0.1 mm)")
      ->capture_default_str();
  sub->add_flag("--timings", o->timings, "Print the wall time of each stage on stderr");
  sub->footer(kFooter);
  return {sub, [mesh, o]() -> int {
            return run_reporting_errors_for(mesh->path, [&]() { return run_preview(*mesh, *o); });
          }};
}

}  // namespace hatch3d::cli
