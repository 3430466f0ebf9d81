// SPDX-License-Identifier: GPL-3.0-or-later
// The hatch3d binary as a user runs it: JSON on stdout, one-line errors with exit code 2.
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "obj_text.h"
#include "cli_run.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

using test::CliRun;
using test::quoted;
using test::slurp;

CliRun run(const std::string& args) { return test::run_cli(args); }

TEST(Cli, InfoPrintsTheFieldsUsersNeed) {
  const std::string path = test::project_data("samples/can/can.obj");
  const CliRun r = run("info " + quoted(path));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"vertices", "faces", "objects", "materials", "textures", "uv_faces", "vertex_colors", "closed",
                          "manifold", "self_intersecting", "degenerate_faces", "volume_mm3", "bbox_mm", "repairs"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  const auto counts = test::count_obj(path);
  EXPECT_EQ(j["faces"].get<std::size_t>(), counts.triangles);
  EXPECT_EQ(j["vertices"].get<std::size_t>(), counts.used_positions);
  EXPECT_EQ(j["uv_faces"].get<std::size_t>(), counts.uv_triangles);
  ASSERT_EQ(j["textures"].size(), 1u);
  EXPECT_EQ(j["textures"][0]["width"].get<int>(), 448);
  EXPECT_EQ(j["textures"][0]["height"].get<int>(), 172);
  EXPECT_TRUE(j["closed"].get<bool>());
  EXPECT_FALSE(j["self_intersecting"].get<bool>());
  EXPECT_DOUBLE_EQ(j["bbox_mm"]["min"][2].get<double>(), 0.0);
}

TEST(Cli, InfoOptionsChangeUnitsAndAxes) {
  const std::string path = test::project_data("samples/cube/cube.obj");
  const CliRun r = run("info --unit cm --up y --no-center " + quoted(path));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["bbox_mm"]["size"][0].get<double>(), 200.0);
  EXPECT_EQ(j["placement"]["file_up"], "y");
}

// The orientation and size options every command that reads a mesh takes: --up with any signed
// axis, --rotate X,Y,Z, --fit and --height (a model from a modeller or a scan, the right way up
// and the right size without working out a scale); what they did is in info's placement.
TEST(Cli, OrientationAndSizeOptions) {
  const std::string path = test::project_data("samples/can/can.obj");
  const CliRun plain = run("info " + quoted(path));
  ASSERT_EQ(plain.code, 0) << plain.err;
  const auto p = nlohmann::json::parse(plain.out)["bbox_mm"]["size"];
  const CliRun turned = run("info --up -x --rotate 0,0,90 --height 30 " + quoted(path));
  ASSERT_EQ(turned.code, 0) << turned.err;
  const auto j = nlohmann::json::parse(turned.out);
  EXPECT_NEAR(j["bbox_mm"]["size"][2].get<double>(), 30.0, 1e-9);
  EXPECT_EQ(j["placement"]["file_up"], "-x");
  EXPECT_EQ(j["placement"]["rotate_deg"][2].get<double>(), 90.0);
  // -x up, then a quarter turn about z: the file's x is the height, its z runs along x, its y along y.
  const double k = 30.0 / p[0].get<double>();
  EXPECT_NEAR(j["bbox_mm"]["size"][0].get<double>(), k * p[1].get<double>(), 1e-9);
  EXPECT_NEAR(j["bbox_mm"]["size"][1].get<double>(), k * p[2].get<double>(), 1e-9);
  const CliRun fit = run("slice -q --fit 25 " + quoted(path) + " -o " + quoted(test::out_dir("_fit") + ".gcode") +
                         " --report " + quoted(test::out_dir("_fit") + ".json"));
  ASSERT_EQ(fit.code, 0) << fit.err;
  // A model smaller than three layers prints, with a warning saying so and what to do.
  const CliRun tiny = run("slice --height 0.25 " + quoted(test::project_data("samples/cube/cube.obj")) + " -o " +
                          quoted(test::out_dir("_tiny") + ".gcode"));
  EXPECT_EQ(tiny.code, 0) << tiny.err;
  EXPECT_NE(tiny.err.find("the model is only 0.25 mm tall, under three 0.1 mm layers"), std::string::npos) << tiny.err;
  EXPECT_NE(tiny.err.find("--fit or --height"), std::string::npos) << tiny.err;
  // Refused with the option named, nothing done: two sizes, a malformed turn, an unknown axis.
  for (const auto& [args, option] : std::vector<std::pair<std::string, std::string>>{
           {"--fit 50 --scale 2", "--fit"}, {"--fit 50 --height 20", "--fit"}, {"--height -3", "--height"},
           {"--rotate 1,2", "--rotate"}, {"--rotate 1,2,x", "--rotate"}, {"--rotate 1,2,3,4", "--rotate"}, {"--up w", "--up"}}) {
    const CliRun r = run("info " + args + " " + quoted(path));
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err.rfind("error: " + option + ": ", 0), 0u) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
}

