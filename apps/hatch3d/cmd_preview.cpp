// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d preview IN -o OUT.png: what a print looks like. IN is a G-code file (its beads read
// back as a printer would move) or a mesh (sliced, hatched and planned in memory with the same
// settings as `slice`, no G-code written). --texture-only draws the textured mesh instead (the
// target, as the two filaments can show it); --compare draws both with one camera and writes
// target | print | tone error and a JSON of metrics after the eye model's blur of light.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cctype>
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
#include "apps/hatch3d/plate.h"
#include "calibrate/calibrate.h"
#include "apps/hatch3d/progress_bar.h"
#include "apps/hatch3d/settings_options.h"
#include "core/atomic_file.h"
#include "core/colour.h"
#include "core/error.h"
#include "render/render.h"
#include "settings/settings.h"
#include "slice/slice.h"
#include "tone/tone.h"

namespace hatch3d::cli {
namespace {

struct PreviewOptions {
  std::string output;
  std::string view = "iso";
  std::optional<double> px_per_mm;
  std::optional<double> dpi;
  bool show_tower = false;
  SettingsOptions settings;
  SliceCliOptions slicing;
  bool no_hatching = false;
  bool texture_only = false;
  bool compare = false;
  std::string mesh;
  double viewing_distance = 300;
  std::string metrics;
  std::string lightness;
  std::string seen;  // --seen: the print as the comparison sees it, alone
  std::string frame;
  double filament_diameter = 1.75;
  std::string tool_colours;
  int supersampling = 3;
  double margin = 1;
  bool no_sag = false;
  std::optional<double> sag_ratio;
  bool timings = false;
  std::string printer_curves;  // --printer-curves: the printer's own curves predict the print
  std::string measure;         // --measure LAYOUT: each visible patch's L* into OUT.patches.csv
};

bool is_gcode(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".gcode" || ext == ".gco" || ext == ".g" || ext == ".nc" || ext == ".ngc";
}

// OUT.png -> OUT.patches.csv.
std::string patches_path(const std::string& output) {
  std::filesystem::path p(output);
  return p.replace_extension(".patches.csv").string();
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

// --tool-colours C0,C1: exactly two colours, of T0 and T1.
std::array<render::Rgb, 2> parse_tool_colours(const std::string& text) {
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos) {
    throw InputError("--tool-colours", "'" + text + "' is not two colours C0,C1 (#rrggbb of T0 and T1)");
  }
  return {render::parse_rgb(text.substr(0, comma), "--tool-colours"),
          render::parse_rgb(text.substr(comma + 1), "--tool-colours")};
}

// The tone model the print was hatched with, for the filaments drawn. An older hatch3d file (it
// names its black extruder and no tone model) used the lightness as the white share.
tone::ToneSettings preview_tone(const settings::Settings& s, const render::BeadStyle& style, texture::ToneSource source,
                                bool older_hatch3d) {
  tone::ToneSettings t;
  t.model = older_hatch3d ? tone::ToneModel::paper : tone::parse_tone_model(s.text("tone_model"), s.origin("tone_model"));
  t.range = tone::parse_tone_range(s.text("tone_range"), s.origin("tone_range"));
  t.dark = style.dark;
  t.light = style.light;
  t.source = source;
  // The print's calibration: the print predicted by its curves.
  t.calibration_file = s.text("calibration");
  t.calibration = pipeline::calibration(s);
  return t;
}

std::string json_number(double v) { return nlohmann::json(v).dump(); }

std::string json_text(const std::string& v) { return nlohmann::json(v).dump(); }

// What the target was mapped with and how the print was drawn: the tone model and range, the
// colours of T0 and T1, which tool is the dark filament.
std::string tone_json(const tone::ToneMap& map, const std::array<render::Rgb, 2>& colours, const render::BeadStyle& style) {
  nlohmann::ordered_json j;
  j["model"] = tone::to_string(map.settings().model);
  j["range"] = tone::to_string(map.settings().range);
  j["colours"] = {colour::to_hex(colours[0]), colour::to_hex(colours[1])};
  j["dark_tool"] = style.dark_tool;
  j["light_tool"] = style.light_tool;
  return j.dump();
}

// What the options decide, all checked before the (possibly long) work and before any file is
// touched.
struct CheckedOptions {
  bool gcode_input = false;
  double ppm = render::kDefaultPxPerMm;
  render::View view;
  std::optional<render::Box> frame;
  std::optional<std::array<render::Rgb, 2>> tool_colours;  // --tool-colours
  mesh::LoadOptions load;
  std::optional<pipeline::PrintSetup> setup;  // a mesh input's settings (a G-code brings its own)
  std::string metrics;                        // --compare: the JSON's path
};

// Options that do not go together, or not with this kind of input.
void check_option_combinations(const PreviewOptions& o, bool gcode_input) {
  if (o.output.empty()) throw InputError("-o", "an output PNG file is required");
  if (o.texture_only && o.compare) throw InputError("--compare", "draws the target itself: leave out --texture-only");
  if (!o.metrics.empty() && !o.compare) throw InputError("--metrics", "only with --compare");
  if (!o.printer_curves.empty() && !o.compare) throw InputError("--printer-curves", "only with --compare");
  if (!o.measure.empty() && !o.compare) throw InputError("--measure", "only with --compare (it measures the print as seen)");
  if (!o.seen.empty() && !o.compare) throw InputError("--seen", "only with --compare (it is the print as the comparison sees it)");
  if (!o.lightness.empty() && o.compare) throw InputError("--lightness", "not with --compare (it writes its own picture and metrics)");
  if (gcode_input && (!o.settings.profile.empty() || !o.settings.overrides.empty() || o.no_hatching)) {
    throw InputError(o.no_hatching ? "--no-hatching" : !o.settings.profile.empty() ? "--profile" : "--set",
                     "applies to a mesh input: a G-code file was sliced already");
  }
  if (gcode_input) {
    for (const auto& [given, option] : {std::pair{o.slicing.layer_height.has_value(), "--layer-height"},
                                        std::pair{o.slicing.first_layer_height.has_value(), "--first-layer-height"},
                                        std::pair{o.slicing.plane_position.has_value(), "--plane-position"},
                                        std::pair{o.slicing.max_gap.has_value(), "--max-gap"}})
      if (given) throw InputError(option, "applies to a mesh input: a G-code file was sliced already");
  }
  if (!gcode_input && !o.mesh.empty()) throw InputError("--mesh", "only for a G-code input (the input is the mesh)");
}

// The picture's resolution: --dpi or --px-per-mm, else 300 dpi.
double pixels_per_mm(const PreviewOptions& o) {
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
  return ppm;
}

// Every file to be written can be, and the metrics do not overwrite the picture.
// A picture named as another format than the PNG written would mislead every program that opens
// it by its name: refused, with the name to use.
void check_png_name(const std::string& path, const std::string& option) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* other : {".jpg", ".jpeg", ".jpe", ".tif", ".tiff", ".bmp", ".gif", ".webp", ".exr", ".tga", ".pgm", ".ppm",
                            ".pnm", ".svg", ".pdf", ".hdr", ".jxl", ".avif", ".heic"}) {
    if (ext == other) {
      throw InputError(option, path + ": preview writes PNG pictures, not " + ext.substr(1) + "; name the file " +
                                   std::filesystem::path(path).replace_extension(".png").string());
    }
  }
}

