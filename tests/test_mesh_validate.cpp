// SPDX-License-Identifier: GPL-3.0-or-later
// Validation and repair: orientation, nesting, degenerate and duplicate faces, borders,
// non-manifold edges, self-intersections, and the inputs that must be refused.
#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "core/error.h"
#include "mesh/mesh.h"
#include "obj_text.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

using mesh::load_mesh;
using test::cube_obj;
using test::shared_data;
using test::write_temp;

mesh::TexturedMesh load_text(const std::string& name, const std::string& text, mesh::LoadOptions o = {}) {
  return load_mesh(write_temp(name, text), o);
}

TEST(MeshValidate, InsideOutCubeIsTurnedOutward) {
  const auto m = load_text("inv.obj", cube_obj({0, 0, 0}, 1, 1, /*inverted=*/true));
  EXPECT_TRUE(m.report.outward);
  EXPECT_NEAR(*m.report.volume_mm3, 8.0, 1e-12);
  ASSERT_FALSE(m.report.repairs.empty());
  EXPECT_NE(m.report.repairs.back().find("inside-out"), std::string::npos);

  mesh::LoadOptions keep;
  keep.repair = false;
  const auto raw = load_text("inv2.obj", cube_obj({0, 0, 0}, 1, 1, true), keep);
  EXPECT_FALSE(raw.report.outward);
  EXPECT_NEAR(*raw.report.volume_mm3, -8.0, 1e-12);
}

TEST(MeshValidate, OneFlippedFaceIsMadeConsistent) {
  std::string obj = cube_obj({0, 0, 0}, 1, 1);
  obj.replace(obj.find("f 1 3 4 2"), 9, "f 2 4 3 1");
  const auto m = load_text("flip.obj", obj);
  EXPECT_TRUE(m.report.closed);
  EXPECT_NEAR(*m.report.volume_mm3, 8.0, 1e-12);
}

TEST(MeshValidate, HollowCubeKeepsItsCavity) {
  // Outer cube outward, inner cube also outward (wrong for a cavity): CGAL's nesting-aware
  // orientation turns the inner one inward, so the solid's volume is 64 - 8.
  const auto m = load_text("hollow.obj", cube_obj({0, 0, 2}, 2, 1) + cube_obj({0, 0, 2}, 1, 9));
  EXPECT_EQ(m.report.objects, 2u);
  EXPECT_EQ(m.report.self_intersecting, std::optional<bool>(false));
  EXPECT_NEAR(*m.report.volume_mm3, 56.0, 1e-12);
}

TEST(MeshValidate, HollowCubeKeepsItsCavityWithoutTheSelfIntersectionTest) {
  mesh::LoadOptions fast;
  fast.check_self_intersections = false;
  // Given correctly (inner shell inward) it must stay so; given wrongly it is corrected.
  const auto right = load_text("hollow_ok.obj", cube_obj({0, 0, 2}, 2, 1) + cube_obj({0, 0, 2}, 1, 9, true), fast);
  EXPECT_NEAR(*right.report.volume_mm3, 56.0, 1e-12);
  const auto wrong = load_text("hollow_bad.obj", cube_obj({0, 0, 2}, 2, 1) + cube_obj({0, 0, 2}, 1, 9), fast);
  EXPECT_NEAR(*wrong.report.volume_mm3, 56.0, 1e-12);
  // Beside an open object too (the open one has no inside to decide).
  std::string open_piece = cube_obj({10, 0, 2}, 1, 17);
  open_piece.erase(open_piece.find("f 17 19 20 18\n"), 15);
  fast.center = false;
  const auto mixed = load_text("hollow_mixed.obj", cube_obj({0, 0, 2}, 2, 1) + cube_obj({0, 0, 2}, 1, 9, true) + open_piece, fast);
  EXPECT_EQ(mixed.report.closed_objects, 2u);
  EXPECT_TRUE(mixed.report.outward);
  // Signed volume of the two closed shells only: recompute from the triangles.
  double volume = 0;
  for (const auto& t : mixed.triangles) {
    const auto &a = mixed.positions[t[0]], &b = mixed.positions[t[1]], &c = mixed.positions[t[2]];
    if (a[0] > 5 || b[0] > 5 || c[0] > 5) continue;
    volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
  }
  EXPECT_NEAR(volume, 56.0, 1e-9);
}

