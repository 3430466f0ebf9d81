// SPDX-License-Identifier: GPL-3.0-or-later
#include "apps/hatch3d/plate.h"

#include <filesystem>

#include "core/error.h"

namespace hatch3d::cli {
namespace {

// Each model's box decides its place: the moves go into the models and their placements.
void arrange(std::vector<mesh::TexturedMesh>& parts, std::vector<mesh::LoadOptions>& placed, const pipeline::PrintSetup& setup,
             const std::string& where) {
  std::vector<pipeline::PartBox> boxes;
  for (const mesh::TexturedMesh& m : parts) {
    const auto& [lo, hi] = m.report.bbox_mm;
    boxes.push_back({{{lo[0], lo[1]}, {hi[0], hi[1]}}});
  }
  const std::vector<std::array<double, 2>> moves = pipeline::arrange_parts(boxes, setup, where);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    mesh::move_on_plate(parts[i], moves[i]);
    placed[i].plate_offset_mm = moves[i];
  }
}

// The models' records for the G-code, then one mesh of them all.
void record_and_merge(Plate& plate, std::vector<mesh::TexturedMesh>& parts, const std::vector<mesh::LoadOptions>& placed) {
  for (std::size_t i = 0; i < parts.size(); ++i) plate.sources.push_back({parts[i].source_path, mesh::placement_text(placed[i])});
  plate.mesh = mesh::merge_meshes(std::move(parts));
}

}  // namespace

Plate load_plate(const std::vector<MeshOptions>& options, const pipeline::PrintSetup& setup, const texture::ToneOptions& tone,
                 const ProgressCallback& progress) {
  Plate plate = load_plate_models(options, setup, progress);
  if (progress) progress("reading textures", 1.0);
  plate.tones = texture::prepare_tones(plate.mesh, tone);
  return plate;
}

Plate load_plate_models(const std::vector<MeshOptions>& options, const pipeline::PrintSetup& setup,
                        const ProgressCallback& progress) {
  Plate plate;
  std::vector<mesh::TexturedMesh> parts;
  std::vector<mesh::LoadOptions> placed;
  for (const MeshOptions& o : options) {
    mesh::LoadOptions load = o.load_options();
    load.progress = progress;
    parts.push_back(mesh::load_mesh(o.path, load));
    load.progress = {};
    placed.push_back(load);
    pipeline::check_model_fits(parts.back(), setup.printer, o.path);
    for (const std::string& w : parts.back().report.warnings) plate.warnings.emplace_back(o.path, w);
    for (const std::string& w : pipeline::size_warnings(parts.back(), setup)) plate.warnings.emplace_back(o.path, w);
  }
  // --no-center is global: the models keep their places from the files (an assembly exported part
  // by part), else they are arranged.
  if (parts.size() > 1 && !options.front().no_center) arrange(parts, placed, setup, options.front().path);
  record_and_merge(plate, parts, placed);
  if (options.size() > 1) pipeline::check_model_fits(plate.mesh, setup.printer, plate.mesh.source_path);
  return plate;
}

Plate load_recorded_plate(const std::vector<std::pair<std::string, std::string>>& sources, const std::string& gcode_path,
                          const mesh::LoadOptions& load, const texture::ToneOptions& tone, const ProgressCallback& progress) {
  Plate plate;
  std::vector<mesh::TexturedMesh> parts;
  std::vector<mesh::LoadOptions> placed;
  for (const auto& [path, placement] : sources) {
    mesh::LoadOptions o = load;
    mesh::parse_placement(placement, o, gcode_path);
    o.progress = progress;
    parts.push_back(mesh::load_mesh(path, o));
    o.progress = {};
    placed.push_back(o);
    for (const std::string& w : parts.back().report.warnings) plate.warnings.emplace_back(path, w);
  }
  record_and_merge(plate, parts, placed);  // each model's move on the plate is in its placement
  if (progress) progress("reading textures", 1.0);
  plate.tones = texture::prepare_tones(plate.mesh, tone);
  return plate;
}

std::string resolve_source(const std::string& source, const std::string& gcode) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (source.empty() || fs::path(source).is_absolute() || fs::exists(source, ec)) return source;
  const fs::path beside = fs::path(gcode).parent_path() / source;
  if (fs::exists(beside, ec)) return beside.string();
  return source;
}

}  // namespace hatch3d::cli
