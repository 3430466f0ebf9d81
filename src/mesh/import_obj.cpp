// SPDX-License-Identifier: GPL-3.0-or-later
// OBJ read by our own single pass (exact numbers, 64-bit indices checked, any corner count,
// compact storage), MTL through tinyobjloader's LoadMtl. Polygons keep every corner's own
// vertex and texcoord index; we triangulate them ourselves.
#include <tiny_obj_loader.h>

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include "core/error.h"
#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

// The file as read in one pass: vertices, texture coordinates, and faces as runs of corners
// (indices resolved to 0-based; forward references are legal OBJ, so ranges are checked after
// the pass). About 8 bytes per corner: tinyobjloader's per-face vectors took ~200 MB for a
// million triangles, more than the rest of the pipeline.
struct ObjFile {
  std::vector<Vec3> positions;
  std::vector<Rgba> colors;             // per vertex while every `v` line has r g b
  bool every_vertex_colored = true;
  std::vector<Vec2> texcoords;
  struct Face {
    std::uint32_t first = 0, count = 0;  // into corner_v / corner_vt
    std::int32_t material = -1, part = 0;
    std::size_t line = 0;
  };
  std::vector<Face> faces;
  std::vector<std::uint32_t> corner_v, corner_vt;  // kNone: the corner has no texture coordinate
  std::size_t lines_and_points = 0;
  std::size_t short_faces = 0;          // `f` lines with fewer than three corners, skipped
  std::size_t parts = 0;                // groups/objects that hold faces
  std::vector<std::string> mtllibs;     // as written, in order
  std::vector<tinyobj::material_t> materials;
  std::map<std::string, int> material_ids;
  std::vector<std::string> warnings;
};

constexpr std::uint32_t kNone = 0xFFFFFFFFu;

const char* skip_blanks(const char* c, const char* end) {
  while (c < end && (*c == ' ' || *c == '\t')) ++c;
  return c;
}

// A double as from_chars reads it (correctly rounded; tinyobjloader's parser can be one ulp
// off, which moves vertices off the planes a user put them on), with an optional '+'.
const char* parse_double(const char* c, const char* end, double& value) {
  c = skip_blanks(c, end);
  if (c < end && *c == '+') ++c;
  const auto result = std::from_chars(c, end, value);
  if (result.ec == std::errc::result_out_of_range) {
    // Overflow or underflow: strtod says which (inf or 0); the finiteness check names it.
    const std::string token(c, result.ptr);
    value = std::strtod(token.c_str(), nullptr);
    return result.ptr;
  }
  return result.ec == std::errc() ? result.ptr : nullptr;
}

class ObjParser {
 public:
  ObjParser(const std::string& path, ObjFile& file) : path_(path), base_dir_(std::filesystem::path(path).parent_path().string()), f_(file) {}

  void line(const char* begin, const char* end, std::size_t line_number) {
    line_ = line_number;
    begin = skip_blanks(begin, end);
    end = std::find(begin, end, '#');
    while (end > begin && (end[-1] == ' ' || end[-1] == '\t')) --end;
    const char* word_end = begin;
    while (word_end < end && *word_end != ' ' && *word_end != '\t') ++word_end;
    const std::string_view word(begin, static_cast<std::size_t>(word_end - begin));
    const char* rest = word_end;
    if (word == "v") vertex(rest, end);
    else if (word == "vt") texcoord(rest, end);
    else if (word == "f") face(rest, end);
    else if (word == "l" || word == "p") ++f_.lines_and_points;
    else if (word == "o" || word == "g") new_part();
    else if (word == "usemtl") use_material(std::string(skip_blanks(rest, end), end));
    else if (word == "mtllib") material_library(rest, end);
    // vn, vp, s, curves and anything else: not used for printing.
  }

