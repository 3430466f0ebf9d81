// SPDX-License-Identifier: GPL-3.0-or-later
// Loading: counts against an independent reading of the files, units, axes, placement,
// UVs per corner, materials and textures, formats.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "mesh/mesh.h"
#include "obj_text.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

using mesh::load_mesh;
using test::count_obj;
using test::project_data;
using test::shared_data;

nlohmann::json expected_samples() {
  std::ifstream in(project_data("samples/expected.json"));
  return nlohmann::json::parse(in)["samples"];
}

// Every bundled sample: counts, volume and box as computed by scripts/make_samples.
TEST(MeshLoad, BundledSamplesMatchTheirIndependentCounts) {
  const auto samples = expected_samples();
  ASSERT_GE(samples.size(), 4u);
  for (const auto& [name, e] : samples.items()) {
    SCOPED_TRACE(name);
    const mesh::TexturedMesh m = load_mesh(project_data("samples/" + e["obj"].get<std::string>()));
    EXPECT_EQ(m.report.file_vertices, e["v"].get<std::size_t>());
    EXPECT_EQ(m.report.file_faces, e["f"].get<std::size_t>());
    EXPECT_EQ(m.report.file_triangles, e["triangles"].get<std::size_t>());
    EXPECT_EQ(m.triangle_count(), e["triangles"].get<std::size_t>());
    EXPECT_EQ(m.vertex_count(), e["v"].get<std::size_t>());  // welded by index already: no change
    EXPECT_EQ(m.uv_triangle_count(), m.triangle_count());
    EXPECT_EQ(m.materials.size(), e["materials"].size());
    EXPECT_EQ(m.textures.size(), e["textures"].size());
    EXPECT_TRUE(m.report.closed);
    EXPECT_TRUE(m.report.manifold);
    EXPECT_TRUE(m.report.outward);
    EXPECT_EQ(m.report.self_intersecting, std::optional<bool>(false));
    EXPECT_EQ(m.report.objects, e["components"].get<std::size_t>());
    ASSERT_TRUE(m.report.volume_mm3.has_value());
    const double volume = e["volume_mm3"].get<double>();
    EXPECT_NEAR(*m.report.volume_mm3, volume, 1e-6 * volume);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(m.report.bbox_mm[0][k], e["bbox_mm"]["min"][k].get<double>(), 1e-9);
      EXPECT_NEAR(m.report.bbox_mm[1][k], e["bbox_mm"]["max"][k].get<double>(), 1e-9);
    }
    EXPECT_TRUE(m.report.repairs.empty()) << m.report.repairs.front();
  }
}

// Real OBJ files: `f` lines, n-gon triangles, distinct used positions and UV faces.
TEST(MeshLoad, RealObjFilesMatchTheirFaceLines) {
  struct Case {
    const char* obj;
    const char* mtl;
  };
  for (const Case& c : {Case{"textured/phobos/m1phobos.obj", "textured/phobos/m1phobos.mtl"},
                        Case{"degenerate/assimp/regr01.obj", "degenerate/assimp/regr01.mtl"},
                        Case{"degenerate/assimp/box_longline.obj", ""},
                        Case{"textured/spider_obj/spider.obj", "textured/spider_obj/spider.mtl"},
                        Case{"textured/teapot/Teapot.obj", ""},
                        Case{"textured/testscene/Stellarium-Testscene.obj", "textured/testscene/Stellarium-Testscene.mtl"}}) {
    const std::string path = shared_data(c.obj);
    HATCH3D_REQUIRE_SHARED(path);
    SCOPED_TRACE(path);
    const auto expected = count_obj(path, c.mtl[0] ? shared_data(c.mtl) : "");
    mesh::LoadOptions raw;
    raw.repair = false;
    const mesh::TexturedMesh m = load_mesh(path, raw);
    EXPECT_EQ(m.report.file_vertices, expected.v);
    EXPECT_EQ(m.report.file_faces, expected.f);
    EXPECT_EQ(m.report.file_triangles, expected.triangles);
    // With repair off only triangles with a repeated vertex go (a halfedge mesh cannot hold them).
    EXPECT_EQ(m.triangle_count() + m.report.triangles_removed - m.report.triangles_added, expected.triangles);
    const mesh::TexturedMesh repaired = load_mesh(path);
    EXPECT_EQ(repaired.triangle_count() + repaired.report.triangles_removed - repaired.report.triangles_added,
              expected.triangles);
    EXPECT_LE(m.uv_triangle_count(), expected.uv_triangles);
    if (m.report.repairs.empty()) { EXPECT_EQ(m.uv_triangle_count(), expected.uv_triangles); }
    EXPECT_EQ(m.materials.size(), expected.newmtl);
    // Welding never merges distinct positions, never keeps two copies of one; the only extra
    // vertices are copies made to split non-manifold vertices.
    EXPECT_GE(m.vertex_count(), expected.used_positions);
    if (m.report.non_manifold_vertices == 0) { EXPECT_EQ(m.vertex_count(), expected.used_positions); }
  }
}

