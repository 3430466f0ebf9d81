// SPDX-License-Identifier: GPL-3.0-or-later
// Several models on one plate, stage by stage: arrange_parts keeps every pair of boxes apart by
// part_spacing and the group on the bed, centred; merge_meshes keeps each model's surface,
// neighbours and textures; placement_text reads back to options that load the same mesh bit for
// bit (what lets preview rebuild the plate a G-code was sliced from).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "mesh/mesh.h"
#include "obj_text.h"
#include "pipeline/pipeline.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

pipeline::PrintSetup setup_with(const std::vector<std::string>& overrides = {}) {
  return pipeline::print_setup(pipeline::read_settings("", overrides));
}

pipeline::PartBox centred_box(double w, double d) { return {{{-w / 2, -d / 2}, {w / 2, d / 2}}}; }

// The boxes after their moves.
std::vector<pipeline::PartBox> moved(const std::vector<pipeline::PartBox>& boxes, const std::vector<std::array<double, 2>>& moves) {
  std::vector<pipeline::PartBox> out = boxes;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (int c = 0; c < 2; ++c) out[i][c] = {boxes[i][c][0] + moves[i][0], boxes[i][c][1] + moves[i][1]};
  return out;
}

// The gap between two boxes: how far apart they are along the axis they are separated on
// (negative when they overlap).
double gap(const pipeline::PartBox& a, const pipeline::PartBox& b) {
  const double gx = std::max(b[0][0] - a[1][0], a[0][0] - b[1][0]);
  const double gy = std::max(b[0][1] - a[1][1], a[0][1] - b[1][1]);
  return std::max(gx, gy);
}

void expect_apart_on_bed_and_centred(const std::vector<pipeline::PartBox>& boxes, const pipeline::PrintSetup& setup,
                                     double spacing) {
  const auto moves = pipeline::arrange_parts(boxes, setup, "plate");
  ASSERT_EQ(moves.size(), boxes.size());
  const auto placed = moved(boxes, moves);
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (std::size_t i = 0; i < placed.size(); ++i) {
    for (std::size_t j = i + 1; j < placed.size(); ++j) EXPECT_GE(gap(placed[i], placed[j]), spacing - 1e-9) << i << " " << j;
    for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], placed[i][0][k]), hi[k] = std::max(hi[k], placed[i][1][k]);
  }
  // Centred where one model would stand (the layers' origin), and on the 220 x 220 mm bed.
  EXPECT_NEAR(lo[0] + hi[0], 0, 1e-9);
  EXPECT_NEAR(lo[1] + hi[1], 0, 1e-9);
  EXPECT_LE(hi[0] - lo[0], setup.printer.width);
  EXPECT_LE(hi[1] - lo[1], setup.printer.depth);
}

TEST(ArrangeParts, BoxesOfAnySizeStayApartByThePartSpacingOnTheBedAndCentred) {
  const pipeline::PrintSetup setup = setup_with();
  expect_apart_on_bed_and_centred({centred_box(20, 20), centred_box(30, 30)}, setup, 10);
  expect_apart_on_bed_and_centred({centred_box(80, 10), centred_box(10, 80), centred_box(40, 40), centred_box(5, 5)}, setup, 10);
  // Boxes not centred on the origin (as --no-place or odd files leave them): their own centres count.
  expect_apart_on_bed_and_centred({{{{5, 5}, {25, 45}}}, {{{-60, -3}, {-20, 7}}}}, setup, 10);
  std::vector<pipeline::PartBox> many(12, centred_box(25, 25));
  expect_apart_on_bed_and_centred(many, setup, 10);
  const pipeline::PrintSetup wide = setup_with({"part_spacing=30"});
  expect_apart_on_bed_and_centred({centred_box(20, 20), centred_box(30, 30), centred_box(10, 40)}, wide, 30);
}