  void finish() {
    if (part_has_faces_) ++f_.parts;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_, what + " (line " + std::to_string(line_) + ")");
  }

  void vertex(const char* c, const char* end) {
    const std::size_t number = f_.positions.size() + 1;
    for (const char* k = c; k < end; ++k) {
      if (std::isalpha(static_cast<unsigned char>(*k)) && *k != 'e' && *k != 'E') {
        fail("vertex " + std::to_string(number) + " has a coordinate that is not a finite number (NaN or infinite)");
      }
    }
    std::array<double, 7> v{};
    int n = 0;
    for (; n < 7; ++n) {
      if (skip_blanks(c, end) == end) break;
      c = parse_double(c, end, v[n]);
      if (!c) fail("vertex " + std::to_string(number) + " has a coordinate that is not a number");
    }
    if (skip_blanks(c, end) != end) fail("vertex " + std::to_string(number) + " has more than 7 numbers");
    if (n < 3) fail("vertex " + std::to_string(number) + " has fewer than three coordinates");
    f_.positions.push_back({v[0], v[1], v[2]});
    if (n == 6 && f_.every_vertex_colored) {
      f_.colors.push_back({v[3], v[4], v[5], 1.0});
    } else if (f_.every_vertex_colored) {
      f_.every_vertex_colored = false;
      f_.colors = {};
    }
  }

  void texcoord(const char* c, const char* end) {
    Vec2 uv{0, 0};
    for (int k = 0; k < 2 && skip_blanks(c, end) != end; ++k) {
      c = parse_double(c, end, uv[k]);
      if (!c) fail("texture coordinate " + std::to_string(f_.texcoords.size() + 1) + " is not a number");
    }
    f_.texcoords.push_back(uv);
  }

  // An OBJ index: 1-based, or negative counting back from the last one defined so far.
  std::uint32_t resolve(long long index, std::size_t defined, const char* what) const {
    const std::string face = "face " + std::to_string(f_.faces.size() + 1);
    if (index == 0) fail(face + " has " + what + " index 0 (OBJ counts from 1)");
    const long long resolved = index > 0 ? index - 1 : static_cast<long long>(defined) + index;
    if (resolved < 0) {
      fail(face + " refers to " + what + " " + std::to_string(index) + " but only " + std::to_string(defined) +
           " precede it");
    }
    if (resolved >= static_cast<long long>(kNone)) {
      fail(face + " refers to " + what + " " + std::to_string(index) + ", beyond the 4294967294 that can be indexed");
    }
    return static_cast<std::uint32_t>(resolved);
  }

  void face(const char* c, const char* end) {
    ObjFile::Face face;
    face.first = static_cast<std::uint32_t>(f_.corner_v.size());
    face.material = material_;
    face.part = static_cast<std::int32_t>(f_.parts);
    face.line = line_;
    bool all_uv = true;
    while ((c = skip_blanks(c, end)) < end) {
      // v, v/vt, v//vn or v/vt/vn
      long long v = 0, vt = 0;
      auto r = std::from_chars(c, end, v);
      if (r.ec != std::errc()) fail("face " + std::to_string(f_.faces.size() + 1) + " has a corner that is not an index");
      c = r.ptr;
      bool has_vt = false;
      if (c < end && *c == '/') {
        ++c;
        if (c == end || *c == ' ' || *c == '\t') fail("face " + std::to_string(f_.faces.size() + 1) + " has a corner cut short after '/'");
        if (*c != '/') {
          r = std::from_chars(c, end, vt);
          if (r.ec != std::errc()) fail("face " + std::to_string(f_.faces.size() + 1) + " has a texture index that is not a number");
          c = r.ptr;
          has_vt = true;
        }
        if (c < end && *c == '/') {
          ++c;
          long long vn = 0;  // normals are not used, but must be there
          r = std::from_chars(c, end, vn);
          if (r.ec != std::errc()) fail("face " + std::to_string(f_.faces.size() + 1) + " has a normal index that is not a number");
          c = r.ptr;
        }
      }
      if (c < end && *c != ' ' && *c != '\t') fail("face " + std::to_string(f_.faces.size() + 1) + " has a malformed corner");
      f_.corner_v.push_back(resolve(v, f_.positions.size(), "vertex"));
      f_.corner_vt.push_back(has_vt ? resolve(vt, f_.texcoords.size(), "texture coordinate") : kNone);
      all_uv = all_uv && has_vt;
    }
    face.count = static_cast<std::uint32_t>(f_.corner_v.size() - face.first);
    if (face.count < 3) {  // a point or a line written as a face: nothing to print
      f_.corner_v.resize(face.first);
      f_.corner_vt.resize(face.first);
      ++f_.short_faces;
      return;
    }
    if (!all_uv) std::fill(f_.corner_vt.begin() + face.first, f_.corner_vt.end(), kNone);
    f_.faces.push_back(face);
    part_has_faces_ = true;
  }

  void new_part() {
    if (part_has_faces_) ++f_.parts;
    part_has_faces_ = false;
  }

  void use_material(const std::string& name) {
    const auto it = f_.material_ids.find(name);
    material_ = it == f_.material_ids.end() ? -1 : it->second;
    if (material_ < 0 && !name.empty() && missing_materials_.insert(name).second) {
      f_.warnings.push_back("material '" + name + "' is not defined in any material library");
    }
  }

  // Like tinyobjloader: the names on one line are alternatives, the first that opens is read.
  void material_library(const char* c, const char* end) {
    std::istringstream names(std::string(c, end));
    std::vector<std::string> tried;
    for (std::string name; names >> name;) {
      f_.mtllibs.push_back(name);
      std::replace(name.begin(), name.end(), '\\', '/');
      const std::string mtl = (std::filesystem::path(base_dir_) / name).string();
      tried.push_back(name);
      std::ifstream in(mtl);
      if (!in) continue;
      std::string warning, error;
      tinyobj::LoadMtl(&f_.material_ids, &f_.materials, &in, &warning, &error);
      std::istringstream lines(warning + error);
      for (std::string l; std::getline(lines, l);) {
        if (!l.empty()) f_.warnings.push_back(name + ": " + l);
      }
      return;
    }
    if (!tried.empty()) f_.warnings.push_back("material library " + tried.front() + " not found");
  }

  std::string path_, base_dir_;
  ObjFile& f_;
  std::size_t line_ = 0;
  std::int32_t material_ = -1;
  bool part_has_faces_ = false;
  std::set<std::string> missing_materials_;
};