void check_outputs_writable(const PreviewOptions& o, const std::string& metrics) {
  check_png_name(o.output, "-o");
  if (!o.lightness.empty()) check_png_name(o.lightness, "--lightness");
  if (!o.seen.empty()) check_png_name(o.seen, "--seen");
  check_can_write(o.output);
  if (!metrics.empty()) {
    check_can_write(metrics);
    if (std::filesystem::path(metrics) == std::filesystem::path(o.output))
      throw InputError("--metrics", "is the output picture itself");
  }
  if (!o.lightness.empty()) check_can_write(o.lightness);
}

// Every option, in the order their errors are reported.
CheckedOptions check_options(const MeshOptions& mesh_options, const PreviewOptions& o) {
  CheckedOptions c;
  c.gcode_input = is_gcode(mesh_options.path);
  check_option_combinations(o, c.gcode_input);
  c.ppm = pixels_per_mm(o);
  c.view = render::parse_view(o.view);
  if (o.supersampling < 1 || o.supersampling > 8) throw InputError("--supersampling", "must lie in [1, 8]");
  if (!(o.margin >= 0 && o.margin <= 1000)) throw InputError("--margin", "must lie in [0, 1000] mm");
  if (!(o.viewing_distance > 0 && o.viewing_distance <= 10000))
    throw InputError("--viewing-distance", "must be a positive number of mm (at most 10 m)");
  if (!o.frame.empty()) c.frame = parse_frame(o.frame);
  if (!o.tool_colours.empty()) {
    c.tool_colours = parse_tool_colours(o.tool_colours);
    render::filament_style(*c.tool_colours, "--tool-colours");  // two equally light colours: refused now
  }
  if (o.sag_ratio && !(*o.sag_ratio > 0 && *o.sag_ratio <= 100))
    throw InputError("--sag-ratio", "must lie in (0, 100]: mm of overhang per mm of sag (the paper's 1.6)");
  if (!(o.filament_diameter > 0 && o.filament_diameter <= 10))
    throw InputError("--filament-diameter", "must be a positive number of mm (at most 10)");
  c.load = mesh_options.load_options();
  mesh_options.tone_options();  // its errors now, not after the work
  if (!c.gcode_input) c.setup = print_setup(o.settings, mesh_options, o.slicing, o.no_hatching);
  c.metrics = o.compare ? (o.metrics.empty() ? metrics_path(o.output) : o.metrics) : std::string();
  check_outputs_writable(o, c.metrics);
  return c;
}