TEST(MeshValidate, FlipsCarryTheirUvs) {
  // An inside-out textured triangle pair forming a closed tetrahedron: after the flip every
  // corner still has the UV the file gave its vertex (u = x / 10, v = y / 10 here).
  const std::string obj =
      "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0 0\n"
      "f 1/1 2/2 3/3\nf 1/1 4/4 2/2\nf 2/2 4/4 3/3\nf 1/1 3/3 4/4\n";
  mesh::LoadOptions keep;
  keep.center = keep.place_on_plate = false;
  const auto m = load_text("tetra_inside_out.obj", obj, keep);
  ASSERT_FALSE(m.report.repairs.empty());
  EXPECT_NEAR(*m.report.volume_mm3, 1000.0 / 6, 1e-9);
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const auto& p = m.positions[m.triangles[t][c]];
      EXPECT_DOUBLE_EQ(m.corner_uv[t][c][0], p[0] / 10);
      EXPECT_DOUBLE_EQ(m.corner_uv[t][c][1], p[1] / 10);
    }
  }
}

TEST(MeshValidate, NeedleBesideAnInconsistentlyWoundNeighbour) {
  // The needle's neighbour across the long edge is wound the wrong way in the file: after the
  // soup is oriented the repair still closes the surface.
  std::string obj = test::cube_obj({0, 0, 0}, 1, 1) + "v 0 -1 -1\n";
  obj.replace(obj.find("f 1 2 6 5\n"), 10, "f 1 9 5\nf 9 6 5\nf 9 2 6\nf 2 9 1\n");
  obj.replace(obj.find("f 1 3 4 2\n"), 10, "f 2 4 3 1\n");  // the quad holding edge 2 -> 1, reversed
  const auto m = load_text("needle_flipped.obj", obj);
  EXPECT_EQ(m.report.degenerate_faces, 0u);
  EXPECT_TRUE(m.report.closed);
  EXPECT_NEAR(*m.report.volume_mm3, 8.0, 1e-12);
}

