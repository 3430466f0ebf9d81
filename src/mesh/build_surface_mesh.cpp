// SPDX-License-Identifier: GPL-3.0-or-later
#include <stdexcept>

#include "mesh/surface_mesh.h"

namespace hatch3d::mesh {

SurfaceMesh build_surface_mesh(const TexturedMesh& mesh) {
  SurfaceMesh sm;
  sm.reserve(static_cast<SurfaceMesh::size_type>(mesh.positions.size()),
             static_cast<SurfaceMesh::size_type>(3 * mesh.triangles.size() / 2),
             static_cast<SurfaceMesh::size_type>(mesh.triangles.size()));
  for (const Vec3& p : mesh.positions) sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2]));
  auto uv = sm.add_property_map<SurfaceMesh::Halfedge_index, Vec2>("h:uv", Vec2{0, 0}).first;
  auto material = sm.add_property_map<SurfaceMesh::Face_index, std::int32_t>("f:material", -1).first;
  auto has_uv = sm.add_property_map<SurfaceMesh::Face_index, std::uint8_t>("f:has_uv", 0).first;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& v = mesh.triangles[t];
    const SurfaceMesh::Face_index f = sm.add_face(SurfaceMesh::Vertex_index(v[0]), SurfaceMesh::Vertex_index(v[1]),
                                                  SurfaceMesh::Vertex_index(v[2]));
    if (f == SurfaceMesh::null_face()) {
      throw std::logic_error("build_surface_mesh: triangle " + std::to_string(t) + " is not manifold");
    }
    material[f] = mesh.triangle_material[t];
    has_uv[f] = mesh.has_uv[t];
    // Corner c of the triangle is the target of the halfedge that ends at triangles[t][c].
    for (SurfaceMesh::Halfedge_index h : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
      const std::uint32_t target = sm.target(h);
      const int c = target == v[0] ? 0 : (target == v[1] ? 1 : 2);
      uv[h] = mesh.corner_uv[t][c];
    }
  }
  if (!mesh.vertex_colors.empty()) {
    auto color = sm.add_property_map<SurfaceMesh::Vertex_index, Rgba>("v:color", Rgba{1, 1, 1, 1}).first;
    for (std::size_t i = 0; i < mesh.vertex_colors.size(); ++i) color[SurfaceMesh::Vertex_index(i)] = mesh.vertex_colors[i];
  }
  return sm;
}

}  // namespace hatch3d::mesh
