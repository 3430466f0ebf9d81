// SPDX-License-Identifier: GPL-3.0-or-later
// OFF through CGAL's reader: coordinates in double, comments, COFF vertex colours and per-face
// colours (which become one material per distinct colour). assimp's OFF reader rejects
// comments and loops for minutes on absurd declared counts.
#include <CGAL/IO/Color.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/Simple_cartesian.h>

#include <fstream>
#include <map>

#include "core/error.h"
#include "mesh/import.h"

namespace hatch3d::mesh::detail {
namespace {

using Point = CGAL::Simple_cartesian<double>::Point_3;

// Declared counts far beyond what the file's bytes can hold mean a corrupt header: reject
// before anything is allocated (each vertex needs at least "0 0 0\n", each face "3 0 0 0\n").
void check_declared_counts(const std::string& path) {
  std::ifstream in(path);
  std::string token;
  std::size_t size = 0;
  in.seekg(0, std::ios::end);
  size = static_cast<std::size_t>(in.tellg());
  in.seekg(0);
  std::vector<double> numbers;
  while (numbers.size() < 2 && in >> token) {
    if (token[0] == '#') {
      std::getline(in, token);
      continue;
    }
    if (token.find("OFF") != std::string::npos) continue;
    try {
      numbers.push_back(std::stod(token));
    } catch (const std::exception&) {
      return;  // let the reader report it
    }
  }
  if (numbers.size() == 2 && (numbers[0] * 6 > double(size) || numbers[1] * 8 > double(size))) {
    throw InputError(path, "the header declares " + std::to_string(static_cast<unsigned long long>(numbers[0])) +
                               " vertices and " + std::to_string(static_cast<unsigned long long>(numbers[1])) +
                               " faces, more than a file of " + std::to_string(size) + " bytes can hold");
  }
}

}  // namespace

FileConventions import_off(const std::string& path, TexturedMesh& out) {
  check_declared_counts(path);
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  std::vector<CGAL::IO::Color> vertex_colors, face_colors;
  bool ok = false;
  try {
    ok = CGAL::IO::read_OFF(path, points, polygons,
                            CGAL::parameters::vertex_color_output_iterator(std::back_inserter(vertex_colors))
                                .face_color_output_iterator(std::back_inserter(face_colors)));
  } catch (const std::bad_alloc&) {
    throw InputError(path, "the file declares more data than fits in memory");
  } catch (const std::exception& e) {
    throw InputError(path, std::string("cannot read OFF: ") + e.what());
  }
  if (!ok) throw InputError(path, "cannot read OFF: malformed header, vertex or face line");
  out.report.format = "off";
  out.report.parts = 1;
  out.report.file_vertices = points.size();
  out.positions.reserve(points.size());
  for (const Point& p : points) out.positions.push_back({p.x(), p.y(), p.z()});
  if (vertex_colors.size() == points.size() && !points.empty()) {
    for (const auto& c : vertex_colors) out.vertex_colors.push_back({c.red() / 255.0, c.green() / 255.0, c.blue() / 255.0, 1.0});
  }
  std::map<std::array<unsigned char, 3>, std::int32_t> material_of_color;
  const bool face_colored = face_colors.size() == polygons.size() && !polygons.empty();
  std::vector<Vec3> corners;
  std::vector<std::array<std::uint32_t, 3>> local;
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    const auto& polygon = polygons[f];
    ++out.report.file_faces;
    corners.clear();
    for (std::size_t v : polygon) {
      if (v >= points.size()) {
        throw InputError(path, "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                                   " but the file has " + std::to_string(points.size()) + " vertices");
      }
      corners.push_back(out.positions[v]);
    }
    std::int32_t material = -1;
    if (face_colored) {
      const auto& c = face_colors[f];
      const std::array<unsigned char, 3> key{c.red(), c.green(), c.blue()};
      auto [it, inserted] = material_of_color.emplace(key, static_cast<std::int32_t>(out.materials.size()));
      if (inserted) {
        Material m;
        m.name = "face colour " + std::to_string(key[0]) + " " + std::to_string(key[1]) + " " + std::to_string(key[2]);
        m.base_color = {key[0] / 255.0, key[1] / 255.0, key[2] / 255.0, 1.0};
        out.materials.push_back(m);
      }
      material = it->second;
    }
    local.clear();
    triangulate_polygon(corners, local);
    out.report.file_triangles += local.size();
    for (const auto& tri : local) {
      out.triangles.push_back({static_cast<std::uint32_t>(polygon[tri[0]]), static_cast<std::uint32_t>(polygon[tri[1]]),
                               static_cast<std::uint32_t>(polygon[tri[2]])});
      out.corner_uv.push_back({});
      out.has_uv.push_back(0);
      out.triangle_material.push_back(material);
      out.triangle_part.push_back(0);
    }
  }
  if (out.triangles.empty()) throw InputError(path, "no faces");
  return FileConventions{Unit::mm, UpAxis::z};
}

}  // namespace hatch3d::mesh::detail