TEST(MeshLoad, PhobosIsOneClosedOutwardObject) {
  const std::string path = shared_data("textured/phobos/m1phobos.obj");
  HATCH3D_REQUIRE_SHARED(path);
  const mesh::TexturedMesh m = load_mesh(path);
  EXPECT_EQ(m.triangle_count(), 31158u);
  EXPECT_TRUE(m.report.closed);
  EXPECT_TRUE(m.report.manifold);
  EXPECT_EQ(m.report.objects, 1u);
  EXPECT_EQ(m.report.self_intersecting, std::optional<bool>(false));
  ASSERT_TRUE(m.report.volume_mm3);
  EXPECT_GT(*m.report.volume_mm3, 0);
  ASSERT_EQ(m.textures.size(), 1u);
  EXPECT_TRUE(m.textures[0].exists);
}

// Units and placement: Phobos is in km; --unit m (x1000) and --scale multiply exactly.
TEST(MeshLoad, UnitsScaleTheBoxAndVolume) {
  const std::string path = project_data("samples/cube/cube.obj");
  mesh::LoadOptions cm;
  cm.unit = mesh::Unit::cm;
  cm.scale = 0.5;
  const auto m = load_mesh(path, cm);
  EXPECT_DOUBLE_EQ(m.report.bbox_mm[1][0] - m.report.bbox_mm[0][0], 100.0);  // 20 * 10 * 0.5
  EXPECT_NEAR(*m.report.volume_mm3, 1e6, 1e-6);
  mesh::LoadOptions in;
  in.unit = mesh::Unit::in;
  EXPECT_NEAR(load_mesh(path, in).report.bbox_mm[1][2], 20 * 25.4, 1e-9);
}

TEST(MeshLoad, YUpBecomesZUpAndModelStandsOnThePlate) {
  // A box 1 wide (x), 2 high (y), 3 deep (z) in a Y-up file.
  std::string obj;
  for (int i = 0; i < 8; ++i) {
    obj += "v " + std::to_string(5 + (i & 1)) + " " + std::to_string((i & 2) ? 2 : 0) + " " +
           std::to_string((i & 4) ? 3 : 0) + "\n";
  }
  obj += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  const std::string path = test::write_temp("yup.obj", obj);
  mesh::LoadOptions y;
  y.up = mesh::UpAxis::y;
  const auto m = load_mesh(path, y);
  const auto& [lo, hi] = m.report.bbox_mm;
  EXPECT_DOUBLE_EQ(hi[0] - lo[0], 1.0);
  EXPECT_DOUBLE_EQ(hi[1] - lo[1], 3.0);  // depth
  EXPECT_DOUBLE_EQ(hi[2] - lo[2], 2.0);  // height
  EXPECT_DOUBLE_EQ(lo[2], 0.0);
  EXPECT_DOUBLE_EQ(lo[0] + hi[0], 0.0);  // centred
  EXPECT_NEAR(*m.report.volume_mm3, 6.0, 1e-12);  // a rotation keeps it outward
  EXPECT_TRUE(m.report.outward);

  mesh::LoadOptions keep;
  keep.center = false;
  keep.place_on_plate = false;
  const auto k = load_mesh(path, keep);
  EXPECT_DOUBLE_EQ(k.report.bbox_mm[0][0], 5.0);
  EXPECT_DOUBLE_EQ(k.report.bbox_mm[1][2], 3.0);
}

