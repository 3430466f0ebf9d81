// SPDX-License-Identifier: GPL-3.0-or-later
// OFF reader (src/mesh/import_off.cpp): header variants, comments, COFF vertex and face colours,
// a distinct reason for each malformed input, the fuzz findings that crashed CGAL's reader,
// and a real model against counts read independently from its file.
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "mesh/mesh.h"
#include "obj_text.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

using mesh::load_mesh;
using mesh::TexturedMesh;

// Positions as the file gives them (mm, Z up): no centring, no drop onto the plate.
mesh::LoadOptions as_in_file() {
  mesh::LoadOptions o;
  o.center = false;
  o.place_on_plate = false;
  return o;
}

TexturedMesh load_off(const std::string& name, const std::string& text) {
  return load_mesh(test::write_temp(name, text), as_in_file());
}

// The reason of the InputError loading `text` throws ("" if it loads).
std::string reason_of(const std::string& text) {
  try {
    load_off("bad.off", text);
  } catch (const InputError& e) {
    return e.reason();
  }
  return "";
}

// The colour of the vertex at `p` (positions are not reordered by welding here, but we do not rely
// on it).
mesh::Rgba color_at(const TexturedMesh& m, const mesh::Vec3& p) {
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    if (m.positions[v] == p) return m.vertex_colors.at(v);
  }
  ADD_FAILURE() << "no vertex at " << p[0] << " " << p[1] << " " << p[2];
  return {};
}

bool has_warning(const TexturedMesh& m, const std::string& part) {
  for (const std::string& w : m.report.warnings) {
    if (w.find(part) != std::string::npos) return true;
  }
  return false;
}

const std::string kTetraFaces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

// fuzz/findings/off_scan_color_overflow_1.bin minus its first byte (which picked ".off"): the
// heap-buffer-overflow read in CGAL 5.5's File_scanner_OFF::scan_color. Line 6 is a COFF vertex
// line whose second number runs into binary bytes.
const std::string kScanColorOverflow1(
    "#this is a comment\n# this is a second comment\nCOFF\n8 4 0\n\n-1 -1\xff\xff\xff\xce"
    "00. .0 0.0 #red\n0 -1 0 0.0 0.0 0.9        #blue\n1 -1 0 0.9 0 0#\x8e\x9a\x9b\xfa\n"
    "1 0 0 0     0 0.9   #ed\n\n5 1 3 4 5 7 0 0 0.9   \x00\x00\x00\x00#blue\n",
    192);

// fuzz/findings/off_scan_color_overflow_2.bin (58 kB: CGAL's plane.off with its lines shuffled
// and bytes mutated) reduced to its four malformed lines, each in an otherwise valid file:
// line 314, a colour running into 0x10 bytes; line 406, a COFF vertex with three numbers and no
// colour after coloured ones (CGAL then reads a colour past the end of its vector); line 520, a
// letter inside a number; line 1738, a byte 0xbe inside a face index.
const std::string kPlaneVertex = "-0.374972 0 -0.249956 192 192 192 255 \n";
std::string plane_like(const std::string& vertex3, const std::string& face = "3 0 1 2\n") {
  return "COFF\n4 2 0\n" + kPlaneVertex + "-0.249956 0 -0.249956 192 192 192 255 \n" +
         "-0.312464 0 -0.312464 192 192 192 255 \n" + vertex3 + face + "3 0 2 3\n";
}

