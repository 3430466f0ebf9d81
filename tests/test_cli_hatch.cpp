// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d hatch-outlines as a user runs it, on the plaque sample (35 x 35 x 5 mm standing
// upright, the camera image on its front face): hatched.json and pictures in a folder, colours
// by layer parity, offsets within eq. 1's bounds C +- a on the vertical faces, resolved areas
// between the section offset by C - a and by C + a, one-line errors with exit code 2 and no
// hatched.json for bad settings, the same bytes every run.
#include <array>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "obj_text.h"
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

const std::string plaque = test::project_data("samples/plaque/plaque.obj");

// The plaque's section: 35 x 5 mm, perimeter 80 mm.
constexpr double kSection = 35.0 * 5.0, kPerimeter = 80.0;
constexpr double kC = 0.1, kA = 0.08;  // the defaults: static offset, amplitude

// Offset everywhere by at least d (bevelled corners lose at most the corner squares): at least
// the section plus a strip of width d along its perimeter.
double least_area(double d) { return kSection + kPerimeter * d; }
// Offset everywhere by at most d: at most the section grown by d on every side.
double most_area(double d) { return (35.0 + 2 * d) * (5.0 + 2 * d); }

nlohmann::json hatch_json(const std::string& dir) { return nlohmann::json::parse(slurp(dir + "/hatched.json")); }