// Every up axis is a proper quarter or half turn: the file's axis ends up as the height, the
// box's other sides as the file has them, faces still outward (positive volume), and the file's
// +axis end on top (a marker vertex: a tip on the box's +axis face).
TEST(MeshLoad, EachUpAxisTurnsThatAxisUpExactlyAndKeepsTheFacesOutward) {
  // A box 1 (x) by 2 (y) by 3 (z) with a pyramid tip on its +x face at (1.5, 1, 1.5).
  std::string obj;
  for (int i = 0; i < 8; ++i) {
    obj += "v " + std::to_string((i & 1) ? 1 : 0) + " " + std::to_string((i & 2) ? 2 : 0) + " " +
           std::to_string((i & 4) ? 3 : 0) + "\n";
  }
  obj += "v 1.5 1 1.5\n";
  // The +x face (vertices 2 4 8 6) replaced by four triangles to the tip (9).
  obj += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 9\nf 4 8 9\nf 8 6 9\nf 6 2 9\n";
  const std::string path = test::write_temp("axes.obj", obj);
  struct Case {
    mesh::UpAxis up;
    double height;  // the file's extent along that axis (with the tip on +x)
    bool tip_on_top;
  };
  for (const Case c : {Case{mesh::UpAxis::x, 1.5, true}, Case{mesh::UpAxis::neg_x, 1.5, false}, Case{mesh::UpAxis::y, 2, false},
                       Case{mesh::UpAxis::neg_y, 2, false}, Case{mesh::UpAxis::z, 3, false}, Case{mesh::UpAxis::neg_z, 3, false}}) {
    mesh::LoadOptions o;
    o.up = c.up;
    const auto m = load_mesh(path, o);
    const auto& [lo, hi] = m.report.bbox_mm;
    EXPECT_EQ(hi[2] - lo[2], c.height) << mesh::to_string(c.up);
    EXPECT_EQ(lo[2], 0.0);
    EXPECT_TRUE(m.report.outward) << mesh::to_string(c.up);
    ASSERT_TRUE(m.report.volume_mm3);
    EXPECT_NEAR(*m.report.volume_mm3, 6.0 + 2.0 * 3.0 * 0.5 / 3.0, 1e-12) << mesh::to_string(c.up);
    EXPECT_EQ(m.report.up, c.up);
    // The tip is the only vertex at the top with up = x, and at the bottom with up = -x.
    std::size_t at_top = 0, at_bottom = 0;
    for (const auto& p : m.positions) at_top += p[2] == hi[2], at_bottom += p[2] == lo[2];
    if (c.up == mesh::UpAxis::x) {
      EXPECT_EQ(at_top, 1u);
    }
    if (c.up == mesh::UpAxis::neg_x) {
      EXPECT_EQ(at_bottom, 1u);
    }
  }
  EXPECT_EQ(mesh::parse_up_axis("-Y"), mesh::UpAxis::neg_y);
  EXPECT_THROW(mesh::parse_up_axis("w"), InputError);
}