// Four equal parts make a square, not a row: the bed's corners stay free for the prime tower.
TEST(ArrangeParts, EqualPartsFormASquareGroup) {
  const std::vector<pipeline::PartBox> boxes(4, centred_box(40, 40));
  const auto placed = moved(boxes, pipeline::arrange_parts(boxes, setup_with(), "plate"));
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const auto& b : placed)
    for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], b[0][k]), hi[k] = std::max(hi[k], b[1][k]);
  EXPECT_NEAR(hi[0] - lo[0], 90, 1e-9);
  EXPECT_NEAR(hi[1] - lo[1], 90, 1e-9);
}

TEST(ArrangeParts, PartsThatCannotFitSideBySideAreRefusedSayingWhatToDo) {
  const std::vector<pipeline::PartBox> boxes(5, centred_box(100, 100));
  try {
    pipeline::arrange_parts(boxes, setup_with(), "a.obj");
    FAIL() << "five 100 mm parts on a 220 mm bed were arranged";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("do not fit"), std::string::npos) << what;
    EXPECT_NE(what.find("part_spacing"), std::string::npos) << what;
  }
  // Two that fit with the usual gap but not with a gap the user asked for: the setting is named.
  try {
    pipeline::arrange_parts({centred_box(100, 100), centred_box(100, 100)}, setup_with({"part_spacing=100"}), "a.obj");
    FAIL() << "a 100 mm gap was kept on a 220 mm bed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("part_spacing=100"), std::string::npos) << e.what();
  }
}

const std::string kCube = std::string(HATCH3D_DATA_DIR) + "/samples/cube/cube.obj";
const std::string kSphere = std::string(HATCH3D_DATA_DIR) + "/samples/sphere/sphere.obj";

TEST(MergeMeshes, EachModelKeepsItsTrianglesNeighboursAndTextures) {
  mesh::LoadOptions moved_options;
  moved_options.plate_offset_mm = {40, -10};
  const mesh::TexturedMesh cube = mesh::load_mesh(kCube), sphere = mesh::load_mesh(kSphere, moved_options);
  const mesh::TexturedMesh merged = mesh::merge_meshes({cube, sphere});
  ASSERT_EQ(merged.triangle_count(), cube.triangle_count() + sphere.triangle_count());
  ASSERT_EQ(merged.vertex_count(), cube.vertex_count() + sphere.vertex_count());
  // The neighbours are the ones a fresh adjacency finds: no edge is shared between the models.
  EXPECT_EQ(mesh::opposite_corners(merged), merged.opposite_corner);
  EXPECT_EQ(merged.materials.size(), cube.materials.size() + sphere.materials.size());
  EXPECT_EQ(merged.textures.size(), cube.textures.size() + sphere.textures.size());
  const auto image_of = [](const mesh::TexturedMesh& m, std::size_t t) -> std::string {
    const int material = m.triangle_material[t];
    if (material < 0) return "";
    const int texture = m.materials[static_cast<std::size_t>(material)].texture;
    return texture < 0 ? "" : m.textures[static_cast<std::size_t>(texture)].path;
  };
  for (std::size_t t = 0; t < merged.triangle_count(); ++t) {
    const bool first = t < cube.triangle_count();
    const mesh::TexturedMesh& part = first ? cube : sphere;
    const std::size_t own = first ? t : t - cube.triangle_count();
    ASSERT_EQ(image_of(merged, t), image_of(part, own)) << t;
    for (int c = 0; c < 3; ++c) {
      ASSERT_EQ(merged.positions[merged.triangles[t][c]], part.positions[part.triangles[own][c]]) << t;
      ASSERT_EQ(merged.corner_uv[t][c], part.corner_uv[own][c]) << t;
    }
  }
  // The report joins the boxes and sums what it counts.
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(merged.report.bbox_mm[0][k], std::min(cube.report.bbox_mm[0][k], sphere.report.bbox_mm[0][k]));
    EXPECT_EQ(merged.report.bbox_mm[1][k], std::max(cube.report.bbox_mm[1][k], sphere.report.bbox_mm[1][k]));
  }
  EXPECT_EQ(merged.report.objects, cube.report.objects + sphere.report.objects);
  ASSERT_TRUE(merged.report.volume_mm3 && cube.report.volume_mm3 && sphere.report.volume_mm3);
  EXPECT_NEAR(*merged.report.volume_mm3, *cube.report.volume_mm3 + *sphere.report.volume_mm3, 1e-9 * *merged.report.volume_mm3);
  EXPECT_TRUE(merged.report.closed);
}

