// SPDX-License-Identifier: GPL-3.0-or-later
// Options every command that reads a mesh shares: units, axes, placement, repair, tones.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "mesh/mesh.h"
#include "texture/texture.h"

namespace hatch3d::cli {

struct MeshOptions {
  std::string path;
  std::string unit = "auto";
  std::string up = "auto";
  double scale = 1.0;
  bool no_center = false;
  bool no_place = false;
  bool no_repair = false;
  bool no_self_intersections = false;  // the commands that test by default
  bool self_intersections = false;     // the commands that do not (slice)
  bool self_intersections_by_default = true;
  std::string tone_source = "lightness";
  double default_grey = 0.5;
  bool quiet = false;

  mesh::LoadOptions load_options() const;      // throws InputError for bad values
  texture::ToneOptions tone_options() const;   // throws InputError for bad values
};

// `self_intersection_test`: whether the whole-mesh self-intersection test runs unless
// --no-self-intersections says not (true), or only when --self-intersections asks (false).
void add_mesh_options(CLI::App& command, MeshOptions& options, bool self_intersection_test = true);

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