// --rotate: quarter turns are exact (the same coordinates, bit for bit, as the matching --up),
// any angle keeps the volume and the faces outward, and the turns are about X, then Y, then Z.
TEST(MeshLoad, RotateTurnsAboutTheCentreQuarterTurnsExactly) {
  const std::string path = project_data("samples/can/can.obj");
  mesh::LoadOptions up_y;
  up_y.up = mesh::UpAxis::y;
  mesh::LoadOptions turned;
  turned.up = mesh::UpAxis::z;
  turned.rotate_deg = {90, 0, 0};
  const auto a = load_mesh(path, up_y);
  const auto b = load_mesh(path, turned);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) ASSERT_EQ(a.positions[i], b.positions[i]) << i;
  const auto plain = load_mesh(path);
  for (const std::array<double, 3> deg : {std::array<double, 3>{30, 0, 0}, {0, 45, 0}, {10, 20, 30}, {-90, 180, 270}}) {
    mesh::LoadOptions o;
    o.rotate_deg = deg;
    const auto m = load_mesh(path, o);
    EXPECT_TRUE(m.report.outward);
    EXPECT_NEAR(*m.report.volume_mm3, *plain.report.volume_mm3, 1e-9 * *plain.report.volume_mm3);
    EXPECT_EQ(m.report.rotate_deg, deg);
  }
  // About X then Y: (0, 90, 0) after (90, 0, 0) takes the file's y to x: a box 1 x 2 x 3 becomes 2 wide.
  const std::string box = test::write_temp("box123.obj", [] {
    std::string obj;
    for (int i = 0; i < 8; ++i)
      obj += "v " + std::to_string((i & 1) ? 1 : 0) + " " + std::to_string((i & 2) ? 2 : 0) + " " + std::to_string((i & 4) ? 3 : 0) + "\n";
    return obj + "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }());
  mesh::LoadOptions xy;
  xy.rotate_deg = {90, 90, 0};
  const auto t = load_mesh(box, xy);
  EXPECT_EQ(t.report.bbox_mm[1][0] - t.report.bbox_mm[0][0], 2.0);  // y -> z (about X), then z -> x (about Y)
  EXPECT_EQ(t.report.bbox_mm[1][1] - t.report.bbox_mm[0][1], 3.0);
  EXPECT_EQ(t.report.bbox_mm[1][2] - t.report.bbox_mm[0][2], 1.0);
}

// --fit and --height scale to a size after the turns; the box says so to the last bit a
// product can (one multiplication per coordinate).
TEST(MeshLoad, FitAndHeightScaleToTheSizeAsked) {
  const std::string path = project_data("samples/can/can.obj");
  mesh::LoadOptions fit;
  fit.fit_mm = 50;
  const auto f = load_mesh(path, fit);
  const auto& [flo, fhi] = f.report.bbox_mm;
  EXPECT_NEAR(std::max({fhi[0] - flo[0], fhi[1] - flo[1], fhi[2] - flo[2]}), 50.0, 1e-12);
  mesh::LoadOptions height;
  height.height_mm = 12.5;
  height.rotate_deg = {90, 0, 0};
  const auto h = load_mesh(path, height);
  EXPECT_NEAR(h.report.bbox_mm[1][2] - h.report.bbox_mm[0][2], 12.5, 1e-12);
  mesh::LoadOptions both;
  both.fit_mm = 10;
  both.height_mm = 10;
  EXPECT_THROW(load_mesh(path, both), InputError);
  // A flat model has no height to scale to.
  const std::string flat = test::write_temp("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  mesh::LoadOptions tall;
  tall.height_mm = 10;
  try {
    load_mesh(flat, tall);
    ADD_FAILURE() << "a flat model was scaled to a height";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "--height");
  }
}

// What assimp logs of skeletons and animations (the grail's "[SMD/VTA] Bone index overflow" on
// every command) does not concern the printed mesh and is not passed on as a warning.
TEST(MeshLoad, AssimpsWordsOnBonesAreNotWarnings) {
  const std::string grail = shared_data("textured/holy_grail/holy_grailref.smd");
  HATCH3D_REQUIRE_SHARED(grail);
  for (const std::string& w : load_mesh(grail).report.warnings) {
    EXPECT_EQ(w.find("Bone"), std::string::npos) << w;
    EXPECT_EQ(w.find("SMD/VTA"), std::string::npos) << w;
  }
}

// AC3D is Y up by its specification: `auto` turns it.
TEST(MeshLoad, Ac3dIsYUp) {
  const std::string ac = shared_data("textured/earth_sphere/AC/SphereWithLight.ac");
  HATCH3D_REQUIRE_SHARED(ac);
  EXPECT_EQ(load_mesh(ac).report.up, mesh::UpAxis::y);
}

TEST(MeshLoad, GltfIsMetresAndYUpAndHasRepeatingUvs) {
  for (const char* file : {"textured/box_gltf/BoxTextured.gltf", "textured/box_gltf/BoxTextured.glb"}) {
    const std::string path = shared_data(file);
    HATCH3D_REQUIRE_SHARED(path);
    SCOPED_TRACE(path);
    const auto m = load_mesh(path);
    EXPECT_EQ(m.triangle_count(), 12u);
    EXPECT_EQ(m.report.file_vertices, 24u);  // split at UV seams in the file
    EXPECT_EQ(m.vertex_count(), 8u);         // welded back into a closed cube
    EXPECT_TRUE(m.report.closed);
    EXPECT_NEAR(m.report.bbox_mm[1][0] - m.report.bbox_mm[0][0], 1000.0, 1e-3);
    EXPECT_NEAR(*m.report.volume_mm3, 1e9, 1e3);
    EXPECT_EQ(m.uv_triangle_count(), 12u);
    double max_u = 0;
    for (const auto& corners : m.corner_uv)
      for (const auto& uv : corners) max_u = std::max(max_u, uv[0]);
    EXPECT_GT(max_u, 1.5);  // this file relies on REPEAT wrapping
    ASSERT_EQ(m.textures.size(), 1u);
    EXPECT_TRUE(m.textures[0].exists);
    if (std::string(file).find(".glb") != std::string::npos) {
      EXPECT_FALSE(m.textures[0].bytes.empty());  // the image is embedded
    }
  }
}

TEST(MeshLoad, StlAndOffCountsMatchTheirHeaders) {
  // Binary STL: the triangle count is the uint32 after the 80-byte header.
  const std::string stl = shared_data("geometry/prusa_torus.stl");
  HATCH3D_REQUIRE_SHARED(stl);
  std::ifstream in(stl, std::ios::binary);
  char header[80];
  std::uint32_t count = 0;
  in.read(header, 80);
  in.read(reinterpret_cast<char*>(&count), 4);
  const auto torus = load_mesh(stl);
  EXPECT_EQ(torus.report.file_triangles, count);
  EXPECT_EQ(torus.triangle_count(), count);
  EXPECT_TRUE(torus.report.closed);
  // Genus 1: V - E + F = 0 with E = 3F/2, so F = 2V.
  EXPECT_EQ(2 * torus.vertex_count(), torus.triangle_count());

  const std::string off = shared_data("geometry/bunny00.off");
  HATCH3D_REQUIRE_SHARED(off);
  std::ifstream o(off);
  std::string magic;
  std::size_t v = 0, f = 0;
  o >> magic >> v >> f;
  const auto bunny = load_mesh(off);
  EXPECT_EQ(bunny.report.file_vertices, v);
  EXPECT_EQ(bunny.report.file_faces, f);
  EXPECT_EQ(bunny.vertex_count(), v);
  EXPECT_TRUE(bunny.report.closed);
  EXPECT_EQ(bunny.report.objects, 1u);
}

TEST(MeshLoad, CylinderVolumeIsBelowTheSmoothOne) {
  const std::string stl = shared_data("geometry/prusa_cylinder.stl");
  HATCH3D_REQUIRE_SHARED(stl);
  const auto m = load_mesh(stl);
  const auto& [lo, hi] = m.report.bbox_mm;
  const double r = 0.5 * (hi[0] - lo[0]), h = hi[2] - lo[2];
  const double smooth = M_PI * r * r * h;
  ASSERT_TRUE(m.report.volume_mm3);
  EXPECT_LT(*m.report.volume_mm3, smooth);
  EXPECT_GT(*m.report.volume_mm3, 0.995 * smooth);
}

TEST(MeshLoad, PlyWithVertexColoursAndUvs) {
  // Vertex colours as scans have them, and a second file with per-vertex UVs.
  const std::string header_colors =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 4\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::string body_colors =
      "0 0 0 255 0 0\n10 0 0 0 255 0\n0 10 0 0 0 255\n0 0 10 255 255 255\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  const auto colored = load_mesh(test::write_temp("tetra.ply", header_colors + body_colors));
  EXPECT_EQ(colored.triangle_count(), 4u);
  EXPECT_EQ(colored.vertex_count(), 4u);
  ASSERT_EQ(colored.vertex_colors.size(), 4u);
  EXPECT_TRUE(colored.report.closed);
  EXPECT_NEAR(*colored.report.volume_mm3, 1000.0 / 6.0, 1e-9);
  // The white apex keeps its colour after welding and placement.
  bool found_white = false;
  for (std::size_t i = 0; i < 4; ++i) {
    if (colored.positions[i][2] == 10.0) found_white = colored.vertex_colors[i][0] == 1.0 && colored.vertex_colors[i][2] == 1.0;
  }
  EXPECT_TRUE(found_white);

  const std::string header_uv =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property float s\nproperty float t\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string body_uv = "0 0 0 0 0\n10 0 0 1 0\n0 10 0 0 1\n0 0 10 1 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  const auto uv = load_mesh(test::write_temp("tetra_uv.ply", header_uv + body_uv));
  EXPECT_EQ(uv.uv_triangle_count(), 4u);
}

TEST(MeshLoad, ObjNegativeIndicesQuadsAndNgons) {
  // The same square pyramid, once with positive and once with negative (relative) indices.
  const std::string v = "v 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nv 2 2 3\n";
  const auto positive = load_mesh(test::write_temp("p.obj", v + "f 1 4 3 2\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n"));
  const auto negative = load_mesh(test::write_temp("n.obj", v + "f -5 -2 -3 -4\nf -5 -4 -1\nf -4 -3 -1\nf -3 -2 -1\nf -2 -5 -1\n"));
  EXPECT_EQ(positive.triangle_count(), 6u);
  EXPECT_EQ(negative.triangle_count(), 6u);
  EXPECT_EQ(positive.report.file_faces, 5u);
  EXPECT_NEAR(*positive.report.volume_mm3, 16.0, 1e-12);
  EXPECT_NEAR(*negative.report.volume_mm3, 16.0, 1e-12);
  EXPECT_TRUE(negative.report.closed);

  // A concave 8-gon (an L outline) extruded: ear clipping must not cover the notch.
  const std::string l =
      "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n"
      "v 0 0 1\nv 2 0 1\nv 2 1 1\nv 1 1 1\nv 1 2 1\nv 0 2 1\n"
      "f 6 5 4 3 2 1\nf 7 8 9 10 11 12\n"
      "f 1 2 8 7\nf 2 3 9 8\nf 3 4 10 9\nf 4 5 11 10\nf 5 6 12 11\nf 6 1 7 12\n";
  const auto prism = load_mesh(test::write_temp("l.obj", l));
  EXPECT_EQ(prism.report.file_triangles, 2u * 4u + 6u * 2u);
  EXPECT_NEAR(*prism.report.volume_mm3, 3.0, 1e-12);
  EXPECT_EQ(prism.report.self_intersecting, std::optional<bool>(false));
}

TEST(MeshLoad, ObjReaderKeepsWhatTheFileSays) {
  // Faces may name vertices defined after them; `v x y z r g b` colours count only when every
  // vertex has them; `o`/`g` start parts; a face of 300 corners keeps all of them (a byte-sized
  // corner count would wrap); `f` lines of one or two corners are skipped with a warning.
  const std::string tetra_faces = "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
  const std::string coloured_v = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 0 0 1 1 1 1\n";
  const auto forward = load_mesh(test::write_temp("fwd.obj", "o a\n" + tetra_faces + "l 1 2\nf 1 2\n" + coloured_v));
  EXPECT_EQ(forward.triangle_count(), 4u);
  EXPECT_NEAR(*forward.report.volume_mm3, 1.0 / 6.0, 1e-12);
  ASSERT_EQ(forward.vertex_colors.size(), 4u);
  EXPECT_EQ(forward.report.parts, 1u);
  bool warned = false;
  for (const auto& w : forward.report.warnings) warned = warned || w.find("fewer than three corners") != std::string::npos;
  EXPECT_TRUE(warned);
  const auto partly = load_mesh(test::write_temp("partly.obj", "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n" + tetra_faces));
  EXPECT_TRUE(partly.vertex_colors.empty());

  // Two groups: two parts, each triangle knows its own.
  const auto two = load_mesh(test::write_temp("two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\ng first\nf 1 3 2\nf 1 2 4\n"
                                                         "g second\nf 2 3 4\nf 3 1 4\n"));
  EXPECT_EQ(two.report.parts, 2u);
  ASSERT_EQ(two.triangle_part.size(), 4u);
  EXPECT_EQ(std::count(two.triangle_part.begin(), two.triangle_part.end(), 0), 2);
  EXPECT_EQ(std::count(two.triangle_part.begin(), two.triangle_part.end(), 1), 2);

  // A 300-gon prism: the cap faces keep their 300 corners (298 triangles each).
  std::string prism;
  const int n = 300;
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < n; ++i)
      prism += "v " + std::to_string(10 * std::cos(2 * M_PI * i / n)) + " " + std::to_string(10 * std::sin(2 * M_PI * i / n)) +
               " " + std::to_string(z) + "\n";
  std::string bottom = "f", top = "f";
  for (int i = 0; i < n; ++i) {
    bottom += " " + std::to_string(n - i);
    top += " " + std::to_string(n + 1 + i);
    prism += "f " + std::to_string(i + 1) + " " + std::to_string((i + 1) % n + 1) + " " + std::to_string(n + (i + 1) % n + 1) +
             " " + std::to_string(n + i + 1) + "\n";
  }
  const auto big = load_mesh(test::write_temp("ngon300.obj", prism + bottom + "\n" + top + "\n"));
  EXPECT_EQ(big.report.file_faces, static_cast<std::size_t>(n + 2));
  EXPECT_EQ(big.report.file_triangles, static_cast<std::size_t>(2 * n + 2 * (n - 2)));
  EXPECT_TRUE(big.report.closed);
}

