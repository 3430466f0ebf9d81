// SPDX-License-Identifier: GPL-3.0-or-later
// Options every command that reads a mesh shares: units, axes, placement, repair, tones.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "mesh/mesh.h"
#include "settings/settings.h"
#include "texture/texture.h"

namespace hatch3d::cli {

struct MeshOptions {
  std::string path;
  std::vector<std::string> paths;  // commands that take several (slice): every MESH, in order
  std::string unit = "auto";
  std::string up = "auto";
  std::string rotate;  // "X,Y,Z" degrees; empty: none
  std::string texture;  // --texture IMG: the image for faces with UVs and no textured material
  double scale = 1.0;
  std::optional<double> fit, height;  // mm: longest side, or height, instead of --scale
  bool no_center = false;
  bool no_place = false;
  bool no_repair = false;
  bool no_self_intersections = false;  // the commands that test by default
  bool self_intersections = false;     // the commands that do not (slice)
  bool self_intersections_by_default = true;
  // The settings tone_source and default_grey, when given on the command line.
  std::optional<std::string> tone_source;
  std::optional<double> default_grey;
  bool quiet = false;

  mesh::LoadOptions load_options() const;      // throws InputError for bad values
  // For commands without settings: the options given, else lightness and 0.5. Throws InputError.
  texture::ToneOptions tone_options() const;
};

// Puts --tone-source and --default-grey, where given, into `settings` (they win over the
// profile and --set), so that what a run used is what its G-code and report record. Throws
// InputError naming the option.
void apply_tone_options(const MeshOptions& options, settings::Settings& settings);

// `self_intersection_test`: whether the whole-mesh self-intersection test runs unless
// --no-self-intersections says not (true), or only when --self-intersections asks (false).
// `several`: MESH... takes one file or more (into options.paths, the first also into path), and
// the options that shape one model (kPartOptions) may be given once per model.
void add_mesh_options(CLI::App& command, MeshOptions& options, bool self_intersection_test = true, bool several = false);

// The options that shape one model: given before the first MESH they apply to every model, after
// a MESH to that model only (the last one given wins).
inline constexpr const char* kPartOptions[] = {"--unit", "--scale", "--fit", "--height", "--up", "--rotate", "--texture",
                                               "--no-repair"};

// Each MESH's options, after `command` (set up with several = true) has parsed: `parsed` with
// that model's path and its part options (kPartOptions) as given before the first MESH and after
// its own.
std::vector<MeshOptions> part_options(const CLI::App& command, const MeshOptions& parsed);

struct LoadedMesh {
  mesh::TexturedMesh mesh;
  texture::MeshTones tones;
};

// Loads options.path and prepares its tones, telling `progress` the steps.
LoadedMesh load_with_tones(const MeshOptions& options, const mesh::LoadOptions& load, const texture::ToneOptions& tone,
                           const ProgressCallback& progress);

// Prints "time: STEP  SECONDS s" for each step on stderr.
void print_timings(const std::vector<std::pair<std::string, double>>& steps);

// Prints "warning: PATH: line" for each line on stderr, unless quiet.
void print_warnings(const MeshOptions& options, const std::vector<std::string>& lines);

}  // namespace hatch3d::cli