TEST(MeshOff, FuzzFindingsOfCgalsScanColorAreRefusedWithTheirLine) {
  ASSERT_EQ(kScanColorOverflow1.size(), 192u);
  const std::string r1 = reason_of(kScanColorOverflow1);
  EXPECT_NE(r1.find("is not a number (line 6)"), std::string::npos) << r1;

  const std::string line314 = "0.312464 0 -0.625 192 192 192 25" + std::string(48, '\x10') + "\n";
  const std::string r314 = reason_of(plane_like(line314));
  EXPECT_NE(r314.find("colour component"), std::string::npos) << r314;
  EXPECT_NE(r314.find("(line 6)"), std::string::npos) << r314;

  const std::string r520 = reason_of(plane_like("0.124942q0 -0.312464 192 192 192 255 \n"));
  EXPECT_NE(r520.find("'0.124942q0' is not a number (line 6)"), std::string::npos) << r520;

  const std::string r1738 = reason_of(plane_like("0.3 0 0.3 192 192 192 255\n", "3 1 \xbe" "33 2\n"));
  EXPECT_NE(r1738.find("is not a vertex index"), std::string::npos) << r1738;
  EXPECT_NE(r1738.find("(line 7)"), std::string::npos) << r1738;

  // Line 406: a COFF vertex without a colour is valid; the others' colours are then dropped.
  const TexturedMesh m = load_off("406.off", plane_like("0.292 192 255 \n"));
  EXPECT_EQ(m.report.file_vertices, 4u);
  EXPECT_EQ(m.report.file_triangles, 2u);
  EXPECT_TRUE(m.vertex_colors.empty());
  EXPECT_TRUE(has_warning(m, "only 3 of 4 vertices have a colour")) << ::testing::PrintToString(m.report.warnings);
}

TEST(MeshOff, CoffVertexColoursAsBytesAndAsFractions) {
  // Bytes 0-255, fractions 0-1 (a decimal point or exponent, all within 0-1), RGBA (alpha
  // ignored), "192.0"-style integers above 1 read as bytes. Fractions truncate as CGAL did.
  const TexturedMesh m = load_off("coff.off",
                                  "COFF\n4 4 0\n"
                                  "0 0 0 255 0 0\n"
                                  "1 0 0 0.0 1.0 0.5\n"
                                  "0 1 0 0 0 255 128\n"
                                  "0 0 1 1e0 1.0 0.9 1\n" +
                                      kTetraFaces);
  ASSERT_EQ(m.vertex_colors.size(), 4u);
  EXPECT_EQ(color_at(m, {0, 0, 0}), (mesh::Rgba{1, 0, 0, 1}));
  EXPECT_EQ(color_at(m, {1, 0, 0}), (mesh::Rgba{0, 1, 127 / 255.0, 1}));
  EXPECT_EQ(color_at(m, {0, 1, 0}), (mesh::Rgba{0, 0, 1, 1}));
  EXPECT_EQ(color_at(m, {0, 0, 1}), (mesh::Rgba{1, 1, 229 / 255.0, 1}));
  EXPECT_TRUE(m.materials.empty());
  EXPECT_TRUE(m.report.warnings.empty()) << m.report.warnings.front();

  // "1 1 1" is bytes (all integers); "192.0 64.0 0.0" too (above 1).
  const TexturedMesh b = load_off("coff_bytes.off",
                                  "COFF 4 4\n0 0 0 1 1 1\n1 0 0 192.0 64.0 0.0\n0 1 0 0 0 0\n0 0 1 0 0 0\n" + kTetraFaces);
  EXPECT_EQ(color_at(b, {0, 0, 0}), (mesh::Rgba{1 / 255.0, 1 / 255.0, 1 / 255.0, 1}));
  EXPECT_EQ(color_at(b, {1, 0, 0}), (mesh::Rgba{192 / 255.0, 64 / 255.0, 0, 1}));
}

TEST(MeshOff, OutOfRangeColoursAreClampedWithAWarning) {
  // CGAL cast 1192 to unsigned char (undefined behaviour); we clamp and say so.
  const TexturedMesh m = load_off("clamp.off",
                                  "COFF\n4 4 0\n0 0 0 1192 -5 7\n1 0 0 1.5 -0.5 0.5\n0 1 0 0 0 0\n0 0 1 0 0 0\n" +
                                      kTetraFaces);
  EXPECT_EQ(color_at(m, {0, 0, 0}), (mesh::Rgba{1, 0, 7 / 255.0, 1}));
  EXPECT_EQ(color_at(m, {1, 0, 0}), (mesh::Rgba{1, 0, 127 / 255.0, 1}));
  EXPECT_TRUE(has_warning(m, "clamped 4 colour components")) << ::testing::PrintToString(m.report.warnings);
  EXPECT_TRUE(has_warning(m, "first on line 3")) << ::testing::PrintToString(m.report.warnings);
}

