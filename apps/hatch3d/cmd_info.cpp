// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d info MESH: what the loader sees, as one JSON object on stdout.
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/hatch3d/commands.h"
#include "apps/hatch3d/mesh_options.h"
#include "apps/hatch3d/progress_bar.h"
#include "core/error.h"

namespace hatch3d::cli {
namespace {

using nlohmann::ordered_json;

ordered_json vec(const mesh::Vec3& v) { return ordered_json::array({v[0], v[1], v[2]}); }

ordered_json info_json(const mesh::TexturedMesh& m, const texture::MeshTones& tones) {
  const mesh::MeshReport& r = m.report;
  ordered_json j;
  j["file"] = m.source_path;
  j["format"] = r.format;
  j["vertices"] = m.vertex_count();
  j["faces"] = m.triangle_count();
  j["objects"] = r.objects;
  j["closed_objects"] = r.closed_objects;
  j["parts"] = r.parts;
  ordered_json materials = ordered_json::array();
  for (const auto& mat : m.materials) {
    ordered_json e;
    e["name"] = mat.name;
    e["base_color"] = {mat.base_color[0], mat.base_color[1], mat.base_color[2], mat.base_color[3]};
    e["texture"] = mat.texture >= 0 ? ordered_json(mat.texture) : ordered_json(nullptr);
    materials.push_back(e);
  }
  j["materials"] = materials;
  ordered_json textures = ordered_json::array();
  for (const auto& t : tones.textures) {
    ordered_json e;
    e["name"] = t.name;
    e["path"] = t.path.empty() ? ordered_json(nullptr) : ordered_json(t.path);
    e["embedded"] = t.path.empty();
    e["width"] = t.width;
    e["height"] = t.height;
    e["loaded"] = t.loaded;
    textures.push_back(e);
  }
  j["textures"] = textures;
  j["uv_faces"] = m.uv_triangle_count();
  j["vertex_colors"] = !m.vertex_colors.empty();
  j["tone_from"] = {{"texture", tones.stats.from_texture},
                    {"vertex_color", tones.stats.from_vertex_color},
                    {"base_color", tones.stats.from_base_color},
                    {"default_grey", tones.stats.from_default_grey}};
  j["closed"] = r.closed;
  j["manifold"] = r.manifold;
  j["self_intersecting"] = r.self_intersecting ? ordered_json(*r.self_intersecting) : ordered_json(nullptr);
  j["self_intersecting_pairs"] = r.self_intersecting_pairs;
  j["degenerate_faces"] = r.degenerate_faces;
  j["non_manifold_edges"] = r.non_manifold_edges;
  j["non_manifold_vertices"] = r.non_manifold_vertices;
  j["border_edges"] = r.border_edges;
  j["borders"] = r.borders;
  j["outward"] = r.outward;
  j["volume_mm3"] = r.volume_mm3 ? ordered_json(*r.volume_mm3) : ordered_json(nullptr);
  const auto& [lo, hi] = r.bbox_mm;
  j["bbox_mm"] = {{"min", vec(lo)}, {"max", vec(hi)}, {"size", vec({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]})}};
  j["placement"] = {{"file_unit", mesh::to_string(r.unit)},
                    {"file_up", mesh::to_string(r.up)},
                    {"rotate_deg", vec(r.rotate_deg)},
                    {"scale_to_mm", r.scale_to_mm},
                    {"translation_mm", vec(r.translation_mm)}};
  j["file_counts"] = {{"vertices", r.file_vertices}, {"faces", r.file_faces}, {"triangles", r.file_triangles},
                      {"triangles_removed", r.triangles_removed}, {"triangles_added", r.triangles_added}};
  j["repairs"] = r.repairs;
  ordered_json warnings = r.warnings;
  for (const auto& w : tones.warnings) warnings.push_back(w);
  j["warnings"] = warnings;
  return j;
}

// Loads, prepares tones, prints. Returns the exit code.
int run_info(const MeshOptions& options, bool timings) {
  const mesh::LoadOptions load = options.load_options();
  const texture::ToneOptions tone = options.tone_options();
  LoadedMesh loaded;
  {
    ProgressBar bar(options.quiet);
    loaded = load_with_tones(options, load, tone, bar.callback());
  }
  const mesh::TexturedMesh& m = loaded.mesh;
  const texture::MeshTones& tones = loaded.tones;
  print_warnings(options, m.report.warnings);
  print_warnings(options, tones.warnings);
  if (timings) print_timings(m.report.timings_s);
  std::cout << info_json(m, tones).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
  return 0;
}

}  // namespace

Command add_info_command(CLI::App& app) {
  auto options = std::make_shared<MeshOptions>();
  CLI::App* sub = app.add_subcommand("info", "Load a mesh and print what hatch3d sees, as JSON");
  add_mesh_options(*sub, *options);
  auto timings = std::make_shared<bool>(false);
  sub->add_flag("--timings", *timings, "Print the wall time of each loading step on stderr");
  return {sub, [options, timings]() -> int {
            return run_reporting_errors_for(options->path, [&]() { return run_info(*options, *timings); });
          }};
}

}  // namespace hatch3d::cli