TEST(MeshLoad, UvSeamsDoNotSplitVertices) {
  // Two triangles sharing an edge whose corners have different UVs in each face.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.5\nvt 0.25 0.25\nvt 0.75 0.75\n"
      "f 1/1 2/2 3/3\nf 2/4 4/5 3/6\n";
  const auto m = load_mesh(test::write_temp("seam.obj", obj));
  EXPECT_EQ(m.vertex_count(), 4u);
  EXPECT_EQ(m.report.border_edges, 4u);  // the shared edge is interior: welded
  // Corner UVs stay with their corners: vertex 2 (x = 1, y = 0) has UV (1, 0) in the first face
  // and (0.5, 0.5) in the second.
  std::set<std::pair<double, double>> uvs_at_corner;
  for (std::size_t t = 0; t < 2; ++t)
    for (int c = 0; c < 3; ++c)
      if (m.positions[m.triangles[t][c]][0] > 0 && m.positions[m.triangles[t][c]][1] < 0)
        uvs_at_corner.insert({m.corner_uv[t][c][0], m.corner_uv[t][c][1]});
  EXPECT_EQ(uvs_at_corner, (std::set<std::pair<double, double>>{{1.0, 0.0}, {0.5, 0.5}}));
}

TEST(MeshLoad, TexturePathsResolveAcrossSystems) {
  // Backslashes (testscene), a Windows ".\\" prefix (spider) and a path relative to "../".
  for (const char* file : {"textured/testscene/Stellarium-Testscene.obj", "textured/spider_obj/spider.obj"}) {
    const std::string path = shared_data(file);
    HATCH3D_REQUIRE_SHARED(path);
    const auto m = load_mesh(path);
    ASSERT_FALSE(m.textures.empty());
    for (const auto& t : m.textures) EXPECT_TRUE(t.exists) << t.name;
  }
  const std::string ac = shared_data("textured/earth_sphere/AC/SphereWithLight.ac");
  HATCH3D_REQUIRE_SHARED(ac);
  const auto earth = load_mesh(ac);
  ASSERT_EQ(earth.textures.size(), 1u);
  EXPECT_TRUE(earth.textures[0].exists) << earth.textures[0].name;
  // The MTL lives in a subfolder: its texture names are relative to it.
  test::write_temp("sub/skin.png", "x");
  test::write_temp("sub/skin.mtl", "newmtl s\nmap_Kd skin.png\n");
  const auto sub = load_mesh(test::write_temp("sub.obj", "mtllib sub/skin.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl s\nf 1/1 2/1 3/1\n"));
  ASSERT_EQ(sub.textures.size(), 1u);
  EXPECT_TRUE(sub.textures[0].exists);
  // Case differs between the MTL and the file system.
  const std::string dir = std::filesystem::path(test::write_temp("tex.png", "x")).parent_path().string();
  test::write_temp("m.mtl", "newmtl a\nmap_Kd TEX.PNG\n");
  const auto m = load_mesh(test::write_temp("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl a\nf 1/1 2/1 3/1\n"));
  ASSERT_EQ(m.textures.size(), 1u);
  EXPECT_TRUE(m.textures[0].exists);
  EXPECT_EQ(m.textures[0].path, dir + "/tex.png");
}

