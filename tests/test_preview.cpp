// SPDX-License-Identifier: GPL-3.0-or-later
// Layer outline previews: the JSON summary agrees with the stack, the HTML page holds one SVG
// per layer, strokes take the grey of the sampled tone, files are written whole and the same
// every time.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "mesh/mesh.h"
#include "pipeline/pipeline.h"
#include "preview/outlines.h"
#include "slice/slice.h"
#include "test_paths.h"
#include "texture/texture.h"

namespace fs = std::filesystem;
using namespace hatch3d;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() / ("hatch3d_test_preview_" + std::string(info->name()));
  fs::remove_all(dir);
  return dir;
}

// A closed loop through `corners` (counter-clockwise for an outer loop), every segment in
// triangle 0 with UVs (u, 0.5), u running along the loop; `gap_at` makes that segment a gap.
slice::Loop make_loop(const std::vector<slice::Vec2>& corners, std::size_t gap_at = slice::kNone) {
  slice::Loop loop;
  const std::size_t n = corners.size();
  for (std::size_t i = 0; i < n; ++i) {
    slice::OutlinePoint p;
    p.xy = corners[i];
    loop.points.push_back(p);
    slice::OutlineSegment s;
    s.triangle = i == gap_at ? slice::kNone : 0;
    s.uv_begin = {double(i) / n, 0.5};
    s.uv_end = {double(i + 1) / n, 0.5};
    s.has_uv = true;
    loop.segments.push_back(s);
    const auto& q = corners[(i + 1) % n];
    loop.area += 0.5 * (p.xy[0] * q[1] - q[0] * p.xy[1]);
  }
  return loop;
}

// Two layers: a 10 mm square with a 2 mm square hole, then the square alone with one gap segment
// and an open outline that could not be closed.
slice::LayerStack hand_built_stack() {
  slice::LayerStack stack;
  slice::Layer a;
  a.index = 0;
  a.z_bottom = 0, a.z_top = 0.2, a.z = 0.1;
  a.loops.push_back(make_loop({{0, 0}, {10, 0}, {10, 10}, {0, 10}}));
  a.loops.push_back(make_loop({{4, 4}, {4, 6}, {6, 6}, {6, 4}}));  // clockwise: a hole
  a.polygons.push_back({0, {1}});
  slice::Layer b;
  b.index = 1;
  b.z_bottom = 0.2, b.z_top = 0.3, b.z = 0.25;
  b.loops.push_back(make_loop({{0, 0}, {10, 0}, {10, 10}, {0, 10}}, 2));
  b.loops.back().closed_gap = true;
  b.polygons.push_back({0, {}});
  b.skipped.push_back({7, 3.5});
  stack.layers = {a, b};
  stack.report.layers = 2;
  stack.report.loops = 3;
  stack.report.points = 12;
  stack.report.closed_gaps = 1;
  stack.report.skipped_open = 1;
  stack.report.diagnostics = {"layer 1: an open outline of 7 points skipped (gap 3.5 mm)"};
  stack.report.timings_s = {{"slicing", 0.123}};
  return stack;
}

// One textured triangle whose texture is a single black texel: every sampled tone is 0.
struct BlackTexture {
  mesh::TexturedMesh mesh;
  texture::MeshTones tones;
  BlackTexture() {
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh.triangles = {{0, 1, 2}};
    mesh.corner_uv = {{{{0, 0}, {1, 0}, {0, 1}}}};
    mesh.has_uv = {1};
    mesh.triangle_material = {0};
    mesh.triangle_part = {0};
    mesh.materials.resize(1);
    texture::ToneImage black;
    black.width = black.height = 1;
    black.tone = {0.0f};
    tones.material_images = {black};
    tones.material_tone = {1.0};
    tones.origin = {texture::ToneOrigin::texture};
  }
};

const preview::SegmentTone white = [](const slice::OutlineSegment&, double) { return 1.0; };