TEST(MeshOff, FaceColoursBecomeOneMaterialPerDistinctColour) {
  // A cube of six quads: four red (as bytes, as fractions, as RGBA), one blue, one with a
  // colour-map index (ignored, no material).
  const std::string off =
      "OFF\n8 6 12\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      "4 0 3 2 1 255 0 0\n"
      "4 4 5 6 7 1.0 0.0 0.0\n"
      "4 0 1 5 4 255 0 0 128\n"
      "4 2 3 7 6 0 0 255\n"
      "4 1 2 6 5 255 0 0 # red again\n"
      "4 3 0 4 7 7\n";
  const TexturedMesh m = load_off("faces.off", off);
  ASSERT_EQ(m.materials.size(), 2u);
  EXPECT_EQ(m.materials[0].name, "face colour 255 0 0");
  EXPECT_EQ(m.materials[0].base_color, (mesh::Rgba{1, 0, 0, 1}));
  EXPECT_EQ(m.materials[1].name, "face colour 0 0 255");
  EXPECT_EQ(m.materials[1].base_color, (mesh::Rgba{0, 0, 1, 1}));
  std::map<std::int32_t, int> triangles_of;
  for (std::int32_t mat : m.triangle_material) ++triangles_of[mat];
  EXPECT_EQ(triangles_of[0], 8);
  EXPECT_EQ(triangles_of[1], 2);
  EXPECT_EQ(triangles_of[-1], 2);
  EXPECT_TRUE(m.vertex_colors.empty());
  EXPECT_TRUE(m.report.closed);
  EXPECT_EQ(m.report.file_faces, 6u);
  EXPECT_EQ(m.report.file_triangles, 12u);
  EXPECT_TRUE(has_warning(m, "ignored 1 colour-map indices")) << ::testing::PrintToString(m.report.warnings);
}

TEST(MeshOff, CommentsBlankLinesAndHeaderVariantsReadAlike) {
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const TexturedMesh plain = load_off("plain.off", "OFF\n4 4 6\n" + vertices + kTetraFaces);
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"same_line.off", "OFF 4 4 6\n" + vertices + kTetraFaces},
      {"no_edges.off", "OFF\n4 4\n" + vertices + kTetraFaces},
      {"comments.off", "# made by hand\n\nOFF # keyword\n# counts next\n4 4 0 # V F E\n\n" + vertices +
                           "# faces\n\n3 0 2 1 # first\n3 0 1 3\n#\n3 0 3 2\n3 1 2 3#last\n# end"},
      {"crlf_bom.off", "\xEF\xBB\xBFOFF\r\n4 4 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n3 0 2 1\r\n3 0 1 3\r\n"
                       "3 0 3 2\r\n3 1 2 3\r\n"},
      {"tabs.off", "OFF\n4\t4\t0\n0\t0 0\n+1 0 0\n0 1.0e0 0\n0 0 1\n" + kTetraFaces},
      {"noff.off", "NOFF\n4 4 0\n0 0 0 0 0 -1\n1 0 0 1 0 0\n0 1 0 0 1 0\n0 0 1 0 0 1\n" + kTetraFaces},
      {"stoff.off", "STOFF\n4 4 0\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n0 0 1 1 1\n" + kTetraFaces},
      {"stcnoff.off", "STCNOFF\n4 4 0\n0 0 0 0 0 -1 0.5 0.5 0.5 0 0\n1 0 0 1 0 0 0.5 0.5 0.5 1 0\n"
                      "0 1 0 0 1 0 0.5 0.5 0.5 0 1\n0 0 1 0 0 1 0.5 0.5 0.5 1 1\n" + kTetraFaces},
      {"trailing.off", "OFF\n4 4 0\n" + vertices + kTetraFaces + "anything after the faces is ignored\n"},
  };
  for (const auto& [name, text] : variants) {
    SCOPED_TRACE(name);
    const TexturedMesh m = load_off(name, text);
    EXPECT_EQ(m.positions, plain.positions);
    EXPECT_EQ(m.triangles, plain.triangles);
    EXPECT_EQ(m.report.file_faces, 4u);
    EXPECT_TRUE(m.report.closed);
    EXPECT_TRUE(m.report.outward);
    EXPECT_TRUE(m.report.warnings.empty()) << m.report.warnings.front();
    if (name == "stcnoff.off") {
      ASSERT_EQ(m.vertex_colors.size(), 4u);
      EXPECT_EQ(m.vertex_colors[0], (mesh::Rgba{127 / 255.0, 127 / 255.0, 127 / 255.0, 1}));
    } else {
      EXPECT_TRUE(m.vertex_colors.empty());
    }
  }
}

