// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d slice-outlines as a user runs it: pictures and outlines.json in a folder, areas that
// match the model, one-line errors with exit code 2 and nothing written for bad settings.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "test_paths.h"

namespace fs = std::filesystem;

namespace hatch3d {
namespace {

using test::CliRun;
using test::quoted;
using test::slurp;

CliRun run(const std::string& args) { return test::run_cli(args); }

using test::count;
using test::out_dir;

const std::string can = test::project_data("samples/can/can.obj");

TEST(CliSlice, CanLayersHaveTheCrossSection) {
  const std::string dir = out_dir() + "/sub";
  const CliRun r = run("slice-outlines " + quoted(can) + " -o " + quoted(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir + "/outlines.json"));
  const std::size_t layers = j["layers"].size();
  EXPECT_EQ(j["layer_count"].get<std::size_t>(), layers);
  EXPECT_GE(layers, 399u);  // 40 mm at 0.1 mm
  EXPECT_LE(layers, 401u);
  const double section = M_PI * 16.5 * 16.5;
  for (std::size_t i = 1; i + 1 < layers; ++i) {
    const auto& l = j["layers"][i];
    EXPECT_EQ(l["index"].get<std::size_t>(), i);
    EXPECT_EQ(l["loops"].get<int>(), 1) << "layer " << i;
    EXPECT_NEAR(l["area_mm2"].get<double>(), section, 0.01 * section) << "layer " << i;
    EXPECT_GT(l["z_top"].get<double>(), l["z_bottom"].get<double>());
  }
  EXPECT_EQ(j["totals"]["skipped_open"].get<int>(), 0);
  const double volume = j["totals"]["volume_from_layers_mm3"].get<double>();
  EXPECT_NEAR(volume, j["totals"]["mesh_volume_mm3"].get<double>(), 0.01 * volume);
  const std::string html = slurp(dir + "/outlines.html");
  EXPECT_EQ(count(html, "<svg"), layers);
  EXPECT_EQ(count(html, "</svg>"), layers);
  EXPECT_LT(html.size(), 20u << 20) << "HTML larger than 20 MB";
  EXPECT_FALSE(fs::exists(dir + "/layer_0000.svg"));  // only with --svg
}

TEST(CliSlice, LayerRangeAndSvgFiles) {
  const std::string dir = out_dir();
  const CliRun r = run("slice-outlines -q --layers 10:12 --svg --layer-height 0.2 " + quoted(can) + " -o " + quoted(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(slurp(dir + "/outlines.json"));
  ASSERT_EQ(j["layers"].size(), 3u);
  EXPECT_EQ(j["layers"][0]["index"].get<int>(), 10);
  EXPECT_EQ(j["layers"][2]["index"].get<int>(), 12);
  EXPECT_NEAR(j["layers"][0]["z_top"].get<double>() - j["layers"][0]["z_bottom"].get<double>(), 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(j["settings"]["first_layer_height_mm"].get<double>(), 0.2);  // follows --layer-height
  std::size_t svgs = 0;
  for (const auto& e : fs::directory_iterator(dir)) svgs += e.path().extension() == ".svg" ? 1 : 0;
  EXPECT_EQ(svgs, 3u);
  for (const char* name : {"layer_0010.svg", "layer_0011.svg", "layer_0012.svg"}) {
    const std::string svg = slurp(dir + "/" + name);
    EXPECT_EQ(count(svg, "<svg"), 1u) << name;
    EXPECT_EQ(count(svg, "</svg>"), 1u) << name;
  }
}

TEST(CliSlice, OutputIsDeterministic) {
  const std::string a = out_dir("_a"), b = out_dir("_b");
  ASSERT_EQ(run("slice-outlines -q --layers 0:30 --svg " + quoted(can) + " -o " + quoted(a)).code, 0);
  ASSERT_EQ(run("slice-outlines -q --layers 0:30 --svg " + quoted(can) + " -o " + quoted(b)).code, 0);
  for (const char* name : {"outlines.json", "outlines.html", "layer_0000.svg", "layer_0030.svg"}) {
    EXPECT_EQ(slurp(a + "/" + name), slurp(b + "/" + name)) << name;
  }
}

TEST(CliSlice, BadSettingsGiveOneLineAndWriteNothing) {
  const struct {
    const char* args;
    const char* name;  // what the error line names, or "" for CLI11's own parse errors
  } cases[] = {
      {"--layer-height 0", "--layer-height"},       {"--layer-height -0.1", "--layer-height"},
      {"--layer-height 11", "--layer-height"},      {"--layer-height nan", "--layer-height"},
      {"--first-layer-height 0", "--first-layer-height"}, {"--first-layer-height 20", "--first-layer-height"},
      {"--plane-position 1.5", "--plane-position"}, {"--plane-position -0.1", "--plane-position"},
      {"--max-gap -1", "--max-gap"},                {"--layers 400:9999", "--layers"},
      {"--layers 5000", "--layers"},                {"--layers 3:2", "--layers"},
      {"--layers abc", "--layers"},                 {"--layers -1:3", "--layers"},
      {"--layer-height abc", ""},                   {"--scale -1", "--scale"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const std::string dir = out_dir();
    const CliRun r = run("slice-outlines " + std::string(c.args) + " " + quoted(can) + " -o " + quoted(dir));
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind(std::string("error: ") + c.name, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/outlines.json"));
  }
}

TEST(CliSlice, MissingInputsGiveExitCode2) {
  const std::string dir = out_dir();
  const CliRun no_out = run("slice-outlines " + quoted(can));
  EXPECT_EQ(no_out.code, 2);
  EXPECT_EQ(no_out.err.rfind("error: ", 0), 0u) << no_out.err;
  const CliRun no_mesh = run("slice-outlines /nonexistent.obj -o " + quoted(dir));
  EXPECT_EQ(no_mesh.code, 2);
  EXPECT_EQ(no_mesh.err.rfind("error: /nonexistent.obj: ", 0), 0u) << no_mesh.err;
  EXPECT_FALSE(fs::exists(dir));
  // A file where the folder should be.
  std::ofstream(dir) << "x";
  const CliRun file = run("slice-outlines -q " + quoted(can) + " -o " + quoted(dir));
  EXPECT_EQ(file.code, 2);
  EXPECT_EQ(file.err.rfind("error: " + dir + ": ", 0), 0u) << file.err;
  fs::remove(dir);
}

TEST(CliSlice, HelpListsTheCommand) {
  EXPECT_NE(run("--help").out.find("slice-outlines"), std::string::npos);
  const CliRun help = run("slice-outlines --help");
  EXPECT_EQ(help.code, 0);
  for (const char* option : {"--layer-height", "--first-layer-height", "--plane-position", "--max-gap", "--layers", "--svg", "--unit"}) {
    EXPECT_NE(help.out.find(option), std::string::npos) << option;
  }
}

}  // namespace
}  // namespace hatch3d

namespace hatch3d {
namespace {

// An open surface leaves an open outline on every layer it crosses: one warning says how many,
// on which layers and the widest gap (not one line per layer), and the report lists every one.
TEST(CliSlice, SkippedOutlinesAreOneWarningWithACountAndTheReportListsEach) {
  std::ostringstream obj;
  // A closed box 10 x 10 x 3 mm at x = -15 and, at x = +15, the same box without its +y side.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int box = 0; box < 2; ++box) {
    const double cx = box == 0 ? -15 : 15;
    for (int i = 0; i < 8; ++i)
      obj << "v " << cx + ((i & 1) ? 5 : -5) << " " << ((i & 2) ? 5 : -5) << " " << ((i & 4) ? 3 : 0) << "\n";
    for (int q = 0; q < 6; ++q) {
      if (box == 1 && q == 3) continue;  // the +y side
      obj << "f";
      for (int k = 0; k < 4; ++k) obj << " " << 8 * box + quads[q][k] + 1;
      obj << "\n";
    }
  }
  const std::string dir = test::out_dir("_skipped");
  std::filesystem::create_directories(dir);
  const std::string mesh = dir + "/half_open.obj", gcode = dir + "/half_open.gcode", report = dir + "/half_open.json";
  std::ofstream(mesh) << obj.str();
  const CliRun r = run("slice " + quoted(mesh) + " -o " + quoted(gcode) + " --report " + quoted(report) +
                       " --set layer_height=0.2 --set first_layer_height=0.2");
  ASSERT_EQ(r.code, 0) << r.err;
  std::size_t lines = 0;
  std::istringstream err(r.err);
  for (std::string line; std::getline(err, line);) lines += line.find("open outline") != std::string::npos;
  EXPECT_EQ(lines, 1u) << r.err;
  EXPECT_NE(r.err.find("15 open outlines skipped on 15 layers (0 to 14), the widest gap 10 mm"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(slurp(report));
  ASSERT_EQ(j["skipped_outlines"].size(), 15u);
  for (const auto& s : j["skipped_outlines"]) EXPECT_NEAR(s["gap_mm"].get<double>(), 10.0, 1e-9);
  EXPECT_EQ(j["warnings"].size(), 1u) << j["warnings"].dump();
}

}  // namespace
}  // namespace hatch3d
