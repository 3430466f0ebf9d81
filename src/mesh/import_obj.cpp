// SPDX-License-Identifier: GPL-3.0-or-later
// OBJ + MTL through tinyobjloader's double build. Polygons are read untriangulated so that
// every corner keeps the file's own vertex and texcoord index; we triangulate them ourselves.
#include <tiny_obj_loader.h>

#include <algorithm>
#include <charconv>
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

// One pass over the file's lines, for what tinyobjloader does not say:
// - it reads "nan" and "inf" as 0 without a word: any letter but an exponent's e in a `v`
//   line is refused, so such vertices are not silently misplaced;
// - texture paths are relative to their MTL file: the `mtllib` names;
// - it counts a face's corners in a byte: the true corner count of every `f` line.
struct ObjScan {
  std::vector<Vec3> positions;  // every `v` line, parsed with correct rounding
  bool positions_ok = true;     // false if some `v` line did not hold three numbers
  std::vector<std::string> mtllibs;
  std::vector<std::uint32_t> face_corners;  // per `f` line with at least 3 corners, in file order
};

void scan_line(const std::string& path, const char* begin, const char* end, std::size_t line, std::size_t& vertex,
               ObjScan& scan) {
  while (begin < end && (*begin == ' ' || *begin == '\t')) ++begin;  // tinyobjloader skips them too
  if (end - begin < 2) return;
  const char tag = begin[0];
  const bool blank_after = begin[1] == ' ' || begin[1] == '\t';
  if (tag == 'v' && blank_after) {
    ++vertex;
    const char* stop = begin + 2;
    while (stop < end && *stop != '#') ++stop;
    for (const char* c = begin + 2; c < stop; ++c) {
      if (std::isalpha(static_cast<unsigned char>(*c)) && *c != 'e' && *c != 'E') {
        throw InputError(path, "vertex " + std::to_string(vertex) + " (line " + std::to_string(line) +
                                   ") has a coordinate that is not a finite number (NaN or infinite)");
      }
    }
    // tinyobjloader's own number parser is not correctly rounded ("0.75" can come out one ulp
    // off), which would move vertices off the planes a user put them on: parse exactly here.
    Vec3 p{};
    const char* c = begin + 2;
    for (int k = 0; k < 3; ++k) {
      while (c < stop && (*c == ' ' || *c == '\t')) ++c;
      if (c < stop && *c == '+') ++c;
      const auto result = std::from_chars(c, stop, p[k]);
      if (result.ec != std::errc()) {
        scan.positions_ok = false;
        break;
      }
      c = result.ptr;
    }
    scan.positions.push_back(p);
  } else if (tag == 'f' && blank_after) {
    std::uint32_t corners = 0;
    bool in_token = false;
    for (const char* c = begin + 2; c < end && *c != '#'; ++c) {
      const bool blank = *c == ' ' || *c == '\t';
      if (!blank && !in_token) ++corners;
      in_token = !blank;
    }
    if (corners >= 3) scan.face_corners.push_back(corners);
  } else if (tag == 'm' && std::string(begin, std::min<std::size_t>(end - begin, 7)) == "mtllib ") {
    std::istringstream names(std::string(begin + 7, end));
    for (std::string name; names >> name;) scan.mtllibs.push_back(name);
  }
}

ObjScan scan_obj(const std::string& path) {
  ObjScan scan;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return scan;
  std::vector<char> buffer(1 << 20);
  std::string carry;  // a line split across two reads
  std::size_t line = 1, vertex = 0;
  try {
    for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0;) {
      const char* p = buffer.data();
      const char* end = p + n;
      while (p < end) {
        const char* eol = p;
        while (eol < end && *eol != '\n' && *eol != '\r') ++eol;  // CR-only files exist too
        if (eol == end) {
          carry.append(p, end);
          break;
        }
        if (!carry.empty()) {
          carry.append(p, eol);
          scan_line(path, carry.data(), carry.data() + carry.size(), line, vertex, scan);
          carry.clear();
        } else {
          scan_line(path, p, eol, line, vertex, scan);
        }
        if (*eol == '\n' || eol + 1 >= end || eol[1] != '\n') ++line;
        p = eol + 1;
      }
    }
    if (!carry.empty()) scan_line(path, carry.data(), carry.data() + carry.size(), line, vertex, scan);
  } catch (...) {
    std::fclose(f);
    throw;
  }
  std::fclose(f);
  return scan;
}

