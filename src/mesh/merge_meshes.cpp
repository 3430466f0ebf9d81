// SPDX-License-Identifier: GPL-3.0-or-later
// Several loaded meshes as one surface: the models of one plate, sliced together so that every
// layer holds all of them and is printed with that layer's tool.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mesh/mesh.h"

namespace hatch3d::mesh {
namespace {

// The report of several parts: counts summed, the boxes joined, a property true when every part has it.
MeshReport merged_report(const std::vector<TexturedMesh>& parts) {
  MeshReport r;
  const MeshReport& first = parts.front().report;
  r.unit = first.unit;
  r.up = first.up;
  r.rotate_deg = first.rotate_deg;
  r.scale_to_mm = first.scale_to_mm;
  r.closed = r.manifold = r.outward = true;
  double volume = 0;
  bool volumes = true, all_checked = true, any_intersecting = false;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  r.bbox_mm = {Vec3{kInf, kInf, kInf}, Vec3{-kInf, -kInf, -kInf}};
  for (const TexturedMesh& part : parts) {
    const MeshReport& p = part.report;
    if (r.format.empty()) r.format = p.format;
    else if (r.format.find(p.format) == std::string::npos) r.format += "+" + p.format;
    r.file_vertices += p.file_vertices;
    r.file_faces += p.file_faces;
    r.file_triangles += p.file_triangles;
    r.triangles_removed += p.triangles_removed;
    r.triangles_added += p.triangles_added;
    r.parts += p.parts;
    r.objects += p.objects;
    r.closed_objects += p.closed_objects;
    r.border_edges += p.border_edges;
    r.borders += p.borders;
    r.non_manifold_edges += p.non_manifold_edges;
    r.non_manifold_vertices += p.non_manifold_vertices;
    r.degenerate_faces += p.degenerate_faces;
    r.self_intersecting_pairs += p.self_intersecting_pairs;
    if (!p.self_intersecting) all_checked = false;
    else any_intersecting = any_intersecting || *p.self_intersecting;
    r.closed = r.closed && p.closed;
    r.manifold = r.manifold && p.manifold;
    r.outward = r.outward && p.outward;
    if (p.volume_mm3) volume += *p.volume_mm3;
    else volumes = false;
    for (int k = 0; k < 3; ++k) {
      r.bbox_mm[0][k] = std::min(r.bbox_mm[0][k], p.bbox_mm[0][k]);
      r.bbox_mm[1][k] = std::max(r.bbox_mm[1][k], p.bbox_mm[1][k]);
    }
  }
  if (any_intersecting) r.self_intersecting = true;
  else if (all_checked) r.self_intersecting = false;
  if (volumes) r.volume_mm3 = volume;
  return r;
}

}  // namespace

TexturedMesh merge_meshes(std::vector<TexturedMesh> parts) {
  if (parts.empty()) throw std::invalid_argument("merge_meshes: no parts");
  if (parts.size() == 1) return std::move(parts.front());
  TexturedMesh out;
  out.report = merged_report(parts);
  const bool colours = std::any_of(parts.begin(), parts.end(), [](const TexturedMesh& p) { return !p.vertex_colors.empty(); });
  std::int32_t part_base = 0;
  for (TexturedMesh& part : parts) {
    out.source_path += (out.source_path.empty() ? "" : " + ") + part.source_path;
    const auto vertex_base = static_cast<std::uint32_t>(out.positions.size());
    const std::size_t triangle_base = out.triangles.size(), n = part.triangles.size();
    const auto material_base = static_cast<std::int32_t>(out.materials.size());
    const auto texture_base = static_cast<int>(out.textures.size());
    if (out.positions.size() + part.positions.size() > std::numeric_limits<std::uint32_t>::max() ||
        3 * (triangle_base + n) > std::numeric_limits<std::uint32_t>::max()) {
      throw std::length_error("merge_meshes: more vertices or corners than 32-bit indices hold");
    }
    out.positions.insert(out.positions.end(), part.positions.begin(), part.positions.end());
    for (const auto& t : part.triangles) out.triangles.push_back({t[0] + vertex_base, t[1] + vertex_base, t[2] + vertex_base});
    part.corner_uv.resize(n);
    part.has_uv.resize(n, 0);
    part.triangle_material.resize(n, -1);
    part.triangle_part.resize(n, 0);
    out.corner_uv.insert(out.corner_uv.end(), part.corner_uv.begin(), part.corner_uv.end());
    out.has_uv.insert(out.has_uv.end(), part.has_uv.begin(), part.has_uv.end());
    std::int32_t parts_here = static_cast<std::int32_t>(part.report.parts);
    for (std::size_t t = 0; t < n; ++t) {
      const std::int32_t m = part.triangle_material[t];
      out.triangle_material.push_back(m >= 0 ? m + material_base : -1);
      out.triangle_part.push_back(part.triangle_part[t] + part_base);
      parts_here = std::max(parts_here, part.triangle_part[t] + 1);
    }
    part_base += parts_here;
    const auto corner_base = static_cast<std::uint32_t>(3 * triangle_base);
    for (const std::uint32_t c : part.opposite_corner) out.opposite_corner.push_back(c == kBorder ? kBorder : c + corner_base);
    if (colours) {
      if (part.vertex_colors.empty()) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        out.vertex_colors.insert(out.vertex_colors.end(), part.positions.size(), Rgba{nan, nan, nan, nan});
      } else {
        out.vertex_colors.insert(out.vertex_colors.end(), part.vertex_colors.begin(), part.vertex_colors.end());
      }
    }
    for (Material m : part.materials) {
      if (m.texture >= 0) m.texture += texture_base;
      out.materials.push_back(std::move(m));
    }
    for (TextureRef& t : part.textures) out.textures.push_back(std::move(t));
  }
  return out;
}

}  // namespace hatch3d::mesh
