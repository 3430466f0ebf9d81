// SPDX-License-Identifier: GPL-3.0-or-later
// The CGAL view: valid connectivity (closed, open, high valence), and halfedge UVs that are
// the file's corner UVs.
#include <gtest/gtest.h>

#include "mesh/mesh.h"
#include "mesh/internal/surface_mesh.h"
#include "obj_text.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

using mesh::SurfaceMesh;

// For every face corner: the halfedge ending at it carries that corner's UV.
void expect_uvs_match(const mesh::TexturedMesh& m, const SurfaceMesh& sm) {
  auto uv = sm.property_map<SurfaceMesh::Halfedge_index, mesh::Vec2>("h:uv").first;
  for (SurfaceMesh::Face_index f : sm.faces()) {
    const auto& tri = m.triangles[f];
    for (SurfaceMesh::Halfedge_index h : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
      const std::uint32_t v = sm.target(h);
      const int c = v == tri[0] ? 0 : (v == tri[1] ? 1 : 2);
      ASSERT_EQ(tri[c], v);
      EXPECT_EQ(uv[h], m.corner_uv[f][c]);
    }
  }
}

TEST(SurfaceMesh, SamplesBuildValidClosedMeshesWithCornerUvs) {
  for (const char* sample : {"samples/cube/cube.obj", "samples/sphere/sphere.obj", "samples/can/can.obj"}) {
    SCOPED_TRACE(sample);
    const auto m = mesh::load_mesh(test::project_data(sample));
    const SurfaceMesh sm = mesh::build_surface_mesh(m);
    EXPECT_TRUE(sm.is_valid(false));
    EXPECT_TRUE(CGAL::is_closed(sm));
    EXPECT_EQ(sm.number_of_faces(), m.triangle_count());
    EXPECT_EQ(sm.number_of_vertices(), m.vertex_count());
    expect_uvs_match(m, sm);
  }
}

TEST(SurfaceMesh, OpenMeshHasLinkedBorderCycles) {
  const std::string path = test::shared_data("textured/spider_obj/spider.obj");
  HATCH3D_REQUIRE_SHARED(path);
  const auto m = mesh::load_mesh(path);
  const SurfaceMesh sm = mesh::build_surface_mesh(m);
  EXPECT_TRUE(sm.is_valid(false));
  std::size_t border = 0;
  for (auto h : sm.halfedges()) border += sm.is_border(h) ? 1 : 0;
  EXPECT_EQ(border, m.report.border_edges);
  // Every border vertex points at a border halfedge, as CGAL's algorithms expect.
  for (auto v : sm.vertices()) {
    bool on_border = false;
    for (auto h : CGAL::halfedges_around_target(sm.halfedge(v), sm)) on_border |= sm.is_border(h);
    if (on_border) { EXPECT_TRUE(sm.is_border(sm.halfedge(v))); }
  }
  expect_uvs_match(m, sm);
}

TEST(SurfaceMesh, HighValenceVertexIsFast) {
  // A cone of 20000 triangles around one apex, with an open base.
  const int n = 20000;
  mesh::TexturedMesh m;
  for (int i = 0; i < n; ++i) m.positions.push_back({std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0});
  m.positions.push_back({0, 0, 1});
  for (int i = 0; i < n; ++i) {
    m.triangles.push_back({std::uint32_t(i), std::uint32_t((i + 1) % n), std::uint32_t(n)});
    m.corner_uv.push_back({});
    m.has_uv.push_back(0);
    m.triangle_material.push_back(-1);
  }
  const SurfaceMesh sm = mesh::build_surface_mesh(m);
  EXPECT_TRUE(sm.is_valid(false));
  std::size_t border = 0;
  for (auto h : sm.halfedges()) border += sm.is_border(h) ? 1 : 0;
  EXPECT_EQ(border, std::size_t(n));
  EXPECT_EQ(CGAL::degree(SurfaceMesh::Vertex_index(n), sm), std::size_t(n));
}

TEST(SurfaceMesh, RefusesEdgesUsedTwiceInOneDirection) {
  mesh::TexturedMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {0, 1, 3}};
  m.corner_uv.resize(2);
  m.has_uv.resize(2);
  m.triangle_material.resize(2);
  EXPECT_THROW(mesh::build_surface_mesh(m), std::logic_error);
}

}  // namespace
}  // namespace hatch3d