// A mesh with UVs and no image to read (an OBJ without its MTL): a warning that says so and what
// to do; --texture IMG gives every such face the image; a missing image or a mesh without UVs is
// refused, naming --texture.
TEST(Cli, UvsWithoutAnImageWarnAndTextureGivesOne) {
  const std::string obj = test::write_temp("uv_only.obj",
                                           "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                           "f 1/1 3/3 2/2\nf 1/1 2/2 4/3\nf 2/2 3/3 4/1\nf 3/3 1/1 4/2\n");
  const CliRun bare = run("info " + quoted(obj));
  ASSERT_EQ(bare.code, 0) << bare.err;
  EXPECT_NE(bare.err.find("4 of 4 faces have UVs but no material or image to read"), std::string::npos) << bare.err;
  EXPECT_NE(bare.err.find("--texture IMG"), std::string::npos) << bare.err;
  EXPECT_EQ(nlohmann::json::parse(bare.out)["tone_from"]["default_grey"].get<int>(), 4);
  const std::string png = test::project_data("samples/cube/cube.png");
  const CliRun given = run("info --texture " + quoted(png) + " " + quoted(obj));
  ASSERT_EQ(given.code, 0) << given.err;
  EXPECT_EQ(given.err, "");
  EXPECT_EQ(nlohmann::json::parse(given.out)["tone_from"]["texture"].get<int>(), 4);
  const CliRun missing = run("info --texture /nonexistent.png " + quoted(obj));
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(missing.err.rfind("error: --texture: /nonexistent.png: no such file", 0), 0u) << missing.err;
  const std::string no_uv = test::write_temp("no_uv.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n");
  const CliRun nothing = run("info --texture " + quoted(png) + " " + quoted(no_uv));
  EXPECT_EQ(nothing.code, 2);
  EXPECT_EQ(nothing.err.rfind("error: --texture: the mesh has no UVs", 0), 0u) << nothing.err;
}

TEST(Cli, MissingTextureIsAWarningNotAFailure) {
  const std::string obj = test::write_temp("notex.obj", "mtllib notex.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl a\nf 1/1 2/1 3/1\n");
  test::write_temp("notex.mtl", "newmtl a\nKd 0.2 0.2 0.2\nmap_Kd missing.png\n");
  const CliRun r = run("info " + quoted(obj));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning:"), std::string::npos);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["tone_from"]["base_color"].get<int>(), 1);
  EXPECT_FALSE(j["textures"][0]["loaded"].get<bool>());
  // And --quiet silences it.
  EXPECT_EQ(run("info -q " + quoted(obj)).err, "");
}

TEST(Cli, UnreadableImageIsAWarning) {
  const std::string obj = test::write_temp("badimg.obj", "mtllib badimg.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl a\nf 1/1 2/1 3/1\n");
  test::write_temp("badimg.mtl", "newmtl a\nmap_Kd fake.png\n");
  test::write_temp("fake.png", "this is not a png");
  const CliRun r = run("info " + quoted(obj));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("fake.png"), std::string::npos);
  // A truncated PNG: one warning line (libpng's own message does not leak to stderr).
  std::ifstream in(test::project_data("samples/can/label.png"), std::ios::binary);
  std::string bytes(300, '\0');
  in.read(bytes.data(), 300);
  test::write_temp("fake.png", bytes);
  const CliRun t = run("info " + quoted(obj));
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_EQ(std::count(t.err.begin(), t.err.end(), '\n'), 1) << t.err;
  EXPECT_EQ(t.err.rfind("warning: ", 0), 0u) << t.err;
}