// tinyobjloader stores corner counts in an unsigned char: a face with more than 255 corners
// leaves counts that no longer add up to the corners it read.
bool corner_counts_add_up(const tinyobj::ObjReader& reader) {
  for (const auto& shape : reader.GetShapes()) {
    std::size_t sum = 0;
    for (unsigned char n : shape.mesh.num_face_vertices) sum += n;
    if (sum != shape.mesh.indices.size()) return false;
  }
  return true;
}

}  // namespace

FileConventions import_obj(const std::string& path, TexturedMesh& out) {
  namespace fs = std::filesystem;
  const std::string base_dir = fs::path(path).parent_path().string();

  // Texture names are relative to the MTL file; the OBJ's folder is tried last.
  std::vector<std::string> texture_dirs;
  const ObjScan scan = scan_obj(path);
  for (const std::string& mtl : scan.mtllibs) {
    std::string cleaned = mtl;
    std::replace(cleaned.begin(), cleaned.end(), '\\', '/');
    const std::string dir = (fs::path(base_dir) / fs::path(cleaned).parent_path()).lexically_normal().string();
    if (std::find(texture_dirs.begin(), texture_dirs.end(), dir) == texture_dirs.end()) texture_dirs.push_back(dir);
  }
  if (std::find(texture_dirs.begin(), texture_dirs.end(), base_dir) == texture_dirs.end()) texture_dirs.push_back(base_dir);
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;
  config.vertex_color = false;  // fill colours only when every `v` line has them
  config.mtl_search_path = base_dir.empty() ? std::string(".") : base_dir;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    throw InputError(path, "cannot parse OBJ: " + first_line(reader.Error().empty() ? "unknown error" : reader.Error()));
  }
  // Faces of more than 255 corners: the scan's counts replace tinyobjloader's byte-sized ones.
  const bool use_scan_counts = !corner_counts_add_up(reader);
  if (use_scan_counts) {
    std::size_t faces = 0;
    for (const auto& shape : reader.GetShapes()) faces += shape.mesh.num_face_vertices.size();
    if (faces != scan.face_corners.size()) {
      throw InputError(path, "faces with more than 255 corners that could not be matched to their lines");
    }
  }
  std::size_t scan_face = 0;
  std::istringstream warnings(reader.Warning());
  for (std::string line; std::getline(warnings, line);) {
    if (!line.empty() && line != ".") out.report.warnings.push_back("OBJ: " + line);
  }

  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  const std::size_t vertex_count = attrib.vertices.size() / 3;
  const bool exact = scan.positions_ok && scan.positions.size() == vertex_count;
  const std::size_t texcoord_count = attrib.texcoords.size() / 2;
  out.report.format = "obj";
  out.report.file_vertices = vertex_count;
  out.positions.resize(vertex_count);
  if (exact) {
    out.positions = scan.positions;
  } else {
    for (std::size_t i = 0; i < vertex_count; ++i) {
      out.positions[i] = {attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]};
    }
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
      for (const std::string& dir : texture_dirs) {
        if (texture.path.empty()) texture.path = resolve_texture_path(dir, m.diffuse_texname);
      }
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

  std::size_t lines_and_points = 0, huge_polygons = 0;
  std::vector<Vec3> corners;
  std::vector<std::array<std::uint32_t, 3>> local;
  const auto& shapes = reader.GetShapes();
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const tinyobj::mesh_t& m = shapes[s].mesh;
    lines_and_points += shapes[s].lines.num_line_vertices.size() + shapes[s].points.indices.size();
    if (!m.num_face_vertices.empty()) ++out.report.parts;
    std::size_t offset = 0;
    for (std::size_t f = 0; f < m.num_face_vertices.size(); ++f) {
      const std::size_t n = use_scan_counts ? scan.face_corners[scan_face++] : m.num_face_vertices[f];
      if (offset + n > m.indices.size()) throw InputError(path, "face corners run past the end of their group");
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
      if (n > kMaxEarClippingCorners) ++huge_polygons;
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
  if (huge_polygons > 0) {
    out.report.warnings.push_back(std::to_string(huge_polygons) + " faces with more than " +
                                  std::to_string(kMaxEarClippingCorners) + " corners were triangulated as fans");
  }
  if (out.triangles.empty()) {
    throw InputError(path, lines_and_points > 0 ? "no faces (the file has only lines or points)" : "no faces");
  }
  return FileConventions{Unit::mm, UpAxis::z};
}

}  // namespace hatch3d::mesh::detail
