// SPDX-License-Identifier: GPL-3.0-or-later
#include "apps/hatch3d/mesh_options.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <map>
#include <algorithm>

#include "apps/hatch3d/settings_options.h"
#include "core/error.h"

namespace hatch3d::cli {

namespace {

// The options of kPartOptions, bound to `o`.
void add_part_options(CLI::App& command, MeshOptions& o) {
  command.add_option("--unit", o.unit, "Unit of the file's coordinates: mm, cm, m, in, auto (glTF: m, else mm)")
      ->capture_default_str();
  command.add_option("--scale", o.scale, "Extra scale factor applied after the unit")->capture_default_str();
  command.add_option("--fit", o.fit, "Scale so that the longest side is this many mm (after --up and --rotate; instead of --scale)")
      ->type_name("MM");
  command.add_option("--height", o.height, "Scale so that the height is this many mm (after --up and --rotate; instead of --scale)")
      ->type_name("MM");
  command.add_option("--up", o.up,
                     "The file's up axis, turned to +z: x, y, z, -x, -y, -z, auto (glTF, COLLADA, AC3D: y, else z; Blender and "
                     "Maya write OBJ with y up)")
      ->capture_default_str();
  command.add_option("--rotate", o.rotate,
                     "Then turn the model about its centre by X,Y,Z degrees about the x, y and z axes, in that order "
                     "(quarter turns exact), before it is placed")
      ->type_name("X,Y,Z");
  command.add_option("--texture", o.texture,
                     "An image for the faces that have UVs but no texture in the file (an OBJ without its MTL, a PLY)")
      ->type_name("IMG");
  command.add_flag("--no-repair", o.no_repair, "Report problems but do not remove duplicate or zero-area faces or reorient");
}

}  // namespace

void add_mesh_options(CLI::App& command, MeshOptions& o, bool self_intersection_test, bool several) {
  o.self_intersections_by_default = self_intersection_test;
  if (several) {
    command
        .add_option("MESH", o.paths,
                    "Mesh files: OBJ(+MTL), glTF (.gltf/.glb), PLY, STL, 3MF, OFF, ...; several are arranged side by side on "
                    "the plate, and the options that shape a model (--unit, --scale, --fit, --height, --up, --rotate, "
                    "--texture, --no-repair) given after a file apply to that file only")
        ->required()
        ->each([&o](const std::string& path) {
          if (o.path.empty()) o.path = path;
        });
  } else {
    command.add_option("MESH", o.path, "Mesh file: OBJ(+MTL), glTF (.gltf/.glb), PLY, STL, 3MF, OFF, ...")->required();
  }
  add_part_options(command, o);
  if (several) {
    for (const char* name : kPartOptions) command.get_option(name)->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  }
  command.add_flag("--no-center", o.no_center, "Keep x and y as in the file (default: centre on x = y = 0)");
  command.add_flag("--no-place", o.no_place, "Keep z as in the file (default: min z = 0, on the build plate)");
  if (self_intersection_test) {
    command.add_flag("--no-self-intersections", o.no_self_intersections, "Skip the self-intersection test (faster)");
  } else {
    command.add_flag("--self-intersections", o.self_intersections,
                     "Also run the whole-mesh self-intersection test (slow on big meshes; crossing outlines are found "
                     "and resolved exactly per layer anyway)");
  }
  add_setting_option(command, "tone_source", o.tone_source);
  add_setting_option(command, "default_grey", o.default_grey);
  command.add_flag("-q,--quiet", o.quiet, "Print no warnings or progress");
}

std::vector<MeshOptions> part_options(const CLI::App& command, const MeshOptions& parsed) {
  // Replays, per model, the part options as the user gave them, in order: those before the first
  // MESH, then the model's own. CLI11 keeps each option's values in order and the order of every
  // value parsed, so the k-th time an option appears in parse_order() is its k-th result.
  const CLI::Option* mesh_option = command.get_option("MESH");
  std::vector<std::vector<std::string>> args(1);  // [0]: before the first MESH
  std::map<const CLI::Option*, std::size_t> seen;
  for (const CLI::Option* option : command.parse_order()) {
    const std::size_t k = seen[option]++;
    if (option == mesh_option) {
      args.emplace_back();
      continue;
    }
    const std::string name = option->get_name();
    if (std::find(std::begin(kPartOptions), std::end(kPartOptions), name) == std::end(kPartOptions)) continue;
    if (option->get_type_size() == 0) args.back().push_back(name);  // a flag
    else if (k < option->results().size()) args.back().push_back(name + "=" + option->results()[k]);
  }
  std::vector<MeshOptions> parts;
  const MeshOptions defaults;
  for (std::size_t p = 0; p < parsed.paths.size(); ++p) {
    MeshOptions part = parsed;
    part.path = parsed.paths[p];
    part.paths = {};
    part.unit = defaults.unit, part.up = defaults.up, part.rotate = defaults.rotate, part.texture = defaults.texture;
    part.scale = defaults.scale, part.fit = defaults.fit, part.height = defaults.height, part.no_repair = defaults.no_repair;
    CLI::App replay;
    add_part_options(replay, part);
    for (const char* name : kPartOptions) replay.get_option(name)->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    std::vector<std::string> given = args[0];
    if (p + 1 < args.size()) given.insert(given.end(), args[p + 1].begin(), args[p + 1].end());
    std::reverse(given.begin(), given.end());  // CLI11 takes the arguments last first
    replay.parse(given);
    parts.push_back(std::move(part));
  }
  return parts;
}

mesh::LoadOptions MeshOptions::load_options() const {
  mesh::LoadOptions lo;
  lo.unit = mesh::parse_unit(unit);
  lo.up = mesh::parse_up_axis(up);
  if (!(scale > 0) || !std::isfinite(scale)) throw InputError("--scale", "must be a positive finite number");
  lo.scale = scale;
  const int sizes = (scale != 1.0) + fit.has_value() + height.has_value();
  if (sizes > 1) throw InputError(fit ? "--fit" : "--height", "give one of --scale, --fit and --height");
  if (fit && !(*fit > 0 && std::isfinite(*fit))) throw InputError("--fit", "must be a positive number of mm");
  if (height && !(*height > 0 && std::isfinite(*height))) throw InputError("--height", "must be a positive number of mm");
  lo.fit_mm = fit.value_or(0);
  lo.height_mm = height.value_or(0);
  if (!rotate.empty()) {
    std::array<double, 3> degrees{};
    std::size_t at = 0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t comma = rotate.find(',', at);
      const std::string part = rotate.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
      char* end = nullptr;
      degrees[static_cast<std::size_t>(k)] = std::strtod(part.c_str(), &end);
      const bool last = k == 2;
      if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(degrees[static_cast<std::size_t>(k)]) ||
          (last != (comma == std::string::npos))) {
        throw InputError("--rotate", "expected X,Y,Z in degrees (e.g. 90,0,0), got '" + rotate + "'");
      }
      at = comma + 1;
    }
    lo.rotate_deg = degrees;
  }
  lo.center = !no_center;
  lo.place_on_plate = !no_place;
  lo.repair = !no_repair;
  lo.check_self_intersections = self_intersections_by_default ? !no_self_intersections : self_intersections;
  lo.texture = texture;
  return lo;
}