using Warnings = std::vector<std::pair<std::string, std::string>>;    // (file, text)
using JsonFields = std::vector<std::pair<std::string, std::string>>;  // (key, JSON value)

// The print as beads, and what it was made with.
struct PrintInput {
  std::vector<render::Bead> beads;
  std::optional<render::GcodeRead> gcode;  // a G-code input (its beads moved to `beads`)
  settings::Settings settings;
  std::array<render::Rgb, 2> colours{};  // of T0 and T1
  bool older_hatch3d = false;            // an older hatch3d file: it names its black extruder, no tone model
  std::string mesh_path;                 // the textured mesh, where one is read
  // A G-code that records how slice placed its models: each (path, placement), the plate rebuilt
  // from them (then mesh_path is the first).
  std::vector<std::pair<std::string, std::string>> recorded;
};

// The textured mesh: the target drawn, or the mesh input sliced.
struct TargetMesh {
  mesh::TexturedMesh mesh;
  texture::MeshTones tones;
  texture::ToneOptions tone_source;  // how its tones were read (the default where none is read)
};

// What the line on stderr at the end tells.
struct PreviewResult {
  Warnings warnings;
  render::Camera camera;
  bool have_print = false;
  std::size_t bead_count = 0;
  std::optional<render::Comparison> comparison;
};

// The work of a preview once its options are checked: read or plan the print, draw it and/or
// its target with one camera, compare, write.
class PreviewRun {
 public:
  PreviewRun(const MeshOptions& mesh_options, const PreviewOptions& o, const CheckedOptions& c, ProgressBar& bar,
             StageClock& clock, PreviewResult& result)
      : mesh_options_(mesh_options), o_(o), c_(c), bar_(bar), clock_(clock), result_(result) {
    shading_.supersampling = o.supersampling;
    shading_.progress = bar.callback();
  }

  void run() {
    const bool want_mesh = o_.texture_only || o_.compare;
    PrintInput in = c_.gcode_input ? read_gcode_input(want_mesh) : mesh_input();
    // Each filament in its colour (--tool-colours over what the settings say); the darker
    // prints the black layers.
    const std::array<render::Rgb, 2> colours_drawn = c_.tool_colours ? *c_.tool_colours : in.colours;
    const render::BeadStyle style = bead_style(colours_drawn, in.settings);
    double max_slope = 80;
    if (settings::find_setting("max_slope")) max_slope = in.settings.number("max_slope");

    TargetMesh target_mesh;
    if (want_mesh || !c_.gcode_input) target_mesh = load_target_mesh(in);
    if (!c_.gcode_input && !o_.texture_only) plan_mesh_beads(target_mesh, in);
    result_.bead_count = in.beads.size();

    const bool draw_print = !o_.texture_only;
    render::Box part = render::bead_box(in.beads, o_.show_tower);
    if (draw_print && empty(part)) throw InputError(mesh_options_.path, "no bead of the part to show (only prime tower and skirt: try --show-tower)");
    if (o_.compare && c_.gcode_input) place_print_over_mesh(target_mesh.mesh, in, part);
    result_.camera = preview_camera(draw_print, want_mesh, part, target_mesh.mesh);

    render::Render print, target;
    if (draw_print) {
      print = render::render_beads(in.beads, result_.camera, style, shading_);
      result_.have_print = true;
      clock_.lap("render print");
    }
    // The target: the texture as these two filaments can show it, under the print's tone model.
    const tone::ToneMap target_tone(preview_tone(in.settings, style, target_mesh.tone_source.source, in.older_hatch3d));
    if (want_mesh) {
      target = render::render_mesh(target_mesh.mesh, target_mesh.tones, target_tone, result_.camera, shading_);
      clock_.lap("render target");
    }
    if (o_.compare) {
      compare_and_write(target, print, in.mesh_path, max_slope, target_tone, colours_drawn, style);
    } else {
      write_picture(result_.have_print ? print : target);
    }
    clock_.lap("write");
  }