TEST(MeshValidate, HugePolygonIsTriangulatedQuickly) {
  // One face with 50000 corners (a regular polygon: the base of a cone), more than OBJ readers
  // expect (tinyobjloader counts corners in a byte).
  const int n = 50000;
  std::string obj;
  for (int i = 0; i < n; ++i) {
    char line[96];
    std::snprintf(line, sizeof line, "v %.17g %.17g 0\n", std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
    obj += line;
  }
  obj += "v 0 0 1\nf";
  for (int i = n; i >= 1; --i) obj += " " + std::to_string(i);
  obj += "\n";
  for (int i = 1; i <= n; ++i) obj += "f " + std::to_string(i) + " " + std::to_string(i % n + 1) + " " + std::to_string(n + 1) + "\n";
  mesh::LoadOptions fast;
  fast.check_self_intersections = false;
  const auto m = load_text("ngon.obj", obj, fast);
  EXPECT_EQ(m.report.file_triangles, std::size_t(n - 2 + n));
  EXPECT_EQ(m.report.file_faces, std::size_t(1 + n));
  EXPECT_FALSE(m.report.warnings.empty());
  EXPECT_TRUE(m.report.closed);
  EXPECT_NEAR(*m.report.volume_mm3, M_PI / 3, 1e-3);
}

TEST(MeshValidate, OpenCubeReportsItsHole) {
  std::string obj = cube_obj({0, 0, 0}, 1, 1);
  obj.erase(obj.find("f 1 3 4 2\n"), 10);
  const auto m = load_text("open.obj", obj);
  EXPECT_FALSE(m.report.closed);
  EXPECT_EQ(m.report.border_edges, 4u);
  EXPECT_EQ(m.report.borders, 1u);
  EXPECT_FALSE(m.report.volume_mm3.has_value());
  EXPECT_EQ(m.report.closed_objects, 0u);
}

TEST(MeshValidate, RepeatedVertexAndDuplicateFacesAreRemoved) {
  std::string obj = cube_obj({0, 0, 0}, 1, 1);
  obj += "f 1 1 2\n";      // repeated vertex: zero area
  obj += "f 1 2 6 5\n";    // an identical copy of a face: one copy goes
  obj += "f 1 4 2\nf 1 2 4\n";  // a back-to-back pair inside: both go
  const auto m = load_text("dups.obj", obj);
  EXPECT_EQ(m.triangle_count(), 12u);
  EXPECT_TRUE(m.report.closed);
  EXPECT_TRUE(m.report.manifold);
  EXPECT_NEAR(*m.report.volume_mm3, 8.0, 1e-12);
  EXPECT_EQ(m.report.repairs.size(), 3u);
}

// A needle: vertex 9 lies exactly on the cube edge 1-2; one side of the edge is split at 9,
// the other side closed by the zero-area triangle (2, 9, 1).
std::string cube_with_needle() {
  std::string obj = cube_obj({0, 0, 0}, 1, 1) + "v 0 -1 -1\n";
  obj.replace(obj.find("f 1 2 6 5\n"), 10, "f 1 9 5\nf 9 6 5\nf 9 2 6\nf 2 9 1\n");
  return obj;
}

TEST(MeshValidate, CollinearTriangleIsCountedWhenRepairIsOff) {
  mesh::LoadOptions o;
  o.repair = false;
  const auto m = load_text("needle.obj", cube_with_needle(), o);
  EXPECT_EQ(m.report.degenerate_faces, 1u);
  EXPECT_TRUE(m.report.closed);
}

TEST(MeshValidate, CollinearTriangleIsRemovedAndTheSurfaceStaysClosed) {
  const auto m = load_text("needle.obj", cube_with_needle());
  EXPECT_EQ(m.report.degenerate_faces, 0u);
  EXPECT_TRUE(m.report.closed);
  EXPECT_TRUE(m.report.manifold);
  EXPECT_EQ(m.triangle_count(), 12u + 2u);  // the split neighbour adds one, the needle goes
  EXPECT_NEAR(*m.report.volume_mm3, 8.0, 1e-12);
  EXPECT_EQ(m.report.self_intersecting, std::optional<bool>(false));
}

TEST(MeshValidate, CollinearRepairInterpolatesTheNeighboursUv) {
  // The neighbour across the long edge has UV u = x on its corners, so the new corner at the
  // middle vertex (x = 0 in the file, 0.5 of the way along the edge) must get u = 0.5.
  // Vertex 3 is the middle of 1-2; (1, 3, 2) is the needle, (1, 2, 4) its textured neighbour.
  std::string obj = "v 0 0 0\nv 1 0 0\nv 0.5 0 0\nv 0.5 1 0\nv 0.5 -1 0\nvt 0 0\nvt 1 0\nvt 0.5 1\n"
                    "f 1/1 2/2 4/3\nf 1 3 2\nf 3 1 5\nf 2 3 5\n";
  mesh::LoadOptions keep;
  keep.center = keep.place_on_plate = false;
  const auto m = load_text("uvneedle.obj", obj, keep);
  EXPECT_EQ(m.report.degenerate_faces, 0u);
  bool found = false;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    if (!m.has_uv[t]) continue;
    for (int c = 0; c < 3; ++c) {
      const auto& p = m.positions[m.triangles[t][c]];
      if (p[0] == 0.5 && p[1] == 0.0) {
        EXPECT_NEAR(m.corner_uv[t][c][0], 0.5, 1e-12);
        EXPECT_NEAR(m.corner_uv[t][c][1], 0.0, 1e-12);
        found = true;
      }
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(m.uv_triangle_count(), 2u);  // the textured neighbour, split in two
  EXPECT_EQ(m.report.border_edges, 4u);
}

TEST(MeshValidate, CubesSharingAnEdgeAreNonManifold) {
  // Two cubes touching along one edge: that edge has four faces.
  const auto m = load_text("edge.obj", cube_obj({0, 0, 0}, 1, 1) + cube_obj({2, 2, 0}, 1, 9));
  EXPECT_FALSE(m.report.manifold);
  EXPECT_GE(m.report.non_manifold_edges, 1u);
  EXPECT_TRUE(m.report.closed);  // still closed: the split keeps every face
  EXPECT_NEAR(*m.report.volume_mm3, 16.0, 1e-12);
}

TEST(MeshValidate, OverlappingCubesSelfIntersect) {
  const auto m = load_text("overlap.obj", cube_obj({0, 0, 0}, 1, 1) + cube_obj({1, 1, 1}, 1, 9));
  EXPECT_EQ(m.report.self_intersecting, std::optional<bool>(true));
  EXPECT_GT(m.report.self_intersecting_pairs, 0u);
  mesh::LoadOptions fast;
  fast.check_self_intersections = false;
  EXPECT_FALSE(load_text("overlap2.obj", cube_obj({0, 0, 0}, 1, 1) + cube_obj({1, 1, 1}, 1, 9), fast)
                   .report.self_intersecting.has_value());
}

TEST(MeshValidate, FarFromOriginStaysExact) {
  // 1e5 mm away: centring moves it back exactly (the offsets are representable).
  mesh::LoadOptions keep;
  keep.center = false;
  keep.place_on_plate = false;
  const auto m = load_text("far.obj", cube_obj({1e5, 1e5, 1e5}, 1, 1), keep);
  EXPECT_NEAR(*m.report.volume_mm3, 8.0, 1e-6);
  EXPECT_DOUBLE_EQ(m.report.bbox_mm[0][0], 1e5 - 1);
}

TEST(MeshValidate, RealDegenerateFilesLoadWithTheirDefects) {
  struct Case {
    const char* file;
    bool closed;
    bool manifold;
  };
  for (const Case& c : {Case{"degenerate/assimp/sphereWithHole.stl", false, false},
                        Case{"degenerate/cgal/open_cube.off", false, true},
                        Case{"degenerate/cgal/cube-shuffled.off", true, true},
                        Case{"degenerate/assimp/3DSMaxExport.STL", false, false},
                        Case{"degenerate/openscad/scad_bugs_issue1580-back-to-back.stl", true, true}}) {
    const std::string path = shared_data(c.file);
    HATCH3D_REQUIRE_SHARED(path);
    SCOPED_TRACE(path);
    const auto m = load_mesh(path);
    EXPECT_EQ(m.report.closed, c.closed);
    EXPECT_EQ(m.report.manifold, c.manifold);
    if (c.closed) {
      EXPECT_TRUE(m.report.outward);
      EXPECT_GT(*m.report.volume_mm3, 0);
    }
  }
  // degtri_sliding: four exactly collinear triangles, all removed by the repair.
  const std::string deg = shared_data("degenerate/cgal/degtri_sliding.off");
  HATCH3D_REQUIRE_SHARED(deg);
  mesh::LoadOptions keep;
  keep.repair = false;
  EXPECT_EQ(load_mesh(deg, keep).report.degenerate_faces, 4u);
  EXPECT_EQ(load_mesh(deg).report.degenerate_faces, 0u);
}

// Inputs that must be refused with a reason, never a crash or a hang.
TEST(MeshValidate, BadInputsThrowInputError) {
  auto expect_error = [](const std::string& path, const std::string& words) {
    SCOPED_TRACE(path);
    try {
      load_mesh(path);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), path);
      EXPECT_NE(e.reason().find(words), std::string::npos) << e.reason();
      EXPECT_EQ(e.reason().find('\n'), std::string::npos) << "one line";
    }
  };
  expect_error("/nonexistent/model.obj", "no such file");
  expect_error(::testing::TempDir(), "directory");
  expect_error(write_temp("empty.obj", ""), "empty");
  expect_error(write_temp("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), "NaN");
  expect_error(write_temp("inf.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n"), "infinite");
  expect_error(write_temp("indented.obj", "v 0 0 0\n  v nan 0 0\nv 0 1 0\nf 1 2 3\n"), "NaN");
  expect_error(write_temp("cr.obj", "# CR line ends\rv 0 0 0\rv nan 0 0\rv 0 1 0\rf 1 2 3\r"), "NaN");
  expect_error(write_temp("far.obj", "v 0 0 0\nv 1e300 0 0\nv 0 1e300 0\nf 1 2 3\n"), "beyond");
  expect_error(write_temp("huge.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n"), "infinite");
  expect_error(write_temp("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"), "refers to vertex 7");
  expect_error(write_temp("uvrange.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n"), "texture coordinate");
  expect_error(write_temp("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n"), "only lines or points");
  // Indices past 32 bits used to wrap silently (4294967299 became vertex 3): wrong geometry.
  expect_error(write_temp("wrap.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967299\n"), "beyond");
  expect_error(write_temp("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "index 0");
  expect_error(write_temp("back.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n"), "only 3 precede");
  expect_error(write_temp("cut.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/"), "cut short");
  expect_error(write_temp("short_v.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"), "fewer than three");
  expect_error(write_temp("word.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"), "not an index");
  expect_error(write_temp("bad.stl", "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 zz\n"), "");
  expect_error(write_temp("bomb.off", "OFF\n3000000000 6 0\n0 0 0\n"), "more than a file");
  const std::string glb = shared_data("textured/box_gltf/BoxTextured.glb");
  if (std::filesystem::exists(glb)) {
    std::ifstream in(glb, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    expect_error(write_temp("truncated.glb", bytes.substr(0, bytes.size() / 2)), "");
  }
  for (const char* file : {"degenerate/assimp/BoxWithInfinites.glb", "degenerate/assimp/gltf_IndexOutOfRange/IndexOutOfRange.gltf",
                           "degenerate/assimp/gltf_MissingBin.gltf", "degenerate/assimp/gltf_RecursiveNodes.gltf",
                           "degenerate/assimp/invalid/OutOfMemory.off", "degenerate/assimp/lines_only.obj",
                           "degenerate/assimp/points_only.obj", "degenerate/openscad/stl_empty2.stl",
                           "degenerate/openscad/stl_unparseable.stl", "degenerate/assimp/invalid/malformed.obj"}) {
    const std::string path = shared_data(file);
    if (std::filesystem::exists(path)) expect_error(path, "");
  }
  mesh::LoadOptions absurd;
  absurd.scale = -1;
  EXPECT_THROW(load_mesh(test::project_data("samples/cube/cube.obj"), absurd), InputError);
  absurd.scale = 1e308;
  EXPECT_THROW(load_mesh(test::project_data("samples/cube/cube.obj"), absurd), InputError);
}

// Every file of ../shared/data that a mesh reader accepts loads without crashing, and what it
// reports is consistent: closed iff no border, volume iff closed.
TEST(MeshValidate, EverySharedFileLoadsOrIsRefused) {
  const std::string root = shared_data("");
  HATCH3D_REQUIRE_SHARED(root);
  std::size_t loaded = 0, refused = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    const std::string ext = entry.path().extension().string();
    static const std::set<std::string> skip = {".png", ".jpg", ".tga", ".mtl", ".bin", ".txt", ".md", ".tsv", ""};
    if (skip.count(ext) || entry.path().filename() == "SHA256SUMS") continue;
    SCOPED_TRACE(entry.path().string());
    try {
      const auto m = load_mesh(entry.path().string());
      ++loaded;
      EXPECT_EQ(m.report.closed, m.report.border_edges == 0);
      EXPECT_EQ(m.report.volume_mm3.has_value(), m.report.closed);
      EXPECT_EQ(m.has_uv.size(), m.triangle_count());
      EXPECT_EQ(m.triangle_material.size(), m.triangle_count());
      for (const auto& t : m.triangles)
        for (auto v : t) ASSERT_LT(v, m.vertex_count());
      EXPECT_DOUBLE_EQ(m.report.bbox_mm[0][2], 0.0);
    } catch (const InputError&) {
      ++refused;
    }
  }
  EXPECT_GT(loaded, 40u);
  EXPECT_GT(refused, 10u);
}


// A needle (zero-area triangle) whose long edge is a border, between two triangles of an open
// fan at its middle corner m: removing it leaves m with two border fans, which validation and
// the Surface_mesh builder cannot link into border cycles (it aborted with a logic_error, found
// by fuzzing). The repair splits m as any non-manifold vertex: two triangles touching at a point.
TEST(MeshValidate, NeedleOnABorderBetweenTwoFansSplitsItsMiddleCorner) {
  const std::string obj =
      "v 0 0 0\nv 0 0 5\nv 0 0 10\nv 1 0 2\nv 1 0 8\n"
      "f 2 1 3\n"   // the needle (m, a, b), long edge a -> b on the border
      "f 1 2 4\n"   // across m -> a
      "f 2 3 5\n";  // across b -> m
  const auto m = load_text("needle_fans.obj", obj);
  EXPECT_EQ(m.triangle_count(), 2u);
  EXPECT_EQ(m.vertex_count(), 6u);  // m has a copy for its second fan
  EXPECT_EQ(m.report.degenerate_faces, 0u);
  EXPECT_EQ(m.report.objects, 2u);
  EXPECT_EQ(m.report.borders, 2u);
  EXPECT_EQ(m.report.border_edges, 6u);
  EXPECT_FALSE(m.report.closed);
  EXPECT_FALSE(m.report.volume_mm3.has_value());
  bool told = false;
  for (const auto& r : m.report.repairs) told = told || r.find("split 1 vertices") != std::string::npos;
  EXPECT_TRUE(told) << testing::PrintToString(m.report.repairs);
  EXPECT_EQ(m.opposite_corner.size(), 6u);

  mesh::LoadOptions keep;
  keep.repair = false;
  const auto raw = load_text("needle_fans_kept.obj", obj, keep);
  EXPECT_EQ(raw.triangle_count(), 3u);
  EXPECT_EQ(raw.report.degenerate_faces, 1u);
  EXPECT_EQ(raw.report.objects, 1u);
  EXPECT_EQ(raw.report.borders, 1u);
  EXPECT_EQ(raw.report.border_edges, 5u);
}

// Splitting a needle's neighbour (b, a, d) at m adds the edge m-d; when m-d is already an edge
// the split would give it three faces (opposite_corners aborted with a logic_error): the needle
// is then left in place and counted, as with --no-repair.
TEST(MeshValidate, NeedleWhoseSplitWouldRepeatAnEdgeIsKept) {
  const std::string obj =
      "v 0 0 0\nv 0 0 5\nv 0 0 10\nv 1 0 5\n"
      "f 2 1 3\n"   // the needle (m, a, b)
      "f 3 1 4\n"   // its neighbour (b, a, d) across a -> b
      "f 1 2 4\n";  // (a, m, d): already has the edge m-d
  const auto m = load_text("needle_edge.obj", obj);
  EXPECT_EQ(m.triangle_count(), 3u);
  EXPECT_EQ(m.report.degenerate_faces, 1u);
  EXPECT_EQ(m.report.objects, 1u);
  EXPECT_EQ(m.report.borders, 1u);
  EXPECT_EQ(m.report.border_edges, 3u);
  EXPECT_FALSE(m.report.closed);
}

// The fuzz finding itself (scripts/fuzz, fuzz_mesh_load): a damaged OpenSCAD ASCII STL that
// assimp reads as 10 facets, one a needle along a border through an open fan.
TEST(MeshValidate, FuzzStlWithTwoBorderFansLoads) {
  static const char text[] =
    "solid OpenSCAD_Model\n"
    "  facet normal -0 0 1\n"
    "    outer loop\n"
    " \xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff     vertex 0 10 10\n"
    "      vertex 10 0 10\n"
    "      vertex 10 10 1\x08" "0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 10 10\n"
    "      vertex 0 0 10\n"
    "      vertex 10 0 10\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 -1\n"
    "    outer loop\n"
    "      vertex 10 0 0\n"
    "      vertex 0 10 0\n"
    "      vertex 10 10 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 -1\n"
    "    outer loop\n"
    "      vertex 10 0 0\n"
    "      vertex 0 0 0\n"
    "      vertex 0 10 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 -1 0\n"
    "    outer loop\n"
    "      vertex 0 0 5\n"
    "      vertex 10 0 0\n"
    "      vertex 10 0 10\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 -1 0\n"
    "    outer loop\n"
    "      vertex 0 0 5\n"
    "      vertex 10 0 10\n"
    "      vertex 0 0 10\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 -1 0\n"
    "    outer loop\n"
    "   \x1f  vertex 0 0 0\n"
    "      vertex 0 0 5\n"
    "      vertex 0 0 10\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 -1 0\n"
    "    outer loop\n"
    "      vertex 0 0 5\n"
    "      vertex 0 0 0\n"
    "  vertex 10 10 10\n"
    "    endloop\n"
    "  endfacet\n"
    "  fac    vertex 10 0 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 1 -0 0\n"
    "    outer loop\n"
    "      vertex 10 0 10\n"
    "      vertex 10 10 0\n"
    "      vertex 10 10 10\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 1 0 0\n"
    "    outer loop\n"
    "      vertex 10 0 10\n"
    "      vertex 05 0 0\n"
    "      vertex 10 10 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  fa\x16\x00\x00\x00" "cet normal 0 1 0\n"
    "    outer loo+p\n"
    "      vertex 0 10 10\n"
    "      vertex 10 10 0\n"
    "      vertex 0 10 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal -0 1 0\n"
    "    outer loop\n"
    "      vertex 0 10 10\n"
    "      vertex 10 10 10\n"
    "      vertex 10 10 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal -1 0 0\n"
    "    outer loop\n"
    "      vertex 0 0 10\n"
    "      vertex 0 10 0\n"
    "      vertex 0 0 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal -1 0 0\n"
    "    outer loop\n"
    "      vertex 0 0 10\n"
    "      vertex 0 10 10\n"
    "      vertex 0 10 0\n"
    "    endloop\n"
    "  endfacet\n"
    "endsolid OpenSCAD_Model\n"
;
  const std::string path = write_temp("two_border_fans.stl", std::string(text, sizeof(text) - 1));
  ASSERT_EQ(std::string(text, sizeof(text) - 1).size(), 1840u);
  mesh::TexturedMesh m;
  ASSERT_NO_THROW(m = load_mesh(path));
  EXPECT_EQ(m.report.degenerate_faces, 0u);
  EXPECT_EQ(m.triangle_count(), 9u);
  EXPECT_FALSE(m.report.closed);
  EXPECT_EQ(m.report.closed, m.report.border_edges == 0);
  EXPECT_FALSE(m.report.volume_mm3.has_value());
  EXPECT_EQ(m.report.objects, 4u);
  EXPECT_EQ(m.report.borders, 4u);
  EXPECT_EQ(m.report.border_edges, 17u);
  EXPECT_EQ(m.opposite_corner.size(), 3 * m.triangle_count());
  // Every vertex has at most one border fan: each border halfedge ends where exactly one starts.
  std::vector<int> border_out(m.vertex_count(), 0), border_in(m.vertex_count(), 0);
  for (std::size_t k = 0; k < m.opposite_corner.size(); ++k) {
    if (m.opposite_corner[k] != mesh::kBorder) continue;
    ++border_out[m.triangles[k / 3][(k % 3 + 1) % 3]];
    ++border_in[m.triangles[k / 3][k % 3]];
  }
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    EXPECT_LE(border_out[v], 1) << v;
    EXPECT_EQ(border_out[v], border_in[v]) << v;
  }
}

// Small random soups with many exactly collinear corners (points on three axis lines): every
// one loads or is refused with an InputError, never an internal error. Before the needle
// repair kept one border fan per vertex, these soups hit the opposite_corners logic_error.
TEST(MeshValidate, RandomSoupsWithNeedlesLoadOrAreRefused) {
  std::mt19937 rng(42);
  auto pick = [&rng](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  std::size_t loaded = 0;
  for (int round = 0; round < 1500; ++round) {
    std::string obj;
    const int vertices = 4 + pick(6);
    for (int i = 0; i < vertices; ++i) {
      const int line = pick(3), s = pick(4), r1 = pick(2), r2 = pick(2);
      const int x = line == 1 ? 0 : s, y = line == 1 ? s : r1, z = line == 2 ? s : s * r2;
      obj += "v " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\n";
    }
    const int faces = 2 + pick(8);
    for (int f = 0; f < faces; ++f) {
      const int a = 1 + pick(vertices), b = 1 + pick(vertices), c = 1 + pick(vertices);
      obj += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
    }
    mesh::LoadOptions o;
    o.check_self_intersections = round % 4 == 0;
    try {
      const auto m = load_mesh(write_temp("soup.obj", obj), o);
      ++loaded;
      ASSERT_EQ(m.report.closed, m.report.border_edges == 0) << obj;
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      FAIL() << e.what() << "\n" << obj;
    }
  }
  EXPECT_GT(loaded, 1000u);
}
}  // namespace
}  // namespace hatch3d