TEST(Preview, JsonAgreesWithTheStack) {
  const auto stack = hand_built_stack();
  preview::SummaryInfo info{"model.obj", {}, 123.0};
  info.settings.layer_height = 0.1;
  info.settings.first_layer_height = 0.2;
  const auto j = nlohmann::json::parse(preview::outlines_json(stack, {0, 2}, info));
  EXPECT_EQ(j["file"], "model.obj");
  EXPECT_DOUBLE_EQ(j["settings"]["first_layer_height_mm"].get<double>(), 0.2);
  EXPECT_EQ(j["layer_count"].get<int>(), 2);
  ASSERT_EQ(j["layers"].size(), 2u);
  const auto& l0 = j["layers"][0];
  EXPECT_EQ(l0["index"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(l0["z"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(l0["z_bottom"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(l0["z_top"].get<double>(), 0.2);
  EXPECT_EQ(l0["loops"].get<int>(), 2);
  EXPECT_EQ(l0["points"].get<int>(), 8);
  EXPECT_DOUBLE_EQ(l0["area_mm2"].get<double>(), 96.0);
  EXPECT_EQ(l0["polygons"].get<int>(), 1);
  EXPECT_EQ(l0["holes"].get<int>(), 1);
  EXPECT_TRUE(l0["skipped_open"].empty());
  const auto& l1 = j["layers"][1];
  EXPECT_EQ(l1["closed_gaps"].get<int>(), 1);
  ASSERT_EQ(l1["skipped_open"].size(), 1u);
  EXPECT_EQ(l1["skipped_open"][0]["points"].get<int>(), 7);
  EXPECT_DOUBLE_EQ(l1["skipped_open"][0]["gap_mm"].get<double>(), 3.5);
  const auto& t = j["totals"];
  EXPECT_EQ(t["layers"].get<int>(), 2);
  EXPECT_EQ(t["loops"].get<int>(), 3);
  EXPECT_EQ(t["points"].get<int>(), 12);
  EXPECT_EQ(t["holes"].get<int>(), 1);
  EXPECT_EQ(t["skipped_open"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(t["area_mm2"].get<double>(), 196.0);
  EXPECT_NEAR(t["volume_from_layers_mm3"].get<double>(), 96.0 * 0.2 + 100.0 * 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(t["mesh_volume_mm3"].get<double>(), 123.0);
  EXPECT_EQ(j["report"]["diagnostics"].size(), 1u);
  EXPECT_EQ(j["report"]["closed_gaps"].get<int>(), 1);
  EXPECT_FALSE(j["report"].contains("timings_s"));  // they would make runs differ
  // An open mesh has no volume: null, not 0.
  info.mesh_volume_mm3.reset();
  EXPECT_TRUE(nlohmann::json::parse(preview::outlines_json(stack, {0, 2}, info))["totals"]["mesh_volume_mm3"].is_null());
}

TEST(Preview, RangeSelectsLayers) {
  const auto stack = hand_built_stack();
  const auto j = nlohmann::json::parse(preview::outlines_json(stack, {1, 2}, {}));
  ASSERT_EQ(j["layers"].size(), 1u);
  EXPECT_EQ(j["layers"][0]["index"].get<int>(), 1);
  EXPECT_EQ(j["range"]["first"].get<int>(), 1);
  EXPECT_EQ(j["range"]["last"].get<int>(), 1);
  EXPECT_EQ(count(preview::outlines_html(stack, {1, 2}, white, "x"), "<svg"), 1u);
}

TEST(Preview, HtmlHasOneBalancedSvgPerLayerAndNothingExternal) {
  const auto stack = hand_built_stack();
  const std::string html = preview::outlines_html(stack, {0, 2}, white, "a <model> & more");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(count(html, "<svg"), 2u);
  EXPECT_EQ(count(html, "</svg>"), 2u);
  EXPECT_EQ(count(html, "<html"), count(html, "</html>"));
  EXPECT_EQ(count(html, "<script"), count(html, "</script>"));
  EXPECT_NE(html.find("type=\"range\""), std::string::npos);
  EXPECT_NE(html.find("a &lt;model&gt; &amp; more"), std::string::npos);
  EXPECT_EQ(html.find("<model>"), std::string::npos);
  for (const char* external : {"src=", "href=", "@import", "url("}) EXPECT_EQ(html.find(external), std::string::npos) << external;
  // Between <svg and </svg> tags the nesting never goes below 0 or above 1.
  int depth = 0;
  for (std::size_t at = 0; (at = html.find("svg", at)) != std::string::npos; ++at) {
    if (at >= 1 && html[at - 1] == '<') ++depth;
    if (at >= 2 && html.compare(at - 2, 2, "</") == 0) --depth;
    ASSERT_GE(depth, 0);
    ASSERT_LE(depth, 1);
  }
  EXPECT_EQ(depth, 0);
}

TEST(Preview, SvgIsInMillimetresWithYUp) {
  const auto stack = hand_built_stack();
  const auto frame = preview::picture_frame(stack, {0, 2});
  EXPECT_LT(frame.x_min, 0.0);
  EXPECT_GT(frame.x_max, 10.0);
  const std::string svg = preview::layer_svg(stack.layers[0], frame, white);
  EXPECT_NE(svg.find("10.000,-10.000"), std::string::npos) << svg;  // (10, 10) is drawn at y = -10
  EXPECT_NE(svg.find("4.000,-6.000"), std::string::npos);
  EXPECT_EQ(svg.find("-0.000"), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"outer\""), 1u);
  EXPECT_EQ(count(svg, "class=\"hole\""), 1u);
  // Holes are drawn thinner than outer loops.
  const auto width_of = [&svg](const std::string& cls) {
    const auto at = svg.find("class=\"" + cls + "\" stroke-width=\"");
    return std::stod(svg.substr(at + cls.size() + 23));
  };
  EXPECT_LT(width_of("hole"), width_of("outer"));
}

TEST(Preview, StrokesTakeTheSampledTone) {
  const auto stack = hand_built_stack();
  const BlackTexture black;
  const auto frame = preview::picture_frame(stack, {0, 2});
  const std::string dark = preview::layer_svg(stack.layers[0], frame, pipeline::outline_tone(black.mesh, black.tones));
  EXPECT_EQ(count(dark, "stroke=\"rgb(0,0,0)\""), 2u);  // one polyline per loop: one grey all round
  EXPECT_EQ(count(dark, "<polyline"), 2u);
  EXPECT_EQ(count(preview::layer_svg(stack.layers[0], frame, white), "stroke=\"rgb(255,255,255)\""), 2u);
  // A closed single-grey loop returns to its first point: 4 segments, 5 points.
  const auto at = dark.find("points=\"");
  const std::string points = dark.substr(at + 8, dark.find('"', at + 8) - at - 8);
  EXPECT_EQ(count(points, ",") , 5u) << points;
  // Tones that change along the loop split it; the gap segment is dashed red.
  const preview::SegmentTone by_u = [](const slice::OutlineSegment& s, double) { return s.uv_begin[0]; };
  const std::string varied = preview::layer_svg(stack.layers[1], frame, by_u);
  EXPECT_EQ(count(varied, "<polyline"), 4u);  // u = 0, 0.25, gap, 0.75
  EXPECT_EQ(count(varied, "stroke=\"rgb(255,0,0)\" stroke-dasharray"), 1u);
  EXPECT_NE(varied.find("stroke=\"rgb(0,0,0)\""), std::string::npos);
}

TEST(Preview, LongSegmentsAreSampledInPieces) {
  // Each side of the 10 mm square is black in its first half and white in its second: 8 runs,
  // each from a corner to a side's middle or back.
  const auto stack = hand_built_stack();
  const preview::SegmentTone halves = [](const slice::OutlineSegment&, double t) { return t < 0.5 ? 0.0 : 1.0; };
  const std::string svg = preview::layer_svg(stack.layers[0], preview::picture_frame(stack, {0, 1}), halves);
  const auto outer = svg.substr(0, svg.find("class=\"hole\""));
  EXPECT_EQ(count(outer, "<polyline"), 8u);
  // The change of grey falls on a piece boundary, within a piece (1/100 of the frame) of
  // the side's middle.
  const std::string first = "points=\"0.000,0.000 ";
  const auto at = outer.find(first);
  ASSERT_NE(at, std::string::npos) << outer;
  EXPECT_NEAR(std::stod(outer.substr(at + first.size())), 5.0, 0.2) << outer;
}

TEST(Preview, NearlyEqualGreysMerge) {
  slice::LayerStack stack;
  stack.layers.resize(1);
  std::vector<slice::Vec2> circle;
  for (int i = 0; i < 100; ++i) circle.push_back({std::cos(i * 0.0628318), std::sin(i * 0.0628318)});
  stack.layers[0].loops.push_back(make_loop(circle));
  // Tones differing by less than a grey step (and half black, half white): two polylines.
  const preview::SegmentTone two = [](const slice::OutlineSegment& s, double) {
    return s.uv_begin[0] < 0.5 ? 0.001 * s.uv_begin[0] : 1.0 - 0.001 * s.uv_begin[0];
  };
  const std::string svg = preview::layer_svg(stack.layers[0], preview::picture_frame(stack, {0, 1}), two);
  EXPECT_EQ(count(svg, "<polyline"), 2u);
}

TEST(Preview, WritesFilesWholeAndTheSameEveryTime) {
  const auto stack = hand_built_stack();
  const fs::path dir = temp_dir() / "nested" / "out";
  preview::WriteOptions options;
  options.svg_per_layer = true;
  preview::write_outlines(dir.string(), stack, {0, 2}, white, {"m.obj", {}, {}}, options);
  for (const char* name : {"outlines.json", "outlines.html", "layer_0000.svg", "layer_0001.svg"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / name)) << name;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 4);  // no temporaries left
  const std::string svg = slurp(dir / "layer_0001.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_EQ(slurp(dir / "outlines.json"), preview::outlines_json(stack, {0, 2}, {"m.obj", {}, {}}));
  const std::string html = slurp(dir / "outlines.html");
  preview::write_outlines(dir.string(), stack, {0, 2}, white, {"m.obj", {}, {}}, options);
  EXPECT_EQ(slurp(dir / "outlines.html"), html);
  fs::remove_all(temp_dir());
}

TEST(Preview, AFileInTheWayIsAnInputError) {
  const fs::path dir = temp_dir();
  fs::create_directories(dir);
  std::ofstream(dir / "file") << "x";
  EXPECT_THROW(preview::write_outlines((dir / "file").string(), hand_built_stack(), {0, 2}, white, {}), InputError);
  fs::remove_all(dir);
}

TEST(Preview, SlicedCube) {
  const std::string path = test::project_data("samples/cube/cube.obj");
  const auto m = mesh::load_mesh(path);
  const auto tones = texture::prepare_tones(m);
  slice::SliceOptions options;
  options.layer_height = 0.5;
  options.first_layer_height = 0.5;
  const auto stack = slice::slice_mesh(m, options);
  ASSERT_EQ(stack.layers.size(), 40u);
  preview::SummaryInfo info{path, options, m.report.volume_mm3};
  const auto j = nlohmann::json::parse(preview::outlines_json(stack, {0, stack.layers.size()}, info));
  ASSERT_EQ(j["layers"].size(), 40u);
  std::size_t points = 0;
  for (std::size_t i = 0; i < 40; ++i) {
    const auto& l = j["layers"][i];
    EXPECT_EQ(l["index"].get<std::size_t>(), stack.layers[i].index);
    EXPECT_EQ(l["loops"].get<std::size_t>(), stack.layers[i].loops.size());
    EXPECT_EQ(l["loops"].get<int>(), 1);
    EXPECT_EQ(l["holes"].get<int>(), 0);
    EXPECT_NEAR(l["area_mm2"].get<double>(), 400.0, 1e-9);
    points += l["points"].get<std::size_t>();
  }
  EXPECT_EQ(j["totals"]["points"].get<std::size_t>(), points);
  EXPECT_EQ(j["report"]["points"].get<std::size_t>(), stack.report.points);
  EXPECT_NEAR(j["totals"]["volume_from_layers_mm3"].get<double>(), 8000.0, 1e-6);
  EXPECT_NEAR(j["totals"]["mesh_volume_mm3"].get<double>(), 8000.0, 1e-6);
  const std::string html = preview::outlines_html(stack, {0, 40}, pipeline::outline_tone(m, tones), path);
  EXPECT_EQ(count(html, "<svg"), 40u);
  EXPECT_EQ(count(html, "</svg>"), 40u);
  // The black digits 1, 2 and the white digit 5 cross the middle layers: long face-wide
  // segments are sampled along their length, not once at their middle.
  const std::string middle = preview::layer_svg(stack.layers[20], preview::picture_frame(stack, {0, 40}),
                                                pipeline::outline_tone(m, tones));
  EXPECT_NE(middle.find("stroke=\"rgb(0,0,0)\""), std::string::npos) << middle;
  EXPECT_NE(middle.find("stroke=\"rgb(255,255,255)\""), std::string::npos) << middle;
  EXPECT_EQ(count(html, "stroke=\"rgb(255,0,0)\""), 0u);  // a closed cube has no gaps
}

}  // namespace