TEST(MeshLoad, SeveralMaterialsArePerFace) {
  const auto m = load_mesh(project_data("samples/can/can.obj"));
  ASSERT_EQ(m.materials.size(), 2u);
  std::array<std::size_t, 2> per_material{};
  for (auto id : m.triangle_material) {
    ASSERT_GE(id, 0);
    ++per_material[static_cast<std::size_t>(id)];
  }
  const auto samples = expected_samples();
  for (const auto& e : samples["can"]["materials"]) {
    for (std::size_t i = 0; i < m.materials.size(); ++i) {
      if (m.materials[i].name == e["name"].get<std::string>()) { EXPECT_EQ(per_material[i], e["triangles"].get<std::size_t>()); }
    }
  }
}

}  // namespace
}  // namespace hatch3d

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace hatch3d {
namespace {

// 3MF: assimp writes the cube sample as 3MF, and load_mesh reads it back as the same solid.
TEST(MeshLoad, ThreeMfRoundTrip) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(test::project_data("samples/cube/cube.obj"), aiProcess_Triangulate);
  ASSERT_NE(scene, nullptr);
  const std::string path = test::write_temp("cube.3mf", "");
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(scene, "3mf", path), AI_SUCCESS) << exporter.GetErrorString();
  const auto m = load_mesh(path);
  EXPECT_EQ(m.report.format, "3mf");
  EXPECT_EQ(m.triangle_count(), 12u);
  EXPECT_EQ(m.vertex_count(), 8u);
  EXPECT_TRUE(m.report.closed);
  ASSERT_TRUE(m.report.volume_mm3.has_value());
  EXPECT_NEAR(*m.report.volume_mm3, 8000.0, 1e-3);
}