// The shared libraries the binary links, as ldd lists them.
std::string linked_libraries() {
  FILE* ldd = ::popen(("ldd " + quoted(HATCH3D_CLI) + " 2>&1").c_str(), "r");
  if (!ldd) return {};
  std::string libraries;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, ldd)) libraries += buffer;
  ::pclose(ldd);
  return libraries;
}

// PNG and JPEG are decoded without OpenImageIO, which would cost every run about 120 MB; the
// other formats still load, through the OpenImageIO plugin.
TEST(Cli, OpenImageIOIsLoadedOnlyForTheFormatsThatNeedIt) {
  const std::string libraries = linked_libraries();
  ASSERT_NE(libraries.find("libc.so"), std::string::npos) << libraries;
  EXPECT_EQ(libraries.find("OpenImageIO"), std::string::npos) << libraries;

  // A 2 x 1 grey TGA (type 3, top-left origin), black and white.
  const std::string tga{0, 0, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 1, 0, 8, 0x20, 0, char(0xFF)};
  test::write_temp("twotone.tga", tga);
  const std::string obj = test::write_temp("tgatex.obj", "mtllib tgatex.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl a\nf 1/1 2/1 3/1\n");
  test::write_temp("tgatex.mtl", "newmtl a\nmap_Kd twotone.tga\n");
  const CliRun r = run("info " + quoted(obj));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["textures"][0]["loaded"].get<bool>()) << r.out;
  EXPECT_EQ(j["textures"][0]["width"].get<int>(), 2) << r.out;
  EXPECT_EQ(j["tone_from"]["texture"].get<int>(), 1) << r.out;
}

// assimp, with the draco and minizip it links, is a plugin too (3.6 MB of every run's resident
// set at start-up): OBJ and OFF never load it, and an STL still loads, through the plugin.
TEST(Cli, AssimpIsLoadedOnlyForTheFormatsThatNeedIt) {
  const std::string libraries = linked_libraries();
  ASSERT_NE(libraries.find("libc.so"), std::string::npos) << libraries;
  EXPECT_EQ(libraries.find("libassimp"), std::string::npos) << libraries;
  EXPECT_EQ(libraries.find("libdraco"), std::string::npos) << libraries;
  const std::string stl = test::write_temp("plugin_triangle.stl", "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n"
                                           "   vertex 10 0 0\n   vertex 0 10 0\n  endloop\n endfacet\nendsolid t\n");
  const CliRun r = run("info " + quoted(stl));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "stl") << r.out;
  EXPECT_EQ(j["faces"].get<std::size_t>(), 1u) << r.out;
}

TEST(Cli, BadInputsGiveOneLineAndExitCode2) {
  const std::string nan_obj = test::write_temp("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string bad_range = test::write_temp("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  const std::string empty = test::write_temp("empty.ply", "");
  for (const std::string& path : {std::string("/nonexistent.obj"), ::testing::TempDir(), nan_obj, bad_range, empty}) {
    SCOPED_TRACE(path);
    const CliRun r = run("info " + quoted(path));
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("error: " + path + ": ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(Cli, AbsurdSettingsGiveExitCode2) {
  const std::string path = quoted(test::project_data("samples/cube/cube.obj"));
  for (const char* args : {"--scale -3", "--scale abc", "--unit furlong", "--up w", "--up +-x", "--tone-source hue",
                                  "--default-grey 7", "--no-such-option"}) {
    SCOPED_TRACE(args);
    const CliRun r = run(std::string("info ") + args + " " + path);
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  }
}

TEST(Cli, HelpAndVersion) {
  const CliRun help = run("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("info"), std::string::npos);
  const CliRun info_help = run("info --help");
  EXPECT_EQ(info_help.code, 0);
  EXPECT_NE(info_help.out.find("--unit"), std::string::npos);
  EXPECT_EQ(run("--version").code, 0);
  EXPECT_EQ(run("").code, 2);  // a command is required
}

TEST(Cli, OutputIsDeterministic) {
  const std::string path = quoted(test::project_data("samples/sphere/sphere.obj"));
  EXPECT_EQ(run("info " + path).out, run("info " + path).out);
}

}  // namespace
}  // namespace hatch3d