 private:
  // A G-code input read back as a printer moves, with its own settings; the mesh it names is
  // needed only where the target is drawn.
  PrintInput read_gcode_input(bool want_mesh) {
    PrintInput in;
    render::GcodeOptions go;
    go.filament_diameter = o_.filament_diameter;
    go.progress = bar_.callback();
    in.gcode = render::read_gcode(mesh_options_.path, go);
    clock_.lap("read G-code");
    for (const auto& w : in.gcode->warnings) result_.warnings.emplace_back(mesh_options_.path, w);
    in.settings = settings_of(*in.gcode, mesh_options_.path);
    apply_tone_options(mesh_options_, in.settings);  // how to read the mesh's tones, as given
    in.colours = render::tool_colours(*in.gcode);
    const auto said = [&](const char* key) {
      return std::any_of(in.gcode->settings.begin(), in.gcode->settings.end(), [&](const auto& kv) { return kv.first == key; });
    };
    in.older_hatch3d = (in.gcode->black_tool >= 0 || in.gcode->white_tool >= 0) && !said("tone_model");
    in.beads = std::move(in.gcode->beads);
    if (want_mesh) {
      const auto& sources = in.gcode->sources;
      const bool placed = !sources.empty() && std::all_of(sources.begin(), sources.end(), [](const auto& s) { return !s.second.empty(); });
      if (!o_.mesh.empty() && sources.size() > 1) {
        throw InputError("--mesh", "the G-code holds " + std::to_string(sources.size()) +
                                       " models (;Source: lines) and --mesh names one: leave out --mesh, with the models "
                                       "where slice read them or beside the G-code");
      }
      in.mesh_path = !o_.mesh.empty() ? o_.mesh : resolve_source(in.gcode->source, mesh_options_.path);
      if (in.mesh_path.empty()) {
        throw InputError(mesh_options_.path, "names no mesh (no ;Source: line): give the textured mesh with --mesh FILE");
      }
      for (const auto& [source, placement] : sources) {
        const std::string path = resolve_source(source, mesh_options_.path);
        std::error_code ec;
        if (o_.mesh.empty() && !std::filesystem::exists(path, ec)) {
          // Neither from here nor beside the G-code: the file was sliced elsewhere, or moved.
          throw InputError(path, "no such file (the mesh the G-code's ;Source: line names, looked for from here and "
                                 "beside the G-code): give the textured mesh with --mesh FILE");
        }
        // The models as slice placed them, whatever mesh options this command was given.
        if (placed) in.recorded.emplace_back(o_.mesh.empty() ? path : o_.mesh, placement);
      }
    }
    return in;
  }

  // A mesh input: the settings it is sliced with, its beads planned later.
  PrintInput mesh_input() const {
    PrintInput in;
    in.settings = c_.setup->settings;
    in.mesh_path = mesh_options_.path;
    in.colours = {in.settings.colour("extruder0.colour"), in.settings.colour("extruder1.colour")};
    return in;
  }

  // How the beads are drawn: the filaments' colours, the tower or not, the sag.
  render::BeadStyle bead_style(const std::array<render::Rgb, 2>& colours_drawn,
                               const settings::Settings& settings) const {
    render::BeadStyle style =
        render::filament_style(colours_drawn, c_.tool_colours ? "--tool-colours" : mesh_options_.path);
    style.show_support = o_.show_tower;
    style.sag = !o_.no_sag;
    // The material's sag model, as the hatching used it; linear even where sag_table is set.
    style.sag_ratio = o_.sag_ratio ? *o_.sag_ratio : settings.number("sag_ratio");
    return style;
  }

  // The textured mesh and its tones, read as the print's settings say.
  TargetMesh load_target_mesh(const PrintInput& in) {
    TargetMesh t;
    t.tone_source = pipeline::tone_options(in.settings);
    if (!in.recorded.empty()) {
      Plate plate = load_recorded_plate(in.recorded, mesh_options_.path, c_.load, t.tone_source, bar_.callback());
      t.mesh = std::move(plate.mesh);
      t.tones = std::move(plate.tones);
      for (const auto& [path, line] : plate.warnings) result_.warnings.emplace_back(path, line);
    } else {
      MeshOptions mo = mesh_options_;
      mo.path = in.mesh_path;
      LoadedMesh loaded = load_with_tones(mo, c_.load, t.tone_source, bar_.callback());
      t.mesh = std::move(loaded.mesh);
      t.tones = std::move(loaded.tones);
      for (const auto& w : t.mesh.report.warnings) result_.warnings.emplace_back(in.mesh_path, w);
    }
    clock_.lap("load mesh");
    for (const auto& w : t.tones.warnings) result_.warnings.emplace_back(t.mesh.source_path, w);
    return t;
  }