// PLY with UVs names its image in a "comment TextureFile" line (MeshLab's convention).
TEST(MeshLoad, PlyTextureFileComment) {
  const std::string dir = std::filesystem::path(test::write_temp("grey.png", "")).parent_path().string();
  std::filesystem::copy_file(test::project_data("samples/cube/cube.png"), dir + "/grey.png",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment TextureFile grey.png\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty float s\nproperty float t\nelement face 4\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0 0 0\n10 0 0 1 0\n0 10 0 0 1\n0 0 10 1 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  const auto m = load_mesh(test::write_temp("tex.ply", ply));
  EXPECT_EQ(m.uv_triangle_count(), 4u);
  ASSERT_EQ(m.textures.size(), 1u);
  EXPECT_TRUE(m.textures[0].exists);
}

}  // namespace
}  // namespace hatch3d

#include <regex>

namespace hatch3d {
namespace {

// The data's MANIFEST.tsv notes (written by whoever gathered the files, with other tools) give
// triangle counts, closedness and border edges: the loader must agree with every one.
TEST(MeshLoad, SharedManifestNotesAgree) {
  const std::string manifest = shared_data("MANIFEST.tsv");
  HATCH3D_REQUIRE_SHARED(manifest);
  std::ifstream in(manifest);
  std::size_t checked = 0;
  const std::regex tris(R"((\d+) tris)"), border(R"((\d+) boundary edges)");
  for (std::string line; std::getline(in, line);) {
    const auto tab = line.find('\t');
    const std::string file = line.substr(0, tab);
    const std::string notes = line.substr(line.rfind('\t') + 1);
    static const std::set<std::string> meshes = {".obj", ".off", ".stl", ".gltf", ".glb", ".dae", ".smd", ".iqm", ".ac"};
    std::smatch match;
    if (!meshes.count(std::filesystem::path(file).extension().string()) || !std::regex_search(notes, match, tris)) continue;
    SCOPED_TRACE(file + ": " + notes);
    const auto m = load_mesh(shared_data(file));
    EXPECT_EQ(m.report.file_triangles, std::stoul(match[1]));
    if (notes.find("closed") != std::string::npos) { EXPECT_TRUE(m.report.closed); }
    if (std::regex_search(notes, match, border)) { EXPECT_EQ(m.report.border_edges, std::stoul(match[1])); }
    if (notes.find("self-intersecting") != std::string::npos || notes.find("parts intersect") != std::string::npos) {
      EXPECT_EQ(m.report.self_intersecting, std::optional<bool>(true));
    }
    if (notes.find("no self-isect") != std::string::npos) { EXPECT_EQ(m.report.self_intersecting, std::optional<bool>(false)); }
    if (notes.find("1 component") != std::string::npos) { EXPECT_EQ(m.report.objects, 1u); }
    ++checked;
  }
  EXPECT_GE(checked, 15u);
}

}  // namespace
}  // namespace hatch3d