TEST(MeshOff, FacesWithFewerThanThreeCornersAreSkippedWithAWarning) {
  const TexturedMesh m =
      load_off("short.off", "OFF\n5 6 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n5 5 5\n" + kTetraFaces + "2 0 4\n0\n");
  EXPECT_EQ(m.report.file_faces, 6u);
  EXPECT_EQ(m.report.file_triangles, 4u);
  EXPECT_TRUE(m.report.closed);
  EXPECT_TRUE(has_warning(m, "OFF: skipped 2 faces with fewer than three corners"))
      << ::testing::PrintToString(m.report.warnings);
  EXPECT_EQ(reason_of("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n1 2\n"), "no faces (every face has fewer than three corners)");
}

TEST(MeshOff, MalformedFilesEachGetTheirOwnReason) {
  const std::string v3 = "0 0 0\n1 0 0\n0 1 0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"# only a comment\n\n", "no OFF header"},
      {"3 1 0\n" + v3 + "3 0 1 2\n", "no OFF header keyword"},
      {"PLY\n3 1 0\n" + v3 + "3 0 1 2\n", "not an OFF file"},
      {"SKEL\n3 1\n" + v3, "SKEL files"},
      {"XCOFF\n3 1 0\n" + v3 + "3 0 1 2\n", "unknown OFF header keyword"},
      {"4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n", "4OFF is not supported"},
      {"nOFF\n3\n3 1 0\n" + v3 + "3 0 1 2\n", "nOFF is not supported"},
      {"OFF BINARY\n" + std::string("\0\0\0\3\0\0\0\1\0\0\0\0", 12), "binary OFF"},
      {"OFF\n", "the file ends before the counts line"},
      {"OFF\n3\n" + v3 + "3 0 1 2\n", "the counts line should be"},
      {"OFF\n-3 1 0\n" + v3 + "3 0 1 2\n", "the vertex count '-3'"},
      {"OFF\n3 x 0\n" + v3 + "3 0 1 2\n", "the face count 'x'"},
      {"OFF\n3 1 1.5\n" + v3 + "3 0 1 2\n", "the edge count '1.5'"},
      {"OFF\n1000 1 0\n" + v3 + "3 0 1 2\n", "the header declares 1000 vertices"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n", "the file ends after 2 of the 3 vertices"},
      {"OFF\n3 2 0\n" + v3 + "3 0 1 2\n", "the file ends after 1 of the 2 faces"},
      {"OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", "vertex 1 has 2 numbers, fewer than the 3 of x y z (line 4)"},
      {"NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0\n0 1 0 0 0 1\n3 0 1 2\n", "fewer than the 6 of x y z nx ny nz (line 4)"},
      {"OFF\n3 1 0\n0 0 0\n1 0 zero\n0 1 0\n3 0 1 2\n", "vertex 1: 'zero' is not a number (line 4)"},
      {"COFF\n3 1 0\n0 0 0 1 1\n1 0 0 1 1 1\n0 1 0 1 1 1\n3 0 1 2\n", "vertex 0 has 2 colour numbers"},
      {"COFF\n3 1 0\n0 0 0 1 1 nan\n1 0 0 1 1 1\n0 1 0 1 1 1\n3 0 1 2\n", "colour component 'nan' is not a finite number"},
      {"COFF\n3 1 0\n0 0 0 1 1 red\n1 0 0 1 1 1\n0 1 0 1 1 1\n3 0 1 2\n", "colour component 'red' is not a number"},
      {"OFF\n3 1 0\n" + v3 + "three 0 1 2\n", "face 0: the corner count 'three'"},
      {"OFF\n3 1 0\n" + v3 + "4294967299 0 1 2\n", "face 0 declares 4294967299 corners but lists 3 numbers (line 6)"},
      {"OFF\n3 1 0\n" + v3 + "3 0 1 -2\n", "face 0: corner '-2' is not a vertex index"},
      {"OFF\n3 1 0\n" + v3 + "3 0 1 3\n", "face 0 refers to vertex 3 but the file has 3 vertices (indices from 0) (line 6)"},
      {"OFF\n3 1 0\n" + v3 + "3 0 1 2 0.5 0.5\n", "face 0 has 2 numbers after its 3 corners"},
  };
  std::set<std::string> reasons;
  for (const auto& [text, expected] : cases) {
    SCOPED_TRACE(expected);
    const std::string reason = reason_of(text);
    EXPECT_NE(reason.find(expected), std::string::npos) << reason;
    EXPECT_EQ(reason.find('\n'), std::string::npos) << reason;
    reasons.insert(reason);
  }
  EXPECT_EQ(reasons.size(), cases.size());
}