texture::ToneOptions MeshOptions::tone_options() const {
  texture::ToneOptions to;
  to.source = texture::parse_tone_source(tone_source.value_or("lightness"));
  const double grey = default_grey.value_or(0.5);
  if (!(grey >= 0 && grey <= 1)) throw InputError("--default-grey", "must lie in [0, 1]");
  to.default_grey = grey;
  return to;
}

void apply_tone_options(const MeshOptions& options, settings::Settings& settings) {
  options.tone_options();  // the options' own errors, named as the user typed them
  if (options.tone_source) settings.set("tone_source", *options.tone_source, "--tone-source");
  if (options.default_grey) settings.set("default_grey", settings::format_number(*options.default_grey), "--default-grey");
}

LoadedMesh load_with_tones(const MeshOptions& options, const mesh::LoadOptions& load, const texture::ToneOptions& tone,
                           const ProgressCallback& progress) {
  mesh::LoadOptions with_progress = load;
  with_progress.progress = progress;
  LoadedMesh loaded;
  loaded.mesh = mesh::load_mesh(options.path, with_progress);
  if (progress) progress("reading textures", 1.0);
  loaded.tones = texture::prepare_tones(loaded.mesh, tone);
  return loaded;
}

void print_timings(const std::vector<std::pair<std::string, double>>& steps) {
  for (const auto& [step, seconds] : steps) std::fprintf(stderr, "time: %-20s %8.3f s\n", step.c_str(), seconds);
}

void print_warnings(const MeshOptions& options, const std::vector<std::string>& lines) {
  if (options.quiet) return;
  for (const auto& line : lines) std::cerr << "warning: " << options.path << ": " << line << "\n";
}

}  // namespace hatch3d::cli