// Layers 170 to 181: the middle of the camera image, dark coat and light sky on the front face.
TEST(CliHatch, PlaqueOffsetsAndAreasStayInTheirBounds) {
  const std::string dir = out_dir() + "/sub";
  const CliRun r = run("hatch-outlines -q --layers 170:181 " + quoted(plaque) + " -o " + quoted(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = hatch_json(dir);
  EXPECT_EQ(j["layer_count"].get<std::size_t>(), 350u);  // 35 mm at 0.1 mm
  EXPECT_EQ(j["range"]["first"].get<int>(), 170);
  EXPECT_EQ(j["range"]["last"].get<int>(), 181);
  ASSERT_EQ(j["layers"].size(), 12u);
  double lo = 1, hi = 0;
  std::size_t samples = 0;
  for (std::size_t k = 0; k < j["layers"].size(); ++k) {
    const auto& l = j["layers"][k];
    SCOPED_TRACE("layer " + std::to_string(170 + k));
    EXPECT_EQ(l["index"].get<std::size_t>(), 170 + k);
    EXPECT_EQ(l["colour"].get<std::string>(), k % 2 == 0 ? "black" : "white");  // 170 is even
    EXPECT_NEAR(l["z"].get<double>(), 0.1 * double(170 + k) + 0.05, 1e-9);
    const double min = l["min_offset_mm"].get<double>(), max = l["max_offset_mm"].get<double>();
    EXPECT_GE(min, kC - kA - 1e-9);
    EXPECT_LE(max, kC + kA + 1e-9);
    EXPECT_LE(min, max);
    lo = std::min(lo, min);
    hi = std::max(hi, max);
    EXPECT_GT(l["samples"].get<std::size_t>(), 700u);  // 80 mm every 0.1 mm
    samples += l["samples"].get<std::size_t>();
    EXPECT_EQ(l["collapsed_loops"].get<int>(), 0);
    EXPECT_EQ(l["displaced_loops"].get<int>(), 1);
    EXPECT_EQ(l["regions"].get<int>(), 1);
    EXPECT_EQ(l["holes"].get<int>(), 0);
    EXPECT_NEAR(l["slice_area_mm2"].get<double>(), kSection, 1e-6);
    const double area = l["area_mm2"].get<double>();
    EXPECT_GT(area, least_area(kC - kA) - 1e-6);
    EXPECT_LT(area, most_area(kC + kA) + 1e-6);
  }
  EXPECT_LT(lo, 0.05);  // the image has dark and light parts: the offsets use their range
  EXPECT_GT(hi, 0.15);
  EXPECT_EQ(j["totals"]["layers"].get<std::size_t>(), 12u);
  EXPECT_EQ(j["totals"]["black_layers"].get<std::size_t>(), 6u);
  EXPECT_EQ(j["totals"]["samples"].get<std::size_t>(), samples);
  EXPECT_DOUBLE_EQ(j["totals"]["min_offset_mm"].get<double>(), lo);
  EXPECT_DOUBLE_EQ(j["totals"]["max_offset_mm"].get<double>(), hi);
  const std::string html = slurp(dir + "/hatched.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(count(html, "<svg"), 12u);
  EXPECT_EQ(count(html, "</svg>"), 12u);
  EXPECT_EQ(count(html, "data-index=\"170\""), 1u);
  EXPECT_EQ(count(html, "class=\"regions\" fill=\"rgb(0,0,0)\""), 6u);
  EXPECT_EQ(count(html, "class=\"regions\" fill=\"rgb(255,255,255)\""), 6u);
  for (const char* external : {"src=", "href=", "@import", "url("}) EXPECT_EQ(html.find(external), std::string::npos) << external;
  EXPECT_FALSE(fs::exists(dir + "/hatched_0170.svg"));  // only with --svg
}

// Every layer of the plaque, the first one black: the bounds hold from the plate to the top.
TEST(CliHatch, EveryPlaqueLayerFromTheFirstOneBlack) {
  const std::string dir = out_dir();
  const CliRun r = run("hatch-outlines -q " + quoted(plaque) + " -o " + quoted(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = hatch_json(dir);
  ASSERT_EQ(j["layers"].size(), 350u);
  for (std::size_t i = 0; i < 350; ++i) {
    const auto& l = j["layers"][i];
    SCOPED_TRACE("layer " + std::to_string(i));
    EXPECT_EQ(l["colour"].get<std::string>(), i % 2 == 0 ? "black" : "white");
    EXPECT_GE(l["min_offset_mm"].get<double>(), kC - kA - 1e-9);
    EXPECT_LE(l["max_offset_mm"].get<double>(), kC + kA + 1e-9);
    EXPECT_GT(l["area_mm2"].get<double>(), least_area(kC - kA) - 1e-6);
    EXPECT_LT(l["area_mm2"].get<double>(), most_area(kC + kA) + 1e-6);
  }
  EXPECT_EQ(j["totals"]["empty_layers"].get<int>(), 0);
  EXPECT_EQ(j["totals"]["regions"].get<int>(), 350);
}

TEST(CliHatch, WhiteFirstFlipsTheColours) {
  const std::string dir = out_dir();
  const CliRun r = run("hatch-outlines -q --white-first --layers 170:173 --svg " + quoted(plaque) + " -o " + quoted(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = hatch_json(dir);
  ASSERT_EQ(j["layers"].size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(j["layers"][k]["colour"].get<std::string>(), k % 2 == 0 ? "white" : "black") << k;
  }
  EXPECT_EQ(j["settings"]["even_layers"].get<std::string>(), "white");
  // The offsets' sign follows the colour: a layer's offsets differ from those it had black.
  const std::string black_dir = out_dir("_black");
  ASSERT_EQ(run("hatch-outlines -q --layers 170:173 " + quoted(plaque) + " -o " + quoted(black_dir)).code, 0);
  const auto b = hatch_json(black_dir);
  EXPECT_NE(j["layers"][0]["area_mm2"].get<double>(), b["layers"][0]["area_mm2"].get<double>());
  EXPECT_NE(count(slurp(dir + "/hatched_0170.svg"), "fill=\"rgb(255,255,255)\""), 0u);
  EXPECT_NE(count(slurp(dir + "/hatched_0171.svg"), "fill=\"rgb(0,0,0)\""), 0u);
}

// Without eq. 1 and eq. 2 every offset is the static offset C, exactly.
TEST(CliHatch, NoVerticalNoDiagonalGivesTheStaticOffset) {
  const std::string dir = out_dir();
  const CliRun r = run("hatch-outlines -q --no-vertical --no-diagonal --layers 170:175 " + quoted(plaque) + " -o " + quoted(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = hatch_json(dir);
  ASSERT_EQ(j["layers"].size(), 6u);
  for (const auto& l : j["layers"]) {
    EXPECT_EQ(l["min_offset_mm"].get<double>(), kC);
    EXPECT_EQ(l["max_offset_mm"].get<double>(), kC);
    EXPECT_GT(l["area_mm2"].get<double>(), least_area(kC) - 1e-6);
    EXPECT_LT(l["area_mm2"].get<double>(), most_area(kC) + 1e-6);
  }
  EXPECT_FALSE(j["settings"]["vertical"].get<bool>());
  EXPECT_FALSE(j["settings"]["diagonal"].get<bool>());
  // Black and white layers are the same shape: only the colour differs.
  EXPECT_DOUBLE_EQ(j["layers"][0]["area_mm2"].get<double>(), j["layers"][1]["area_mm2"].get<double>());
}

TEST(CliHatch, SvgFilesPerLayer) {
  const std::string dir = out_dir();
  const CliRun r = run("hatch-outlines -q --svg --layers 200:202 " + quoted(plaque) + " -o " + quoted(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  std::size_t svgs = 0;
  for (const auto& e : fs::directory_iterator(dir)) svgs += e.path().extension() == ".svg" ? 1 : 0;
  EXPECT_EQ(svgs, 3u);
  for (const char* name : {"hatched_0200.svg", "hatched_0201.svg", "hatched_0202.svg"}) {
    const std::string svg = slurp(dir + "/" + name);
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u) << name;
    EXPECT_EQ(count(svg, "<svg"), 1u) << name;
    EXPECT_EQ(count(svg, "</svg>"), 1u) << name;
    EXPECT_EQ(count(svg, "class=\"regions\""), 1u) << name;
    EXPECT_EQ(count(svg, "class=\"slice\""), 1u) << name;
    EXPECT_EQ(count(svg, "class=\"displaced\""), 1u) << name;
    EXPECT_EQ(svg.find("-0.000"), std::string::npos) << name;
  }
  EXPECT_NE(slurp(dir + "/hatched_0200.svg").find("class=\"regions\" fill=\"rgb(0,0,0)\""), std::string::npos);
  EXPECT_NE(slurp(dir + "/hatched_0201.svg").find("class=\"regions\" fill=\"rgb(255,255,255)\""), std::string::npos);
}

TEST(CliHatch, OutputIsDeterministic) {
  const std::string a = out_dir("_a"), b = out_dir("_b");
  const std::string args = "hatch-outlines -q --layers 170:180 --svg " + quoted(plaque) + " -o ";
  ASSERT_EQ(run(args + quoted(a)).code, 0);
  ASSERT_EQ(run(args + quoted(b)).code, 0);
  for (const char* name : {"hatched.json", "hatched.html", "hatched_0170.svg", "hatched_0180.svg"}) {
    const std::string one = slurp(a + "/" + name);
    EXPECT_FALSE(one.empty()) << name;
    EXPECT_EQ(one, slurp(b + "/" + name)) << name;
  }
}

TEST(CliHatch, BadSettingsGiveOneLineAndWriteNothing) {
  const struct {
    const char* args;
    const char* name;  // what the error line names, or "" for CLI11's own parse errors
  } cases[] = {
      {"--bevel-ratio 0.5", "--bevel-ratio"},     {"--bevel-ratio 1", "--bevel-ratio"},
      {"--sampling 0", "--sampling"},             {"--sampling -1", "--sampling"},
      {"--sampling nan", "--sampling"},           {"--sag-ratio -0.1", "--sag-ratio"},
      {"--set tone_model=gamma", "--set tone_model=gamma"},
      {"--set extruder0.colour=#f0f0eb", "--set extruder0.colour=#f0f0eb"},
      {"--set extruder1.colour=#12345", "--set extruder1.colour=#12345"},
      {"--profile nowhere", "nowhere"},
      {"--static-offset 9", "--static-offset"},   {"--diagonal-weight 3", "--diagonal-weight"},
      {"--max-slope 90", "--max-slope"},          {"--max-slope 0", "--max-slope"},
      {"--layer-height 0", "--layer-height"},     {"--plane-position 2", "--plane-position"},
      {"--layers 400:9999", "--layers"},          {"--layers 3:2", "--layers"},
      {"--bevel-ratio abc", ""},                  {"--scale -1", "--scale"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const std::string dir = out_dir();
    const CliRun r = run("hatch-outlines " + std::string(c.args) + " " + quoted(plaque) + " -o " + quoted(dir));
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind(std::string("error: ") + c.name, 0), 0u) << r.err;
    if (*c.name) {
      EXPECT_EQ(r.err.rfind(std::string("error: ") + c.name + ": ", 0), 0u) << r.err;
    }
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/hatched.json"));
  }
}

// The offsets print the white share the tone model asks for: with the filaments' luminance mixed
// (the default) a mid-grey needs much less white than the paper's "lightness is the share", so
// the white layers of the plaque's image lie further in; the amplitude follows the layer height.
TEST(CliHatch, OffsetsFollowTheToneModelAndTheLayerHeight) {
  // Per colour, the hatched area summed over the layers, and the amplitude a.
  const auto offsets = [](const std::string& options, const std::string& layers = "170:181") {
    const std::string dir = out_dir();
    const CliRun r = run("hatch-outlines -q --layers " + layers + " " + options + " " + quoted(plaque) + " -o " + quoted(dir));
    EXPECT_EQ(r.code, 0) << r.err;
    const auto j = hatch_json(dir);
    double white = 0, black = 0;
    for (const auto& l : j["layers"]) (l["colour"] == "white" ? white : black) += l["area_mm2"].get<double>();
    return std::array<double, 3>{white, black, j["settings"]["amplitude_mm"].get<double>()};
  };
  // Under the luminance model every tone but pure black and white needs less white than its
  // lightness: white layers lie further in, black ones further out (6 layers of an 80 mm outline,
  // much of it the image's mid-tones: several mm^2).
  const auto luminance = offsets(""), paper = offsets("--set tone_model=paper");
  EXPECT_LT(luminance[0], paper[0] - 2);
  EXPECT_GT(luminance[1], paper[1] + 2);
  EXPECT_NEAR(luminance[2], 0.08, 1e-12);
  // The same from a profile file, and the option over the profile.
  const std::string profile = out_dir() + "_paper.json";
  std::ofstream(profile) << R"({"name": "paper", "settings": {"tone_model": "paper", "sag_ratio": 2}})";
  const auto from_profile = offsets("--profile " + quoted(profile));
  EXPECT_NEAR(from_profile[2], 0.1, 1e-12);
  EXPECT_GT(from_profile[0], luminance[0]);
  EXPECT_NEAR(offsets("--profile " + quoted(profile) + " --sag-ratio 1.6")[0], paper[0], 1e-12);
  // a = A h / 2: 0.2 mm layers get twice the offset of 0.1 mm ones.
  EXPECT_NEAR(offsets("--layer-height 0.2", "80:91")[2], 0.16, 1e-12);
}

TEST(CliHatch, MissingInputsGiveExitCode2) {
  const std::string dir = out_dir();
  const CliRun no_out = run("hatch-outlines " + quoted(plaque));
  EXPECT_EQ(no_out.code, 2);
  EXPECT_EQ(no_out.err.rfind("error: ", 0), 0u) << no_out.err;
  const CliRun no_mesh = run("hatch-outlines /nonexistent.obj -o " + quoted(dir));
  EXPECT_EQ(no_mesh.code, 2);
  EXPECT_EQ(no_mesh.err.rfind("error: /nonexistent.obj: ", 0), 0u) << no_mesh.err;
  EXPECT_FALSE(fs::exists(dir));
  std::ofstream(dir) << "x";  // a file where the folder should be
  const CliRun file = run("hatch-outlines -q --layers 0 " + quoted(plaque) + " -o " + quoted(dir));
  EXPECT_EQ(file.code, 2);
  EXPECT_EQ(file.err.rfind("error: " + dir + ": ", 0), 0u) << file.err;
  fs::remove(dir);
}

TEST(CliHatch, HelpListsTheCommand) {
  EXPECT_NE(run("--help").out.find("hatch-outlines"), std::string::npos);
  const CliRun help = run("hatch-outlines --help");
  EXPECT_EQ(help.code, 0);
  for (const char* option : {"--layer-height", "--first-layer-height", "--plane-position", "--max-gap", "--layers", "--sampling",
                             "--static-offset", "--sag-ratio", "--diagonal-weight", "--profile", "--set", "--max-slope", "--bevel-ratio",
                             "--no-vertical", "--no-diagonal", "--white-first", "--svg", "--timings", "--unit"}) {
    EXPECT_NE(help.out.find(option), std::string::npos) << option;
  }
}

}  // namespace
}  // namespace hatch3d

namespace hatch3d {
namespace {

// Two cubes 0.1 mm apart: on the white layers their outward offsets (C + a each side) overlap,
// so the offset outlines cross; those crossings are resolved and counted, and the totals add up
// the layers'.
TEST(CliHatch, CrossingsResolvedAreCounted) {
  const std::string obj = test::write_temp("two_cubes_close.obj", test::cube_obj({0, 0, 2}, 2, 1) + test::cube_obj({4.1, 0, 2}, 2, 9));
  const std::string dir = out_dir();
  const CliRun r = run("hatch-outlines -q --layers 10:20 " + quoted(obj) + " -o " + quoted(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir + "/hatched.json"));
  std::size_t sum = 0, crossed_layers = 0;
  for (const auto& layer : j["layers"]) {
    sum += layer["crossings_resolved"].get<std::size_t>();
    crossed_layers += layer["crossings_resolved"].get<std::size_t>() > 0 ? 1 : 0;
  }
  EXPECT_EQ(j["totals"]["crossings_resolved"].get<std::size_t>(), sum);
  EXPECT_GT(sum, 0u);
  EXPECT_GE(crossed_layers, 4u);  // at least the white ones among the 11
}

}  // namespace
}  // namespace hatch3d