TEST(MeshOff, NonFiniteCoordinatesAreRefused) {
  // Refused by load_mesh after the import (require_finite_positions), not by the reader.
  for (const std::string bad : {"nan", "inf", "-inf", "1e999", "-1e400"}) {
    SCOPED_TRACE(bad);
    const std::string reason = reason_of("OFF\n3 1 0\n0 0 0\n1 0 " + bad + "\n0 1 0\n3 0 1 2\n");
    EXPECT_EQ(reason, std::string("vertex 1 has a coordinate that is ") + (bad == "nan" ? "NaN" : "infinite"));
  }
  // Below double's range is zero (or a denormal), not an error.
  const TexturedMesh tiny = load_off("tiny.off", "OFF\n3 1 0\n0 0 0\n1 0 1e-400\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(tiny.report.file_triangles, 1u);
}

// A real model: vertex and face counts from its header, triangles as the sum of n - 2 over
// its face lines, read here with plain stream extraction.
TEST(MeshOff, FemurMatchesTheCountsOfItsFile) {
  const std::string path = test::shared_data("geometry/femur.off");
  HATCH3D_REQUIRE_SHARED(path);
  std::ifstream in(path);
  std::string magic;
  std::size_t v = 0, f = 0, e = 0;
  in >> magic >> v >> f >> e;
  ASSERT_EQ(magic, "OFF");
  double x = 0;
  for (std::size_t i = 0; i < 3 * v; ++i) in >> x;
  std::size_t triangles = 0, faces = 0;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::size_t n = 0;
    if (!(s >> n)) continue;
    ++faces;
    triangles += n - 2;
  }
  ASSERT_EQ(faces, f);
  const TexturedMesh m = load_mesh(path);
  EXPECT_EQ(m.report.format, "off");
  EXPECT_EQ(m.report.file_vertices, v);
  EXPECT_EQ(m.report.file_faces, f);
  EXPECT_EQ(m.report.file_triangles, triangles);
  EXPECT_EQ(m.triangle_count(), triangles);
  EXPECT_TRUE(m.report.warnings.empty()) << m.report.warnings.front();
  EXPECT_TRUE(m.vertex_colors.empty());
  EXPECT_TRUE(m.materials.empty());
}

}  // namespace
}  // namespace hatch3d