  // A mesh input's print: sliced, hatched and planned in memory as `slice` would, as beads.
  void plan_mesh_beads(const TargetMesh& t, PrintInput& in) {
    pipeline::PrintSetup setup = *c_.setup;
    (void)pipeline::place_prime_tower(setup, t.mesh, mesh_options_.path);  // where `slice` would put it
    slice::SliceOptions s = setup.slicing;
    s.progress = bar_.callback();
    const slice::Slicer slicer(t.mesh, s);
    if (slicer.layer_count() == 0) throw InputError(mesh_options_.path, "the mesh has no layers to print (is it flat?)");
    slice::SliceReport report;
    const tone::ToneMap tone_map(pipeline::tone_settings(in.settings, t.tone_source.source));
    pipeline::plan_layers(t.mesh, t.tones, tone_map, slicer, setup,
                          [&](toolpath::LayerPlan&& plan) { render::append_plan_beads(plan, in.beads); }, {}, report,
                          bar_.callback());
    for (const auto& w : slice::warning_summary(report)) result_.warnings.emplace_back(in.mesh_path, w);
    clock_.lap("slice, hatch and toolpaths");
    if (in.beads.empty()) throw InputError(mesh_options_.path, "nothing to print: no layer has a bead");
  }

  // --compare of a G-code: a G-code of another slicer has no transform, so its part is centred
  // over the mesh (and `part` follows); a hatch3d one well off the mesh is warned of.
  void place_print_over_mesh(const mesh::TexturedMesh& m, PrintInput& in, render::Box& part) {
    const render::Box model = render::mesh_box(m);
    const render::Box printed = render::bead_box(in.beads, false);
    if (!in.gcode->transformed && !empty(printed)) {
      const double dx = (model.min[0] + model.max[0] - printed.min[0] - printed.max[0]) / 2;
      const double dy = (model.min[1] + model.max[1] - printed.min[1] - printed.max[1]) / 2;
      for (auto& b : in.beads) b.from[0] += dx, b.to[0] += dx, b.from[1] += dy, b.to[1] += dy;
      result_.warnings.emplace_back(mesh_options_.path, "the G-code has no hatch3d settings: its part was centred over the mesh in x and y");
      part = render::bead_box(in.beads, o_.show_tower);
    }
    if (!empty(printed)) {
      // Boxes sharing less than half of the larger one: the comparison would compare two things
      // (a model sliced with --scale 2 against the same model unscaled, say).
      const render::Box now = in.gcode->transformed ? printed : render::bead_box(in.beads, false);  // moved when centred
      double shared = 1, larger = 1;
      for (int a = 0; a < 3; ++a) {
        shared *= std::max(0.0, std::min(now.max[a], model.max[a]) - std::max(now.min[a], model.min[a]));
        const double p = now.max[a] - now.min[a], q = model.max[a] - model.min[a];
        larger *= std::max(p, q);
      }
      if (!(shared >= 0.5 * larger)) {
        char text[320];
        std::snprintf(text, sizeof text,
                      "the print and the mesh do not line up (their boxes share %.0f%% of the larger): is it the mesh that "
                      "was sliced, with the same --unit, --scale, --fit, --up and --rotate? Give those, or the mesh with --mesh",
                      larger > 0 ? 100 * shared / larger : 0.0);
        throw InputError(in.recorded.empty() ? mesh_options_.path : in.mesh_path, text);
      }
    }
    if (in.gcode->transformed && !empty(printed)) {
      double worst = 0;
      for (int a = 0; a < 3; ++a)
        worst = std::max({worst, std::abs(printed.min[a] - model.min[a]), std::abs(printed.max[a] - model.max[a])});
      if (worst > 1) {
        char text[200];
        std::snprintf(text, sizeof text,
                      "the print's extent differs from the mesh's by up to %.1f mm: was it sliced with other --unit, "
                      "--scale, --up or placement options?",
                      worst);
        result_.warnings.emplace_back(mesh_options_.path, text);
      }
    }
  }

  // --frame, or the box of what is drawn (the part, the mesh or both) with --margin around it.
  render::Camera preview_camera(bool draw_print, bool want_mesh, const render::Box& part,
                                const mesh::TexturedMesh& m) const {
    if (c_.frame) return render::make_camera(c_.view, c_.ppm, *c_.frame);
    render::Box box = draw_print ? part : render::mesh_box(m);
    if (want_mesh) box = render::unite(box, render::mesh_box(m));
    return render::make_camera(c_.view, c_.ppm, render::grow(box, o_.margin));
  }

  // The eye's blur at --viewing-distance, reaching at most across the picture.
  render::BlurKernel eye_blur() const {
    render::EyeModel eye;
    eye.viewing_distance_mm = o_.viewing_distance;
    const int diagonal = static_cast<int>(std::ceil(std::hypot(result_.camera.width, result_.camera.height)));
    return render::eye_kernel(eye, c_.ppm, diagonal);
  }

