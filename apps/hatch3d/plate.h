// SPDX-License-Identifier: GPL-3.0-or-later
// The models of one print: each loaded with its own options, arranged side by side on the bed
// (pipeline::arrange_parts), merged into one mesh whose layers hold them all, with its tones.
// The G-code records each model's path and placement, so that preview rebuilds the same plate.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "apps/hatch3d/mesh_options.h"
#include "gcode/gcode.h"
#include "mesh/mesh.h"
#include "pipeline/pipeline.h"
#include "texture/texture.h"

namespace hatch3d::cli {

struct Plate {
  mesh::TexturedMesh mesh;  // every model, in the layers' frame
  texture::MeshTones tones;
  std::vector<gcode::SourceFile> sources;                     // each model's path and placement text
  std::vector<std::pair<std::string, std::string>> warnings;  // (the model's path, line): load and size
};

// Loads each model of `parts` (one MeshOptions per MESH, part_options), checks that each fits the
// machine and warns when one is too small, arranges them unless --no-center keeps the files'
// places, and prepares the merged mesh's tones. Throws InputError.
Plate load_plate(const std::vector<MeshOptions>& parts, const pipeline::PrintSetup& setup, const texture::ToneOptions& tone,
                 const ProgressCallback& progress);
// The same without the tones (plate.tones empty), for a caller that decodes them beside other work.
Plate load_plate_models(const std::vector<MeshOptions>& parts, const pipeline::PrintSetup& setup,
                        const ProgressCallback& progress);

// The plate a G-code records: each ;Source: model (its path resolved, resolve_source) loaded with
// its ;Placement:, on top of `load` (the self-intersection test and the like). Throws
// InputError(the model or the G-code, reason).
Plate load_recorded_plate(const std::vector<std::pair<std::string, std::string>>& sources, const std::string& gcode_path,
                          const mesh::LoadOptions& load, const texture::ToneOptions& tone, const ProgressCallback& progress);

// A ;Source: path as written at slicing time: relative to where slice ran, or failing that to
// the G-code's folder (a G-code moved with its mesh, or previewed from elsewhere).
std::string resolve_source(const std::string& source, const std::string& gcode);

}  // namespace hatch3d::cli
