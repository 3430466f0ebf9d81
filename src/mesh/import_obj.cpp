// SPDX-License-Identifier: GPL-3.0-or-later
// OBJ + MTL through tinyobjloader's double build. Polygons are read untriangulated so that
// every corner keeps the file's own vertex and texcoord index; we triangulate them ourselves.
#include <tiny_obj_loader.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "mesh/import.h"

namespace hatch3d::mesh::detail {
namespace {

std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == '.' || line.back() == ' ')) line.pop_back();
  return line;
}

// tinyobjloader reads "nan" and "inf" as 0 without a word. One pass over the `v` lines finds
// them (any letter but an exponent's e in a coordinate), so they are refused, not misplaced.
void require_numeric_vertex_lines(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return;
  std::vector<char> buffer(1 << 16);
  std::size_t line = 1, vertex = 0;
  bool at_line_start = true, in_vertex_line = false, after_tag = false;
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0;) {
    for (std::size_t i = 0; i < n; ++i) {
      const char c = buffer[i];
      if (c == '\n') {
        ++line;
        at_line_start = true;
        in_vertex_line = after_tag = false;
        continue;
      }
      if (at_line_start) {
        at_line_start = false;
        in_vertex_line = c == 'v';
        after_tag = false;
        continue;
      }
      if (in_vertex_line && !after_tag) {
        if (c == ' ' || c == '\t') {
          after_tag = true;
          ++vertex;
        } else {
          in_vertex_line = false;  // vt, vn, vp
        }
        continue;
      }
      if (in_vertex_line && c == '#') in_vertex_line = false;
      if (in_vertex_line && std::isalpha(static_cast<unsigned char>(c)) && c != 'e' && c != 'E') {
        std::fclose(f);
        throw InputError(path, "vertex " + std::to_string(vertex) + " (line " + std::to_string(line) +
                                   ") has a coordinate that is not a finite number (NaN or infinite)");
      }
    }
  }
  std::fclose(f);
}

}  // namespace

FileConventions import_obj(const std::string& path, TexturedMesh& out) {
  namespace fs = std::filesystem;
  const std::string base_dir = fs::path(path).parent_path().string();

  require_numeric_vertex_lines(path);
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;
  config.vertex_color = false;  // fill colours only when every `v` line has them
  config.mtl_search_path = base_dir.empty() ? std::string(".") : base_dir;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    throw InputError(path, "cannot parse OBJ: " + first_line(reader.Error().empty() ? "unknown error" : reader.Error()));
  }
  std::istringstream warnings(reader.Warning());
  for (std::string line; std::getline(warnings, line);) {
    if (!line.empty() && line != ".") out.report.warnings.push_back("OBJ: " + line);
  }

  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  const std::size_t vertex_count = attrib.vertices.size() / 3;
  const std::size_t texcoord_count = attrib.texcoords.size() / 2;
  out.report.format = "obj";
  out.report.file_vertices = vertex_count;
  out.positions.resize(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i) {
    out.positions[i] = {attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]};
  }
  if (attrib.colors.size() == attrib.vertices.size() && vertex_count > 0) {
    out.vertex_colors.resize(vertex_count);
    for (std::size_t i = 0; i < vertex_count; ++i) {
      out.vertex_colors[i] = {attrib.colors[3 * i], attrib.colors[3 * i + 1], attrib.colors[3 * i + 2], 1.0};
    }
  }

  for (const tinyobj::material_t& m : reader.GetMaterials()) {
    Material material;
    material.name = m.name;
    material.base_color = {m.diffuse[0], m.diffuse[1], m.diffuse[2], m.dissolve};
    if (!m.diffuse_texname.empty()) {
      TextureRef texture;
      texture.name = m.diffuse_texname;
      texture.path = resolve_texture_path(base_dir, m.diffuse_texname);
      texture.exists = !texture.path.empty();
      if (!texture.exists) texture.path = (fs::path(base_dir) / m.diffuse_texname).string();
      // Materials often share an image: keep one TextureRef per resolved path.
      int found = -1;
      for (std::size_t t = 0; t < out.textures.size(); ++t) {
        if (out.textures[t].path == texture.path) found = static_cast<int>(t);
      }
      if (found < 0) {
        found = static_cast<int>(out.textures.size());
        out.textures.push_back(std::move(texture));
      }
      material.texture = found;
    }
    out.materials.push_back(std::move(material));
  }

  std::size_t lines_and_points = 0;
  std::vector<Vec3> corners;
  std::vector<std::array<std::uint32_t, 3>> local;
  const auto& shapes = reader.GetShapes();
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const tinyobj::mesh_t& m = shapes[s].mesh;
    lines_and_points += shapes[s].lines.num_line_vertices.size() + shapes[s].points.indices.size();
    if (!m.num_face_vertices.empty()) ++out.report.parts;
    std::size_t offset = 0;
    for (std::size_t f = 0; f < m.num_face_vertices.size(); ++f) {
      const std::size_t n = m.num_face_vertices[f];
      ++out.report.file_faces;
      bool face_has_uv = true;
      corners.clear();
      for (std::size_t k = 0; k < n; ++k) {
        const tinyobj::index_t& idx = m.indices[offset + k];
        if (idx.vertex_index < 0 || static_cast<std::size_t>(idx.vertex_index) >= vertex_count) {
          throw InputError(path, "face " + std::to_string(out.report.file_faces) + " refers to vertex " +
                                     std::to_string(idx.vertex_index + 1) + " but the file has " +
                                     std::to_string(vertex_count) + " vertices");
        }
        if (idx.texcoord_index >= 0 && static_cast<std::size_t>(idx.texcoord_index) >= texcoord_count) {
          throw InputError(path, "face " + std::to_string(out.report.file_faces) + " refers to texture coordinate " +
                                     std::to_string(idx.texcoord_index + 1) + " but the file has " +
                                     std::to_string(texcoord_count));
        }
        if (idx.texcoord_index < 0) face_has_uv = false;
        corners.push_back(out.positions[static_cast<std::size_t>(idx.vertex_index)]);
      }
      const int material_id = f < m.material_ids.size() ? m.material_ids[f] : -1;
      const std::int32_t material =
          (material_id >= 0 && static_cast<std::size_t>(material_id) < out.materials.size()) ? material_id : -1;
      local.clear();
      if (n >= 3) triangulate_polygon(corners, local);
      out.report.file_triangles += local.size();
      for (const auto& tri : local) {
        std::array<std::uint32_t, 3> triangle{};
        std::array<Vec2, 3> uv{};
        for (int c = 0; c < 3; ++c) {
          const tinyobj::index_t& idx = m.indices[offset + tri[c]];
          triangle[c] = static_cast<std::uint32_t>(idx.vertex_index);
          if (face_has_uv) {
            const auto t = static_cast<std::size_t>(idx.texcoord_index);
            uv[c] = {attrib.texcoords[2 * t], attrib.texcoords[2 * t + 1]};
          }
        }
        out.triangles.push_back(triangle);
        out.corner_uv.push_back(uv);
        out.has_uv.push_back(face_has_uv ? 1 : 0);
        out.triangle_material.push_back(material);
        out.triangle_part.push_back(static_cast<std::int32_t>(s));
      }
      offset += n;
    }
  }
  if (out.triangles.empty()) {
    throw InputError(path, lines_and_points > 0 ? "no faces (the file has only lines or points)" : "no faces");
  }
  return FileConventions{Unit::mm, UpAxis::z};
}

}  // namespace hatch3d::mesh::detail