  // --compare: both renders as the eye sees them, compared; the metrics JSON and target | print |
  // tone error.
  void compare_and_write(const render::Render& target, const render::Render& print, const std::string& mesh_path,
                         double max_slope, const tone::ToneMap& target_tone,
                         const std::array<render::Rgb, 2>& colours_drawn, const render::BeadStyle& style) {
    const render::BlurKernel kernel = eye_blur();
    // The print's lightness: a printer's own curves when given (a simulated printer), else the
    // calibration it was sliced with, else Murray-Davies.
    const tone::Calibration& calibration = printer_.has_curves() ? printer_ : target_tone.settings().calibration;
    result_.comparison =
        render::compare_renders(target, print, kernel, max_slope, calibration.has_curves() ? &calibration : nullptr);
    if (!o_.measure.empty()) write_patch_measurements(print);
    if (!o_.seen.empty()) render::write_png(o_.seen, render::seen_image(*result_.comparison, print));
    clock_.lap("compare");
    const std::string text = render::comparison_json(
        *result_.comparison, metrics_fields(mesh_path, kernel, max_slope, target_tone, colours_drawn, style));
    write_file_atomically(c_.metrics, [&](std::ostream& out) { out << text; });
    render::write_png(o_.output, render::comparison_image(target, print, *result_.comparison, shading_.background, caption()));
  }

  // --measure: the patches this view sees, as the print shows them, as calibrate fit reads them.
  void write_patch_measurements(const render::Render& print) {
    const calibrate::Layout layout = calibrate::read_layout(o_.measure);
    const auto seen = calibrate::measure_patches(layout, result_.camera, print, result_.comparison->print_seen);
    if (seen.empty()) result_.warnings.emplace_back(o_.measure, "this view sees none of the layout's patches square enough to measure");
    const std::string csv = patches_path(o_.output);
    write_file_atomically(csv, [&](std::ostream& out) {
      out << "id,L*\n";
      for (const auto& m : seen) out << m.id << "," << settings::format_number(std::round(m.lightness * 1e5) / 1e3) << "\n";
    });
  }

  // What the comparison's picture says of how it was seen: the view, and the eye's distance
  // (the blur), since both change the tones compared.
  std::string caption() const {
    const render::View& v = result_.camera.view;
    const std::string named = o_.view.find(',') == std::string::npos ? o_.view + " " : "";
    return "VIEW " + named + "FROM AZIMUTH " + settings::format_number(std::round(v.azimuth_deg * 10) / 10) + ", ELEVATION " +
           settings::format_number(std::round(v.elevation_deg * 10) / 10) + ", EYE AT " +
           settings::format_number(o_.viewing_distance) + " MM";
  }

  // The picture drawn (print or target), and with --lightness its lightness.
  void write_picture(const render::Render& shown) const {
    if (!o_.lightness.empty()) render::write_png(o_.lightness, render::lightness_image(shown));
    render::write_png(o_.output, render::shaded_image(shown));
  }

  // The metrics JSON's fields before the comparison's own: what was compared, and how.
  JsonFields metrics_fields(const std::string& mesh_path, const render::BlurKernel& kernel, double max_slope,
                            const tone::ToneMap& target_tone, const std::array<render::Rgb, 2>& colours_drawn,
                            const render::BeadStyle& style) const {
    const render::Camera& camera = result_.camera;
    JsonFields extra = {
        {"input", json_text(mesh_options_.path)},
        {"mesh", json_text(mesh_path)},
        {"view", nlohmann::json({{"azimuth_deg", c_.view.azimuth_deg}, {"elevation_deg", c_.view.elevation_deg}}).dump()},
        {"px_per_mm", json_number(c_.ppm)},
        {"width_px", std::to_string(camera.width)},
        {"height_px", std::to_string(camera.height)},
        {"viewing_distance_mm", json_number(o_.viewing_distance)},
        {"eye_kernel", nlohmann::json({{"a_mm", kernel.a_mm}, {"radius_px", kernel.radius_px}}).dump()},
        {"max_slope_deg", json_number(max_slope)},
        {"tone", tone_json(target_tone, colours_drawn, style)},
        {"sag_ratio", style.sag ? json_number(style.sag_ratio) : "null"},
        // What the print's lightness is predicted by: the eye mixing the filaments' light, or the
        // calibration's curves of the printer the print was sliced for.
        {"print_lightness_from", printer_.has_curves()    ? json_text("printer curves " + printer_.source)
                                 : target_tone.calibrated() ? json_text("calibration " + target_tone.settings().calibration.source)
                                                            : json_text("Murray-Davies")}};
    if (!c_.gcode_input) extra.emplace_back("hatching", c_.setup->hatched ? "true" : "false");
    return extra;
  }