// The offset moves the model and its box by exactly that.
TEST(MergeMeshes, APlateOffsetMovesTheModelAndItsBox) {
  mesh::LoadOptions o;
  o.plate_offset_mm = {12.5, -7.25};
  const mesh::TexturedMesh here = mesh::load_mesh(kCube), there = mesh::load_mesh(kCube, o);
  ASSERT_EQ(here.vertex_count(), there.vertex_count());
  for (std::size_t v = 0; v < here.vertex_count(); ++v) {
    EXPECT_EQ(there.positions[v][0], here.positions[v][0] + 12.5);
    EXPECT_EQ(there.positions[v][1], here.positions[v][1] - 7.25);
    EXPECT_EQ(there.positions[v][2], here.positions[v][2]);
  }
  EXPECT_EQ(there.report.bbox_mm[0][0], here.report.bbox_mm[0][0] + 12.5);
}

TEST(PlacementText, ReadsBackToOptionsThatLoadTheSameMeshBitForBit) {
  mesh::LoadOptions o;
  o.unit = mesh::Unit::cm;
  o.up = mesh::UpAxis::neg_y;
  o.rotate_deg = {12.345, -90, 1.0 / 3};
  o.scale = 0.1 + 0.2;  // not a short decimal
  o.repair = false;
  o.plate_offset_mm = {-7.1, 1e-3 / 3};
  o.texture = std::string(HATCH3D_DATA_DIR) + "/samples/cube/cube.png";
  mesh::LoadOptions back;
  mesh::parse_placement(mesh::placement_text(o), back, "x.gcode");
  EXPECT_EQ(back.unit, o.unit);
  EXPECT_EQ(back.up, o.up);
  EXPECT_EQ(back.rotate_deg, o.rotate_deg);
  EXPECT_EQ(back.scale, o.scale);
  EXPECT_EQ(back.fit_mm, o.fit_mm);
  EXPECT_EQ(back.repair, o.repair);
  EXPECT_EQ(back.center, o.center);
  EXPECT_EQ(back.place_on_plate, o.place_on_plate);
  EXPECT_EQ(back.plate_offset_mm, o.plate_offset_mm);
  EXPECT_EQ(back.texture, o.texture);
  const mesh::TexturedMesh a = mesh::load_mesh(kCube, o), b = mesh::load_mesh(kCube, back);
  EXPECT_EQ(a.positions, b.positions);
  // Sizes given as --fit, and a texture path with spaces (the rest of the line).
  mesh::LoadOptions sized;
  sized.fit_mm = 42;
  sized.texture = "my textures/a b.png";
  mesh::LoadOptions sized_back;
  mesh::parse_placement(mesh::placement_text(sized), sized_back, "x.gcode");
  EXPECT_EQ(sized_back.fit_mm, 42);
  EXPECT_EQ(sized_back.texture, "my textures/a b.png");
}

TEST(PlacementText, ABrokenLineIsAnInputErrorNamingTheFile) {
  mesh::LoadOptions o;
  EXPECT_THROW(mesh::parse_placement("unit=mm rotate=1,2", o, "x.gcode"), InputError);
  EXPECT_THROW(mesh::parse_placement("colour=red", o, "x.gcode"), InputError);
  EXPECT_THROW(mesh::parse_placement("center=yes", o, "x.gcode"), InputError);
  try {
    mesh::parse_placement("scale=two", o, "x.gcode");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("x.gcode", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace hatch3d
