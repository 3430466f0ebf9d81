// SPDX-License-Identifier: GPL-3.0-or-later
// Builds the Surface_mesh connectivity directly with Surface_mesh's low-level API: halfedges
// paired by sorting directed edges, border cycles linked through each vertex's one outgoing
// border halfedge. Surface_mesh::add_face walks around each vertex, which is quadratic at a
// vertex of high valence (the centre of a fan of 50000 triangles took 6 s); this is not.
#include <algorithm>
#include <stdexcept>

#include "mesh/surface_mesh.h"

namespace hatch3d::mesh {
namespace {

using Halfedge = SurfaceMesh::Halfedge_index;
using Vertex = SurfaceMesh::Vertex_index;

struct DirectedEdge {
  std::uint64_t key;     // from << 32 | to
  std::uint32_t corner;  // 3 * triangle + index of `from`
  bool operator<(const DirectedEdge& o) const { return key < o.key; }
};

}  // namespace

SurfaceMesh build_surface_mesh(const TexturedMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  std::vector<DirectedEdge> edges(3 * n);
  for (std::size_t t = 0; t < n; ++t) {
    for (int c = 0; c < 3; ++c) {
      const std::uint64_t from = mesh.triangles[t][c], to = mesh.triangles[t][(c + 1) % 3];
      edges[3 * t + c] = {from << 32 | to, static_cast<std::uint32_t>(3 * t + c)};
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 1; i < edges.size(); ++i) {
    if (edges[i].key == edges[i - 1].key) {
      throw std::logic_error("build_surface_mesh: an edge is used twice in the same direction");
    }
  }

  SurfaceMesh sm;
  sm.reserve(static_cast<SurfaceMesh::size_type>(mesh.positions.size()), static_cast<SurfaceMesh::size_type>(3 * n / 2 + 1),
             static_cast<SurfaceMesh::size_type>(n));
  for (const Vec3& p : mesh.positions) sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2]));

  // One edge (two halfedges) per undirected edge; the halfedge of corner k runs from corner k
  // to corner k + 1 of its triangle.
  std::vector<Halfedge> of_corner(3 * n);
  std::vector<Halfedge> border_out(mesh.positions.size(), SurfaceMesh::null_halfedge());
  for (const DirectedEdge& e : edges) {
    const auto from = static_cast<std::uint32_t>(e.key >> 32), to = static_cast<std::uint32_t>(e.key);
    const std::uint64_t reverse = std::uint64_t(to) << 32 | from;
    const auto it = std::lower_bound(edges.begin(), edges.end(), DirectedEdge{reverse, 0});
    const bool paired = it != edges.end() && it->key == reverse;
    if (paired && from > to) continue;  // made with its twin
    const Halfedge h = sm.add_edge(Vertex(from), Vertex(to));  // h ends at `to`, its opposite at `from`
    // add_edge(v0, v1) makes h with target v1: h runs from -> to.
    of_corner[e.corner] = h;
    if (paired) {
      of_corner[it->corner] = sm.opposite(h);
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