  const MeshOptions& mesh_options_;
  const PreviewOptions& o_;
  const CheckedOptions& c_;
  ProgressBar& bar_;
  StageClock& clock_;
  PreviewResult& result_;
  render::Shading shading_;
  tone::Calibration printer_ = o_.printer_curves.empty() ? tone::Calibration{} : tone::read_calibration(o_.printer_curves);
};

// The warnings, then one line: the picture's size, the beads drawn and the tone error.
void print_summary(const PreviewOptions& o, const std::string& metrics, const PreviewResult& r) {
  for (const auto& [file, w] : r.warnings) std::cerr << "warning: " << file << ": " << w << "\n";
  std::cerr << o.output << ": " << r.camera.width << " x " << r.camera.height << " px";
  if (r.have_print) std::cerr << ", " << r.bead_count << " beads";
  if (r.comparison && r.comparison->lightness.all.mae) {
    // The physical error: what the eye sees of the print against the target, in L*.
    const render::ToneStats& l = r.comparison->lightness.all;
    char text[200];
    std::snprintf(text, sizeof text, ", tone error %.1f L* (print %.1f, target %.1f)", 100 * *l.mae, 100 * *l.print_mean,
                  100 * *l.target_mean);
    std::cerr << text;
    if (l.correlation) {
      std::snprintf(text, sizeof text, ", correlation %.3f", *l.correlation);
      std::cerr << text;
    }
    std::cerr << " (" << metrics << ")";
  }
  std::cerr << "\n";
}

int run_preview(const MeshOptions& mesh_options, const PreviewOptions& o) {
  const CheckedOptions checked = check_options(mesh_options, o);
  StageClock clock;
  PreviewResult result;
  {
    ProgressBar bar(mesh_options.quiet);  // erased before the summary is printed
    PreviewRun(mesh_options, o, checked, bar, clock, result).run();
  }
  if (!mesh_options.quiet) print_summary(o, checked.metrics, result);
  if (o.timings) print_timings(clock.laps());
  return 0;
}

