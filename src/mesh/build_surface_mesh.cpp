// SPDX-License-Identifier: GPL-3.0-or-later
// Builds the Surface_mesh connectivity directly with Surface_mesh's low-level API: halfedges
// paired by sorting directed edges, border cycles linked through each vertex's one outgoing
// border halfedge. Surface_mesh::add_face walks around each vertex, which is quadratic at a
// vertex of high valence (the centre of a fan of 50000 triangles took 6 s); this is not.
#include <algorithm>
#include <stdexcept>

#include "internal/edge_pairs.h"
#include "internal/surface_mesh.h"

namespace hatch3d::mesh {
namespace {

using Halfedge = SurfaceMesh::Halfedge_index;
using Vertex = SurfaceMesh::Vertex_index;

}  // namespace

SurfaceMesh build_surface_mesh(const TexturedMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  const std::vector<detail::EdgeUse> uses = detail::sorted_edge_uses(mesh.triangles);

  SurfaceMesh sm;
  sm.reserve(static_cast<SurfaceMesh::size_type>(mesh.positions.size()), static_cast<SurfaceMesh::size_type>(3 * n / 2 + 1),
             static_cast<SurfaceMesh::size_type>(n));
  for (const Vec3& p : mesh.positions) sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2]));

  // One edge (two halfedges) per undirected edge; the halfedge of corner k runs from corner k
  // to corner k + 1 of its triangle.
  std::vector<Halfedge> of_corner(3 * n);
  std::vector<Halfedge> border_out(mesh.positions.size(), SurfaceMesh::null_halfedge());
  for (std::size_t i = 0; i < uses.size();) {
    const detail::EdgeUse& e = uses[i];
    const bool paired = i + 1 < uses.size() && uses[i + 1].same_edge(e);
    if (paired && (uses[i + 1].reversed() == e.reversed() || (i + 2 < uses.size() && uses[i + 2].same_edge(e)))) {
      throw std::logic_error("build_surface_mesh: an edge is used twice in the same direction or by three faces");
    }
    const std::uint32_t from = e.from(), to = e.to();
    const Halfedge h = sm.add_edge(Vertex(from), Vertex(to));  // add_edge(v0, v1): h runs v0 -> v1
    of_corner[e.corner] = h;
    i += paired ? 2 : 1;
    if (paired) {
      of_corner[uses[i - 1].corner] = sm.opposite(h);
    } else {
      const Halfedge border = sm.opposite(h);  // runs to -> from, no face
      sm.set_face(border, SurfaceMesh::null_face());
      if (border_out[to] != SurfaceMesh::null_halfedge()) {
        throw std::logic_error("build_surface_mesh: a vertex has two border fans");
      }
      border_out[to] = border;
    }
  }
  auto uv = sm.add_property_map<SurfaceMesh::Halfedge_index, Vec2>("h:uv", Vec2{0, 0}).first;
  auto material = sm.add_property_map<SurfaceMesh::Face_index, std::int32_t>("f:material", -1).first;
  auto has_uv = sm.add_property_map<SurfaceMesh::Face_index, std::uint8_t>("f:has_uv", 0).first;
  for (std::size_t t = 0; t < n; ++t) {
    const SurfaceMesh::Face_index f = sm.add_face();
    sm.set_halfedge(f, of_corner[3 * t]);
    for (int c = 0; c < 3; ++c) {
      const Halfedge h = of_corner[3 * t + c];
      sm.set_face(h, f);
      sm.set_next(h, of_corner[3 * t + (c + 1) % 3]);
      const Vertex target = sm.target(h);
      sm.set_halfedge(target, h);
      uv[h] = mesh.corner_uv[t][(c + 1) % 3];  // h ends at corner c + 1
    }
    material[f] = mesh.triangle_material[t];
    has_uv[f] = mesh.has_uv[t];
  }
  // Border cycles: a border halfedge u -> v continues with the one leaving v. CGAL expects a
  // border vertex's halfedge to be the border halfedge that ends at it.
  for (Vertex v : sm.vertices()) {
    const Halfedge out = border_out[v];
    if (out == SurfaceMesh::null_halfedge()) continue;
    const Vertex target = sm.target(out);
    if (border_out[target] == SurfaceMesh::null_halfedge()) {
      throw std::logic_error("build_surface_mesh: a border does not close");
    }
    sm.set_next(out, border_out[target]);
    sm.set_halfedge(target, out);
  }
  if (!mesh.vertex_colors.empty()) {
    auto color = sm.add_property_map<SurfaceMesh::Vertex_index, Rgba>("v:color", Rgba{1, 1, 1, 1}).first;
    for (std::size_t i = 0; i < mesh.vertex_colors.size(); ++i) color[Vertex(i)] = mesh.vertex_colors[i];
  }
  return sm;
}

}  // namespace hatch3d::mesh