// Lines end at LF, CRLF or a lone CR (old Mac exports).
ObjFile read_obj(const std::string& path) {
  ObjFile file;
  ObjParser parser(path, file);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "cannot be opened for reading");
  std::vector<char> buffer(1 << 20);
  std::string carry;  // a line split across two reads
  std::size_t line = 1;
  try {
    for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0;) {
      const char* p = buffer.data();
      const char* end = p + n;
      while (p < end) {
        const char* eol = p;
        while (eol < end && *eol != '\n' && *eol != '\r') ++eol;
        if (eol == end) {
          carry.append(p, end);
          break;
        }
        if (!carry.empty()) {
          carry.append(p, eol);
          parser.line(carry.data(), carry.data() + carry.size(), line);
          carry.clear();
        } else {
          parser.line(p, eol, line);
        }
        if (*eol == '\n' || eol + 1 >= end || eol[1] != '\n') ++line;
        p = eol + 1;
      }
    }
    if (!carry.empty()) parser.line(carry.data(), carry.data() + carry.size(), line);
  } catch (...) {
    std::fclose(f);
    throw;
  }
  std::fclose(f);
  parser.finish();
  return file;
}

}  // namespace

FileConventions import_obj(const std::string& path, TexturedMesh& out) {
  namespace fs = std::filesystem;
  const std::string base_dir = fs::path(path).parent_path().string();
  ObjFile file = read_obj(path);
  for (const std::string& w : file.warnings) out.report.warnings.push_back("OBJ: " + w);
  if (file.short_faces > 0) {
    out.report.warnings.push_back("OBJ: skipped " + std::to_string(file.short_faces) + " faces with fewer than three corners");
  }

  // Texture names are relative to the MTL file; the OBJ's folder is tried last.
  std::vector<std::string> texture_dirs;
  for (const std::string& mtl : file.mtllibs) {
    std::string cleaned = mtl;
    std::replace(cleaned.begin(), cleaned.end(), '\\', '/');
    const std::string dir = (fs::path(base_dir) / fs::path(cleaned).parent_path()).lexically_normal().string();
    if (std::find(texture_dirs.begin(), texture_dirs.end(), dir) == texture_dirs.end()) texture_dirs.push_back(dir);
  }
  if (std::find(texture_dirs.begin(), texture_dirs.end(), base_dir) == texture_dirs.end()) texture_dirs.push_back(base_dir);

  const std::size_t vertex_count = file.positions.size();
  const std::size_t texcoord_count = file.texcoords.size();
  out.report.format = "obj";
  out.report.file_vertices = vertex_count;
  out.report.parts = file.parts;
  out.positions = std::move(file.positions);
  if (file.every_vertex_colored && vertex_count > 0) out.vertex_colors = std::move(file.colors);

  for (const tinyobj::material_t& m : file.materials) {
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

  // Reserved for the triangles of every face: growth by doubling would briefly hold twice the
  // per-corner arrays (48 bytes of UVs per triangle).
  std::size_t triangle_bound = 0;
  for (const ObjFile::Face& face : file.faces) triangle_bound += face.count >= 3 ? face.count - 2 : 0;
  out.triangles.reserve(triangle_bound);
  out.corner_uv.reserve(triangle_bound);
  out.has_uv.reserve(triangle_bound);
  out.triangle_material.reserve(triangle_bound);
  out.triangle_part.reserve(triangle_bound);
  std::size_t huge_polygons = 0;
  std::vector<Vec3> corners;
  std::vector<std::array<std::uint32_t, 3>> local;
  for (const ObjFile::Face& face : file.faces) {
    ++out.report.file_faces;
    const std::uint32_t* v = file.corner_v.data() + face.first;
    const std::uint32_t* vt = file.corner_vt.data() + face.first;
    corners.clear();
    for (std::uint32_t k = 0; k < face.count; ++k) {
      if (v[k] >= vertex_count) {
        throw InputError(path, "face " + std::to_string(out.report.file_faces) + " (line " + std::to_string(face.line) +
                                   ") refers to vertex " + std::to_string(std::uint64_t{v[k]} + 1) + " but the file has " +
                                   std::to_string(vertex_count) + " vertices");
      }
      if (vt[k] != kNone && vt[k] >= texcoord_count) {
        throw InputError(path, "face " + std::to_string(out.report.file_faces) + " (line " + std::to_string(face.line) +
                                   ") refers to texture coordinate " + std::to_string(std::uint64_t{vt[k]} + 1) +
                                   " but the file has " + std::to_string(texcoord_count));
      }
      corners.push_back(out.positions[v[k]]);
    }
    const bool face_has_uv = vt[0] != kNone;  // a face's corners all have one or none have
    const std::int32_t material =
        (face.material >= 0 && static_cast<std::size_t>(face.material) < out.materials.size()) ? face.material : -1;
    local.clear();
    if (face.count >= 3) triangulate_polygon(corners, local);
    if (face.count > kMaxEarClippingCorners) ++huge_polygons;
    out.report.file_triangles += local.size();
    for (const auto& tri : local) {
      std::array<std::uint32_t, 3> triangle{};
      std::array<Vec2, 3> uv{};
      for (int c = 0; c < 3; ++c) {
        triangle[c] = v[tri[c]];
        if (face_has_uv) uv[c] = file.texcoords[vt[tri[c]]];
      }
      out.triangles.push_back(triangle);
      out.corner_uv.push_back(uv);
      out.has_uv.push_back(face_has_uv ? 1 : 0);
      out.triangle_material.push_back(material);
      out.triangle_part.push_back(face.part);
    }
  }
  if (huge_polygons > 0) {
    out.report.warnings.push_back(std::to_string(huge_polygons) + " faces with more than " +
                                  std::to_string(kMaxEarClippingCorners) + " corners were triangulated as fans");
  }
  if (out.triangles.empty()) {
    throw InputError(path, file.lines_and_points + file.short_faces > 0 ? "no faces (the file has only lines or points)" : "no faces");
  }
  return FileConventions{Unit::mm, UpAxis::z};
}

}  // namespace hatch3d::mesh::detail