const char* kFooter = R"(Inputs:
  IN.gcode (.gcode, .gco, .g, .nc, .ngc)  read as a printer would: G0/G1 X Y Z E, G2/G3 arcs,
    G92, M82/M83, G90/G91, G20/G21, T0/T1. A bead is a move with X/Y motion that pushes filament;
    its cross-section is filament area x E / length, its width eq. 5 inverted with the layer's Z
    step as height. hatch3d's own files end with ;SETTING lines: they give the filament
    diameters and colours (extruder0.colour, extruder1.colour; older files: black_extruder and
    white_extruder, drawn #333333 and #f0f0eb), the tone model, the sag ratio and the machine
    transform (origin, object_x/y, nozzle offsets), which is undone so that the picture is in
    the mesh's frame. Other G-code: bed coordinates, --filament-diameter, T0 #333333 and
    T1 #f0f0eb unless --tool-colours.
  MESH  sliced, hatched and planned in memory as `hatch3d slice` would with the same --profile,
    --set and --no-hatching (no G-code is written); colours, tone model and sag ratio from those
    settings.

Views (--view): front looks along +y at the model's -y face (x right, z up); right, back, left
  turn the eye about z by 90, 180, 270 degrees; top looks down (x right, y up); iso is
  AZ,EL = 45,35.26; "AZ,EL" gives any azimuth and elevation in degrees (EL > 0 from above).
  Beads sag (--no-sag: rigid): the side of a bead that overhangs the layer below hangs down
  over it by min(overhang / A, layer height), A = the sag_ratio setting (of the G-code or the
  settings; 1.6 if none says: 0.16 mm of overhang sags 0.1 mm), or --sag-ratio (DESIGN.md
  eq. 1's linear model; a sag_table setting is not drawn: the preview's sag stays linear), so
  vertical hatching shows also seen straight from the front, as on the printer. Rigid beads
  show every layer's full height at elevation 0: vertical hatching then shows only from above
  or below (iso, "0,30").

Pictures: 8-bit sRGB PNG. Beads are their eq. 5 cross-sections (flat top and bottom, round
  sides) swept along the moves, with round joints, each filament in its colour (the darker one
  prints the black layers; --tool-colours C0,C1 sets T0's and T1's, #rrggbb); diffuse light
  from the eye, 20 degrees above. --texture-only draws the target: the mesh in the grey the
  print should show for its tone (as the hatching reads the texture, --tone-source), mapped by
  tone_range into what the two filaments can show (filaments: L* 0..100 scaled between the
  filaments' L*; clip: kept, clipped to them). Prime tower and skirt are hidden unless
  --show-tower. --lightness writes L*/100 of the unshaded colour's luminance x 255 as grey,
  coverage as alpha.

--compare: target | print | tone error in one PNG, and metrics in JSON. The physics: the eye
  averages light, not lightness. A pattern of the two filaments with a share f of the light one
  looks like the luminance Y = (1 - f) Y_dark + f Y_light (Murray-Davies): half #f0f0eb and
  half #333333 looks like L* 73, not the 58 halfway between their L*. So each pixel holds the
  mean linear luminance Y of what its samples see (the filament's colour; the target's grey),
  and the eye's optics blur Y in linear light: Naesaenen's contrast sensitivity
  H(f) = exp(-f / (c ln L + d)), c = 0.525, d = 3.91, L = 11 cd/m^2, f in cycles per degree, as
  its point spread a / (2 pi (a^2 + r^2)^(3/2)) with 2 pi a = (mm per degree at
  --viewing-distance) / (c ln L + d) (a = 0.16 mm at 300 mm), cut where the weight outside is
  below 1 % and normalised to 1; each render is weighted by its own coverage, so the background
  does not bleed in. Only the blurred Y becomes L*/100. Metrics over the pixels both cover
  (mae: mean absolute difference; correlation: Pearson; print_mean, target_mean), in L*/100
  ("metric": "lightness"), for the whole view and per surface class of the target's normal:
  vertical (within 10 degrees of horizontal), horizontal (rising more than max_slope, 80
  degrees by default), diagonal between; a class with no pixels has pixels 0 and null metrics.
  "coverage" holds the same for the blurred share of the light filament (print) against the
  share the tone model asks for (target): what the hatching makes, blind to how light mixes.
  "tone" says the model, range, colours of T0 and T1 and which is dark. The error map is the
  L* difference: white where print and target agree, red where the print is lighter, blue
  where darker (full colour at 25 L*).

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
  add_slice_options(*sub, o->slicing);
  sub->add_flag("--no-hatching", o->no_hatching, "Mesh input: the reference print without hatching (no eq. 1-5)");
  sub->add_flag("--texture-only", o->texture_only,
                "Draw the textured mesh (the target) instead, in the grey the print should show for its tone");
  sub->add_flag("--compare", o->compare, "Draw target | print | tone error and write the metrics (see below)");
  sub->add_option("--mesh", o->mesh, "G-code input with --compare or --texture-only: the textured mesh (default: the "
                                      "file's ;Source: line)");
  sub->add_option("--viewing-distance", o->viewing_distance, "--compare: the eye's distance from the print, mm")
      ->capture_default_str();
  sub->add_option("--metrics", o->metrics, "--compare: the JSON of metrics (default: OUT.png with .json)");
  sub->add_option("--printer-curves", o->printer_curves,
                  "--compare: predict the print by these curves (a tone.json) instead of Murray-Davies: a simulated printer")
      ->type_name("TONE.JSON");
  sub->add_option("--measure", o->measure,
                  "--compare of a calibration print: write the L* of each patch of this layout that the view sees to "
                  "OUT.patches.csv (for calibrate fit)")
      ->type_name("LAYOUT.JSON");
  sub->add_option("--seen", o->seen,
                  "--compare: also write the print as it is seen there (the middle panel) alone, as an 8-bit sRGB grey "
                  "PNG on a dark background: a synthetic photo of the print (calibrate fit --photo)");
  sub->add_option("--lightness", o->lightness,
                  "Also write the unshaded lightness as a PNG: grey = L*/100 of the colour's luminance x 255, alpha = "
                  "coverage");
  sub->add_option("--filament-diameter", o->filament_diameter,
                  "G-code without hatch3d settings: filament diameter of every tool, mm")
      ->capture_default_str();
  sub->add_option("--tool-colours", o->tool_colours,
                  "C0,C1: the sRGB colours #rrggbb of T0's and T1's filaments (default: the G-code's or settings' "
                  "extruder0.colour and extruder1.colour, else #333333,#f0f0eb); the darker is the dark filament");
  sub->add_option("--supersampling", o->supersampling,
                  "Jittered samples per pixel along each axis, 1..8 (layers about a pixel high alias into moire bands "
                  "without)")
      ->capture_default_str();
  sub->add_flag("--no-sag", o->no_sag,
                "Rigid beads: do not hang the side of a bead that overhangs the layer below down over it");
  sub->add_option("--sag-ratio", o->sag_ratio,
                  "The sag model's A: an overhang of A x s mm sags s mm (linear, DESIGN.md eq. 1; default the "
                  "sag_ratio setting of the G-code or settings, else 1.6: the paper's 0.16 mm for 0.1 mm)");
  sub->add_flag("--timings", o->timings, "Print the wall time of each stage on stderr");
  sub->footer(kFooter);
  return {sub, [mesh, o]() -> int {
            return run_reporting_errors_for(mesh->path, [&]() { return run_preview(*mesh, *o); });
          }};
}

}  // namespace hatch3d::cli
