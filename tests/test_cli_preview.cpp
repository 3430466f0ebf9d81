// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d preview as a user runs it. G-code written by `hatch3d slice` of the bundled can (Marlin
// defaults) and plaque (Ultimaker 3: 2.85 mm filament, the second nozzle 18 mm off, relative E,
// z-hop) read back as beads: their volume is the report's filament per extruder, every layer is
// one tool and the tools alternate (the darker colour's first), the part's beads cover the mesh's
// box grown by no more than the hatching offsets, prime tower and skirt keep their roles. The
// picture of a print made from the mesh in memory equals the one read back from its G-code; each
// filament is drawn in the colour the G-code's settings give its tool (older files: by
// black_extruder; --tool-colours over both); a box whose front is a left-to-right gradient,
// hatched, looks like its texture after the eye's blur, and better than the print without
// hatching (from 30 degrees above with rigid beads; exactly from the front only through the sag
// of the protruding layers); a uniformly grey box hatched with tone_model=luminance shows the
// target's lightness, with tone_model=paper it shows lighter by 15 L* though its coverage is
// what that model asked for; a G-code compares against its mesh through its ;Source: line and
// the ;SETTING transform; the same input gives the same bytes; bad input is one line, exit 2
// and no file.
//
// ctest runs every test in its own process: the two slices are kept in a cache beside the
// test's temporary files, keyed by the command line and by the hatch3d binary's size and time.
#include <png.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "core/colour.h"
#include "mesh/mesh.h"
#include "render/render.h"
#include "test_paths.h"
#include "tone/tone.h"
#include "toolpath/toolpath.h"

namespace hatch3d {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Slices, cached

struct Sliced {
  std::string gcode, report;
};

std::string binary_stamp() {
  struct stat st {};
  if (stat(HATCH3D_CLI, &st) != 0) return "missing";
  return std::to_string(st.st_size) + ":" + std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec);
}

// `hatch3d slice ARGS -o NAME.gcode --report NAME.json`, once per binary.
Sliced slice_cached(const std::string& name, const std::string& args) {
  const fs::path dir = fs::path(hatch3d::test::temp_root()) / "hatch3d_preview_cache";
  fs::create_directories(dir);
  const std::string key = binary_stamp() + "\n" + args;
  const Sliced s{(dir / (name + ".gcode")).string(), (dir / (name + ".json")).string()};
  const fs::path key_file = dir / (name + ".key");
  if (fs::exists(s.gcode) && fs::exists(s.report) && test::slurp(key_file.string()) == key) return s;
  // Written under names of this process, renamed into place: tests running at once never read
  // half a file.
  const std::string tag = "." + std::to_string(::getpid());
  const test::CliRun r = test::run_cli("slice -q " + args + " -o '" + s.gcode + tag + "' --report '" + s.report + tag + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  fs::rename(s.gcode + tag, s.gcode);
  fs::rename(s.report + tag, s.report);
  std::ofstream(key_file.string() + tag) << key;
  fs::rename(key_file.string() + tag, key_file);
  return s;
}

struct Config {
  const char* name;
  const char* mesh;  // under data/
  const char* args;
};

const Config kConfigs[] = {
    {"CanMarlin", "samples/can/can.obj", ""},
    {"PlaqueUltimaker3", "samples/plaque/plaque.obj",
     "--profile ultimaker3 --set relative_extrusion=true --set z_hop=0.5 --set first_layer_height=0.2"},
};

void PrintTo(const Config& c, std::ostream* os) { *os << c.name; }

Sliced sliced(const Config& c) {
  return slice_cached(c.name, test::quoted(test::project_data(c.mesh)) + " " + c.args);
}

std::map<std::string, std::string> settings_of(const render::GcodeRead& g) {
  return {g.settings.begin(), g.settings.end()};
}

double length(const render::Bead& b) {
  return std::sqrt(std::pow(b.to[0] - b.from[0], 2) + std::pow(b.to[1] - b.from[1], 2) + std::pow(b.to[2] - b.from[2], 2));
}

// ---------------------------------------------------------------------------------------------
// Pictures

struct Grey {
  int width = 0, height = 0;
  std::vector<std::uint8_t> ga;  // grey, alpha per pixel
  bool covered(std::size_t i) const { return ga[2 * i + 1] >= 128; }
  double lightness(std::size_t i) const { return ga[2 * i] / 255.0; }
};

Grey read_grey(const std::string& path) {
  Grey g;
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    ADD_FAILURE() << "cannot read " << path;
    return g;
  }
  image.format = PNG_FORMAT_GA;
  g.ga.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, g.ga.data(), 0, nullptr)) ADD_FAILURE() << "cannot decode " << path;
  g.width = static_cast<int>(image.width), g.height = static_cast<int>(image.height);
  return g;
}

std::string fresh_dir() {
  const std::string dir = test::out_dir();
  fs::create_directories(dir);
  return dir;
}

// ---------------------------------------------------------------------------------------------
// G-code read back

class CliPreviewGcode : public ::testing::TestWithParam<Config> {};

TEST_P(CliPreviewGcode, BeadVolumePerToolIsTheReportsFilament) {
  const Sliced s = sliced(GetParam());
  const render::GcodeRead g = render::read_gcode(s.gcode);
  const json report = json::parse(test::slurp(s.report));
  std::vector<double> volume(2, 0.0);
  for (const render::Bead& b : g.beads) {
    ASSERT_TRUE(b.tool == 0 || b.tool == 1);
    volume[static_cast<std::size_t>(b.tool)] += toolpath::bead_area(b.width, b.height) * length(b);
  }
  for (const json& e : report["extruders"]) {
    const double expected = e["filament_mm3"];
    const std::size_t t = e["extruder"];
    ASSERT_GT(expected, 100);
    EXPECT_NEAR(volume[t], expected, 0.005 * expected) << "extruder " << t;
  }
}

TEST_P(CliPreviewGcode, EachLayerIsOneToolAndTheToolsAlternate) {
  const render::GcodeRead g = render::read_gcode(sliced(GetParam()).gcode);
  std::map<long long, std::set<int>> tools;  // by layer z in um
  for (const render::Bead& b : g.beads) tools[std::llround(b.to[2] * 1000)].insert(b.tool);
  ASSERT_GT(tools.size(), 100u);
  EXPECT_EQ(g.layers, tools.size());
  // The darker filament prints the black layers; the first layer is first_layer_colour's.
  const render::BeadStyle filaments = render::filament_style(render::tool_colours(g), "test");
  const bool black_first = settings_of(g).at("first_layer_colour") == "black";
  int previous = -1;
  for (const auto& [z, set] : tools) {
    ASSERT_EQ(set.size(), 1u) << "layer at z = " << z / 1000.0 << " mm prints with several tools";
    const int tool = *set.begin();
    if (previous < 0) {
      EXPECT_EQ(tool, black_first ? filaments.dark_tool : filaments.light_tool) << "the first layer's colour";
    } else {
      EXPECT_NE(tool, previous) << "layer at z = " << z / 1000.0 << " mm has the tool of the layer below";
    }
    previous = tool;
  }
}

TEST_P(CliPreviewGcode, PartBoxIsTheMeshBoxWithinTheHatchingOffsets) {
  const render::GcodeRead g = render::read_gcode(sliced(GetParam()).gcode);
  ASSERT_TRUE(g.transformed);
  const auto s = settings_of(g);
  const double c = std::stod(s.at("static_offset")), ratio = std::stod(s.at("sag_ratio"));
  const double h = std::stod(s.at("layer_height"));
  const double h1 = s.at("first_layer_height") == "auto" ? h : std::stod(s.at("first_layer_height"));  // auto: h
  const mesh::TexturedMesh m = mesh::load_mesh(test::project_data(GetParam().mesh));
  const auto& [lo, hi] = m.report.bbox_mm;
  const render::Box part = render::bead_box(g.beads, false);
  // Eq. 1's amplitude a = A h / 2 of each layer's own height: the layers reach out by at least
  // the least (C - a) and at most the most (C + a).
  const double a_least = ratio * std::min(h, h1) / 2, a_most = ratio * std::max(h, h1) / 2;
  ASSERT_GT(a_least, 0.01);
  // The outer wall's outer edge is the hatched outline: out by C - a .. C + a. Coordinates are
  // rounded to 1 um, and E to 1e-5 mm, which over the reader's 0.1 mm groups leaves a bead's
  // width uncertain by up to 6 um with 2.85 mm filament (half of it on each side). Any nozzle
  // offset left in would be 18 mm.
  const double slack = 0.001 + 0.004;
  for (int axis = 0; axis < 2; ++axis) {
    SCOPED_TRACE("axis " + std::to_string(axis));
    EXPECT_GE(lo[axis] - part.min[axis], c - a_least - slack);
    EXPECT_LE(lo[axis] - part.min[axis], c + a_most + slack);
    EXPECT_GE(part.max[axis] - hi[axis], c - a_least - slack);
    EXPECT_LE(part.max[axis] - hi[axis], c + a_most + slack);
  }
  EXPECT_NEAR(part.min[2], lo[2], 1e-6) << "the first layer stands on the plate";
  EXPECT_NEAR(part.max[2], hi[2], 1e-6) << "the top layer is the model's top";
}

TEST_P(CliPreviewGcode, PrimeTowerAndSkirtKeepTheirRolesBesideThePart) {
  const render::GcodeRead g = render::read_gcode(sliced(GetParam()).gcode);
  std::vector<render::Bead> tower, skirt;
  for (const render::Bead& b : g.beads) {
    if (b.role == render::BeadRole::prime_tower) tower.push_back(b);
    if (b.role == render::BeadRole::skirt) skirt.push_back(b);
  }
  ASSERT_FALSE(tower.empty());
  ASSERT_FALSE(skirt.empty());
  const auto s = settings_of(g);
  const double size = std::stod(s.at("prime_tower_size")), line = std::stod(s.at("line_width"));
  const render::Box t = render::bead_box(tower, true), part = render::bead_box(g.beads, false);
  EXPECT_NEAR(t.max[0] - t.min[0], size, line) << "the tower is as wide as prime_tower_size";
  EXPECT_NEAR(t.max[1] - t.min[1], size, line);
  EXPECT_TRUE(t.min[0] > part.max[0] || t.min[1] > part.max[1]) << "the tower stands clear of the part";
  const std::string first = s.at("first_layer_height");
  const double h1 = first == "auto" ? std::stod(s.at("layer_height")) : std::stod(first);
  for (const render::Bead& b : skirt) EXPECT_NEAR(b.to[2], h1, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Slices, CliPreviewGcode, ::testing::ValuesIn(kConfigs),
                         [](const ::testing::TestParamInfo<Config>& info) { return std::string(info.param.name); });

// ---------------------------------------------------------------------------------------------
// Pictures of prints

TEST(CliPreview, ToolpathAndGcodeRendersOfTheSamePrintAgree) {
  const Sliced s = sliced(kConfigs[0]);
  const std::string dir = fresh_dir();
  // One frame for both, so that the pictures line up pixel for pixel.
  const std::string common = " -q --view iso --frame=-18,-18,-0.5,18,18,40.5";
  test::CliRun r = test::run_cli("preview " + test::quoted(s.gcode) + common + " -o " + dir + "/g.png --lightness " + dir + "/g_l.png");
  ASSERT_EQ(r.code, 0) << r.err;
  r = test::run_cli("preview " + test::quoted(test::project_data(kConfigs[0].mesh)) + common + " -o " + dir +
                    "/t.png --lightness " + dir + "/t_l.png");
  ASSERT_EQ(r.code, 0) << r.err;
  const Grey g = read_grey(dir + "/g_l.png"), t = read_grey(dir + "/t_l.png");
  ASSERT_EQ(g.width, t.width);
  ASSERT_EQ(g.height, t.height);
  // G-code rounds coordinates to 1 um and E to 1e-5 mm: a sample near a layer's edge may flip.
  // A pixel differs when its coverage does or its lightness by more than a quarter.
  std::size_t covered = 0, differ = 0;
  for (std::size_t i = 0; i < g.ga.size() / 2; ++i) {
    if (!g.covered(i) && !t.covered(i)) continue;
    ++covered;
    differ += g.covered(i) != t.covered(i) || std::abs(g.lightness(i) - t.lightness(i)) > 0.25;
  }
  ASSERT_GT(covered, 100000u);
  EXPECT_LT(static_cast<double>(differ), 0.01 * static_cast<double>(covered)) << differ << " of " << covered;
}

// A 20 x 6 x 16 mm box standing like the plaque, its -y face a left-to-right gradient from
// lightness 0.1 to 0.9, the rest white.
std::string gradient_box(const std::string& dir) {
  const int w = 64, h = 8;
  std::string pgm = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      pgm += static_cast<char>(std::lround(255 * render::grey_of_tone(0.1 + 0.8 * i / (w - 1), texture::ToneSource::lightness)));
  std::ofstream(dir + "/gradient.pgm", std::ios::binary) << pgm;
  std::ofstream(dir + "/box.mtl") << "newmtl gradient\nKd 1 1 1\nmap_Kd gradient.pgm\nnewmtl white\nKd 1 1 1\n";
  std::ostringstream o;
  o << "mtllib box.mtl\n";
  const double x[2] = {-10, 10}, y[2] = {-3, 3}, z[2] = {0, 16};
  for (int k = 0; k < 8; ++k) o << "v " << x[k & 1] << " " << y[(k >> 1) & 1] << " " << z[(k >> 2) & 1] << "\n";
  o << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl gradient\nf 1/1 2/2 6/3 5/4\nusemtl white\n"
       "f 2 4 8 6\nf 4 3 7 8\nf 3 1 5 7\nf 5 6 8 7\nf 1 3 4 2\n";
  std::ofstream(dir + "/box.obj") << o.str();
  return dir + "/box.obj";
}

TEST(CliPreview, HatchedGradientLooksLikeItsTextureAndBetterThanThePlainPrint) {
  const std::string dir = fresh_dir();
  const std::string box = gradient_box(dir);
  json metrics[2];
  for (int hatched = 0; hatched < 2; ++hatched) {
    const std::string out = dir + (hatched ? "/hatched" : "/plain");
    // From 30 degrees above with rigid beads: vertical hatching shows by the protruding layers
    // hiding the ones between them. (With sag, from above, the hanging layers hide yet more of
    // the ones below: the contrast overshoots; see the next test.)
    const test::CliRun r = test::run_cli("preview -q " + test::quoted(box) + " --compare --view 0,30 --no-sag -o " + out +
                                         ".png" + (hatched ? "" : " --no-hatching"));
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_TRUE(fs::exists(out + ".png"));
    metrics[hatched] = json::parse(test::slurp(out + ".json"));
  }
  const json& h = metrics[1]["by_surface"]["vertical"];
  const json& p = metrics[0]["by_surface"]["vertical"];
  ASSERT_GT(h["pixels"].get<double>(), 20000);
  EXPECT_GT(h["correlation"].get<double>(), 0.8) << metrics[1].dump(2);
  EXPECT_LT(h["mae"].get<double>(), p["mae"].get<double>()) << "hatched " << h.dump() << " plain " << p.dump();
  EXPECT_LT(h["mae"].get<double>(), 0.1);
  // The plain print is the same grey everywhere: 50 % white, which looks like L* 73 (light
  // mixes), not 58.
  const tone::ToneMap tones;
  EXPECT_NEAR(p["print_mean"].get<double>(), colour::lightness_of_luminance(tones.luminance_of_share(0.5)), 0.03);
  EXPECT_NEAR(metrics[0]["coverage"]["by_surface"]["vertical"]["print_mean"].get<double>(), 0.5, 0.05);
  // The hatching's white share follows its target's share too.
  EXPECT_GT(metrics[1]["coverage"]["by_surface"]["vertical"]["correlation"].get<double>(), 0.8) << metrics[1].dump(2);
  EXPECT_EQ(metrics[1]["metric"], "lightness");
  EXPECT_EQ(metrics[1]["units"], "L*/100");
  EXPECT_EQ(metrics[1]["hatching"], true);
  EXPECT_EQ(metrics[0]["hatching"], false);
}

TEST(CliPreview, SeenFromTheFrontTheHatchedGradientShowsThroughTheSagOnly) {
  // Exactly from the front (elevation 0) rigid beads show every layer's full height: 50 % stripes
  // whatever the hatching. With sag (the default) each protruding layer hangs over the one below
  // by its overhang / 1.6 and the front shows the gradient, as on the printer.
  const std::string dir = fresh_dir();
  const std::string box = gradient_box(dir);
  const auto metrics = [&](const std::string& name, const std::string& args) {
    const test::CliRun r = test::run_cli("preview -q " + test::quoted(box) + " --compare --view front -o " + dir + "/" +
                                         name + ".png " + args);
    EXPECT_EQ(r.code, 0) << r.err;
    return json::parse(test::slurp(dir + "/" + name + ".json"))["by_surface"]["vertical"];
  };
  const json hatched = metrics("hatched", ""), plain = metrics("plain", "--no-hatching");
  const json rigid = metrics("rigid", "--no-sag"), rigid_plain = metrics("rigid_plain", "--no-sag --no-hatching");
  ASSERT_GT(hatched["pixels"].get<double>(), 20000);
  EXPECT_GT(hatched["correlation"].get<double>(), 0.8) << hatched.dump();
  EXPECT_LT(hatched["mae"].get<double>(), plain["mae"].get<double>()) << "hatched " << hatched.dump() << " plain " << plain.dump();
  EXPECT_LT(hatched["mae"].get<double>(), 0.1) << hatched.dump();
  // The plain print's layers lie on each other: nothing hangs, 50 % white: L* 73.
  EXPECT_NEAR(plain["print_mean"].get<double>(), colour::lightness_of_luminance(tone::ToneMap().luminance_of_share(0.5)),
              0.03);
  EXPECT_EQ(plain["mae"], rigid_plain["mae"]) << "a print without overhangs looks the same rigid";
  // Rigid: stripes, no image.
  EXPECT_LT(std::abs(rigid["correlation"].is_null() ? 0.0 : rigid["correlation"].get<double>()), 0.3) << rigid.dump();
  EXPECT_GT(rigid["mae"].get<double>(), 2 * hatched["mae"].get<double>()) << rigid.dump();
}

TEST(CliPreview, GcodeComparesWithTheMeshOfItsSourceLineThroughItsTransform) {
  // The Ultimaker 3 print: the white layers were shifted by the second nozzle's 18 mm on the bed.
  // Seen from the front, as the paper shows vertical hatching (the protruding layers sag).
  const Sliced s = sliced(kConfigs[1]);
  const std::string dir = fresh_dir();
  // ;Source: names the mesh as the slice saw it: a path relative to where slice ran (it ran
  // with the test's working directory, and names the mesh absolutely here).
  const test::CliRun r = test::run_cli("preview -q " + test::quoted(s.gcode) + " --compare --view front -o " + dir + "/c.png");
  ASSERT_EQ(r.code, 0) << r.err;
  const json m = json::parse(test::slurp(dir + "/c.json"));
  EXPECT_EQ(m["mesh"], test::project_data(kConfigs[1].mesh));
  EXPECT_GT(m["by_surface"]["vertical"]["correlation"].get<double>(), 0.9) << m.dump(2);
  EXPECT_LT(m["by_surface"]["vertical"]["mae"].get<double>(), 0.08) << m.dump(2);
  EXPECT_GT(m["pixels"].get<double>(), 0.95 * m["target_pixels"].get<double>()) << "print and target overlap";
  // --metrics elsewhere, --mesh given.
  const test::CliRun r2 = test::run_cli("preview -q " + test::quoted(s.gcode) + " --compare --view front --mesh " +
                                        test::quoted(test::project_data(kConfigs[1].mesh)) + " -o " + dir + "/d.png --metrics " +
                                        dir + "/d_metrics.json");
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_EQ(json::parse(test::slurp(dir + "/d_metrics.json"))["mae"], m["mae"]);
  EXPECT_FALSE(fs::exists(dir + "/d.json"));
}

TEST(CliPreview, TextureOnlyShowsAUniformGreyAsThatGrey) {
  const std::string dir = fresh_dir();
  std::ofstream(dir + "/box.obj") << "v -5 -3 0\nv 5 -3 0\nv -5 3 0\nv 5 3 0\nv -5 -3 8\nv 5 -3 8\nv -5 3 8\nv 5 3 8\n"
                                     "f 1 2 6 5\nf 2 4 8 6\nf 4 3 7 8\nf 3 1 5 7\nf 5 6 8 7\nf 1 3 4 2\n";
  const test::CliRun r = test::run_cli("preview -q " + dir + "/box.obj --texture-only --default-grey 0.3 -o " + dir +
                                       "/t.png --lightness " + dir + "/l.png");
  ASSERT_EQ(r.code, 0) << r.err;
  // Tone 0.3 as the default filaments can show it (tone_range filaments): L* 21 + 0.3 (95 - 21).
  const double shown = tone::ToneMap().target_lightness(0.3);
  EXPECT_NEAR(shown, 0.435, 0.005);
  const Grey g = read_grey(dir + "/l.png");
  std::size_t covered = 0;
  for (std::size_t i = 0; i < g.ga.size() / 2; ++i) {
    if (g.ga[2 * i + 1] == 0) continue;
    ++covered;
    // Within a step: the luminance is kept as a float, L* computed from it again.
    ASSERT_NEAR(g.ga[2 * i], shown * 255, 1) << "pixel " << i;
  }
  EXPECT_GT(covered, 5000u);
  // tone_range clip keeps L* 30 (within the filaments' 21..95).
  const test::CliRun c = test::run_cli("preview -q " + dir + "/box.obj --texture-only --default-grey 0.3 --set tone_range=clip -o " +
                                       dir + "/c.png --lightness " + dir + "/cl.png");
  ASSERT_EQ(c.code, 0) << c.err;
  const Grey clipped = read_grey(dir + "/cl.png");
  for (std::size_t i = 0; i < clipped.ga.size() / 2; ++i) {
    if (clipped.ga[2 * i + 1] != 0) {
      ASSERT_NEAR(clipped.ga[2 * i], 0.3 * 255, 1) << "pixel " << i;
    }
  }
}

// The shaded picture's pixels as RGB.
std::vector<std::uint8_t> read_rgb(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    ADD_FAILURE() << "cannot read " << path;
    return {};
  }
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr)) ADD_FAILURE() << "cannot decode " << path;
  return rgb;
}

// `text` with every line that starts with one of `prefixes` left out.
std::string without_lines(const std::string& text, const std::vector<std::string>& prefixes) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (std::none_of(prefixes.begin(), prefixes.end(), [&](const std::string& p) { return line.rfind(p, 0) == 0; }))
      out += line + "\n";
  }
  return out;
}

TEST(CliPreview, EachFilamentIsDrawnInTheColourTheGcodeGivesItsTool) {
  // The can sliced with the colours swapped: T1 holds the dark filament, so it prints the black
  // layers, and the picture is the same as the usual print's.
  const Sliced usual = sliced(kConfigs[0]);
  const Sliced swapped = slice_cached("CanSwapped", test::quoted(test::project_data(kConfigs[0].mesh)) +
                                                        " --set extruder0.colour=#f0f0eb --set extruder1.colour=#333333");
  const render::GcodeRead g = render::read_gcode(swapped.gcode);
  EXPECT_EQ(render::filament_style(render::tool_colours(g), "test").dark_tool, 1);
  const std::string dir = fresh_dir();
  const std::string common = " -q --view iso --px-per-mm 4 --frame=-18,-18,-0.5,18,18,40.5";
  const auto picture = [&](const std::string& gcode, const std::string& name, const std::string& args = "") {
    const test::CliRun r = test::run_cli("preview " + test::quoted(gcode) + common + " -o " + dir + "/" + name + ".png " + args);
    EXPECT_EQ(r.code, 0) << r.err;
    return read_rgb(dir + "/" + name + ".png");
  };
  const std::vector<std::uint8_t> a = picture(usual.gcode, "usual"), b = picture(swapped.gcode, "swapped");
  ASSERT_GT(a.size(), 30000u);
  EXPECT_TRUE(a == b) << "the colours follow the tools";
  // The pixels that differ between two pictures (any channel by more than 30).
  const auto differing = [&](const std::vector<std::uint8_t>& x, const std::vector<std::uint8_t>& y) {
    std::size_t n = 0;
    for (std::size_t i = 0; i + 2 < x.size() && x.size() == y.size(); i += 3)
      n += std::abs(x[i] - y[i]) > 30 || std::abs(x[i + 1] - y[i + 1]) > 30 || std::abs(x[i + 2] - y[i + 2]) > 30;
    return n;
  };
  std::size_t part = 0;  // pixels of the part: not the background
  for (std::size_t i = 0; i + 2 < a.size(); i += 3) part += a[i] != a[0] || a[i + 1] != a[1] || a[i + 2] != a[2];
  ASSERT_GT(part, 3000u);
  // --tool-colours says otherwise: the dark layers are drawn light and the light ones dark.
  const std::vector<std::uint8_t> forced = picture(swapped.gcode, "forced", "--tool-colours '#333333,#f0f0eb'");
  EXPECT_GT(differing(a, forced), part / 4);
  EXPECT_TRUE(picture(swapped.gcode, "same", "--tool-colours '#f0f0eb,#333333'") == a);
  // A dark red for T1: the part's dark pixels turn red.
  const std::vector<std::uint8_t> red = picture(swapped.gcode, "red", "--tool-colours '#f0f0eb,#a02828'");
  std::size_t dark = 0, reddened = 0;
  for (std::size_t i = 0; i + 2 < a.size(); i += 3) {
    if (a[i] > 70 || !(a[i] != a[0] || a[i + 1] != a[1])) continue;  // the usual print's dark pixels
    ++dark;
    reddened += red[i] > red[i + 1] + 30 && red[i] > red[i + 2] + 30;
  }
  ASSERT_GT(dark, 1000u);
  EXPECT_GT(reddened, 0.9 * dark);
  // The same G-code as an older hatch3d wrote it (black_extruder / white_extruder, no colours):
  // the same picture; as another slicer's (no word on filaments): T0 is dark, the layers invert.
  const std::string text = test::slurp(swapped.gcode);
  const std::string older = dir + "/older.gcode", foreign = dir + "/foreign.gcode";
  std::ofstream(older) << without_lines(text, {";SETTING extruder0.colour", ";SETTING extruder1.colour", ";SETTING tone_"})
                       << ";SETTING black_extruder = 1\n;SETTING white_extruder = 0\n";
  std::ofstream(foreign) << without_lines(text, {";SETTING extruder0.colour", ";SETTING extruder1.colour"});
  EXPECT_TRUE(picture(older, "older") == a);
  EXPECT_GT(differing(a, picture(foreign, "foreign")), part / 4);
  // --compare says which colours and tone model it drew with.
  const test::CliRun r = test::run_cli("preview " + test::quoted(swapped.gcode) + common + " --compare -o " + dir + "/c.png");
  ASSERT_EQ(r.code, 0) << r.err;
  const json tone = json::parse(test::slurp(dir + "/c.json"))["tone"];
  EXPECT_EQ(tone["colours"], json({"#f0f0eb", "#333333"})) << tone.dump();
  EXPECT_EQ(tone["dark_tool"], 1);
  EXPECT_EQ(tone["light_tool"], 0);
  EXPECT_EQ(tone["model"], "luminance");
  EXPECT_EQ(tone["range"], "filaments");
  const test::CliRun o = test::run_cli("preview " + test::quoted(older) + common + " --compare -o " + dir + "/o.png");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(json::parse(test::slurp(dir + "/o.json"))["tone"]["model"], "paper")
      << "an older hatch3d file used the lightness as the white share";
}

// A 20 x 6 x 16 mm box in one grey (no texture: --default-grey), as the plaque stands.
std::string grey_box(const std::string& dir) {
  fs::create_directories(dir);
  std::ofstream(dir + "/grey.obj") << "v -10 -3 0\nv 10 -3 0\nv -10 3 0\nv 10 3 0\nv -10 -3 16\nv 10 -3 16\nv -10 3 16\n"
                                      "v 10 3 16\nf 1 2 6 5\nf 2 4 8 6\nf 4 3 7 8\nf 3 1 5 7\nf 5 6 8 7\nf 1 3 4 2\n";
  return dir + "/grey.obj";
}

TEST(CliPreview, LuminanceModelShowsTheTargetsLightnessThePaperModelPrintsTooLight) {
  // L* 50 asks the print for L* 21 + 0.5 (95 - 21) = 58. The luminance model prints 27 % white,
  // which looks like that; the paper model prints 50 %, which looks like L* 73. Its coverage is
  // what it asked for, so the old coverage comparison saw no error; the physical one does.
  // Seen from the front, as vertical hatching is made to be seen (the protruding layers sag).
  const std::string dir = fresh_dir();
  const std::string box = grey_box(dir);
  const auto compare = [&](const std::string& model) {
    const test::CliRun r = test::run_cli("preview " + test::quoted(box) + " --default-grey 0.5 --compare --view front --set tone_model=" +
                                         model + " -o " + dir + "/" + model + ".png");
    EXPECT_EQ(r.code, 0) << r.err;
    // The summary line gives the physical error, in L*.
    EXPECT_NE(r.err.find(" L* (print "), std::string::npos) << r.err;
    return json::parse(test::slurp(dir + "/" + model + ".json"));
  };
  const json luminance = compare("luminance"), paper = compare("paper");
  const double target = tone::ToneMap().target_lightness(0.5);
  for (const json* m : {&luminance, &paper}) {
    ASSERT_GT((*m)["pixels"].get<double>(), 20000) << m->dump(2);
    EXPECT_NEAR((*m)["target_mean"].get<double>(), target, 0.002);
    EXPECT_LT((*m)["coverage"]["mae"].get<double>(), 0.03) << "each prints the share its model asks for";
  }
  EXPECT_EQ(luminance["tone"]["model"], "luminance");
  EXPECT_EQ(paper["tone"]["model"], "paper");
  EXPECT_NEAR(luminance["coverage"]["target_mean"].get<double>(), tone::ToneMap().white_share(0.5), 0.002);
  EXPECT_NEAR(paper["coverage"]["target_mean"].get<double>(), 0.5, 0.002);
  EXPECT_LT(luminance["mae"].get<double>(), 0.03) << luminance.dump(2);
  EXPECT_LT(std::abs(luminance["print_mean"].get<double>() - target), 0.02);
  EXPECT_GT(paper["print_mean"].get<double>() - paper["target_mean"].get<double>(), 0.08) << paper.dump(2);
  EXPECT_GT(paper["mae"].get<double>(), 0.08);
}

// From 30 degrees above, a wall hatched for the side view (eq. 1) shows its pushed-out layers'
// tops as well as their sagging sides: the luminance model's mid-grey, made of dark layers
// pushed out, comes out too dark. hatch_blend=seen made for that view (view_direction=30)
// counts the tops and the sides as they are seen from there, and shows the target; seen from the
// side it is then the one that misses.
TEST(CliPreview, OffsetsMadeForTheViewShowTheTargetFromThere) {
  const std::string dir = fresh_dir();
  const std::string box = grey_box(dir);
  const auto error = [&](const std::string& design, const std::string& view) {
    const std::string out = dir + "/" + design + "_" + view + ".png";
    const test::CliRun r = test::run_cli("preview -q " + test::quoted(box) + " --default-grey 0.5 --compare --view " + view +
                                         " --set view_direction=" + design + " --frame=-12,-5,-1,12,5,17 -o " + out);
    EXPECT_EQ(r.code, 0) << r.err;
    const json m = json::parse(test::slurp(dir + "/" + design + "_" + view + ".json"));
    return m["by_surface"]["vertical"]["mae"].get<double>();
  };
  const double side_from_side = error("0", "front"), side_from_above = error("0", "0,30");
  const double above_from_above = error("30", "0,30"), above_from_side = error("30", "front");
  EXPECT_LT(side_from_side, 0.03);
  EXPECT_GT(side_from_above, 0.06);
  EXPECT_LT(above_from_above, 0.03);
  EXPECT_GT(above_from_side, 0.06);
  // The default, each surface square on: a wall is seen from the side.
  EXPECT_NEAR(error("normal", "front"), side_from_side, 1e-9);
}

TEST(CliPreview, SameInputGivesTheSameBytesWhateverTheThreads) {
  const Sliced s = sliced(kConfigs[1]);
  const std::string dir = fresh_dir();
  for (int run = 0; run < 2; ++run) {
    // The second run on one CPU: TBB then has one thread.
    const std::string prefix = run ? "taskset -c 0 " : "";
    const std::string cmd = "preview -q " + test::quoted(s.gcode) + " --compare --view iso -o " + dir + "/c" +
                            std::to_string(run) + ".png --metrics " + dir + "/m" + std::to_string(run) + ".json";
    const int code = std::system((prefix + HATCH3D_CLI + std::string(" ") + cmd + " 2>" + dir + "/err").c_str());
    ASSERT_EQ(code, 0) << test::slurp(dir + "/err");
  }
  const std::string a = test::slurp(dir + "/c0.png"), b = test::slurp(dir + "/c1.png");
  ASSERT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b) << "the pictures differ";
  EXPECT_EQ(test::slurp(dir + "/m0.json"), test::slurp(dir + "/m1.json"));
}

// ---------------------------------------------------------------------------------------------
// Refusals

std::vector<std::string> listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// `args -o OUT` refused: exit 2, one line "error: WHO: ..." on stderr, nothing on stdout, no file
// (nor temporary) appears, and an earlier OUT is kept as it was.
void expect_refused(const std::string& args, const std::string& who, const std::string& dir) {
  SCOPED_TRACE(args);
  const std::string out = dir + "/out.png";
  for (int earlier = 0; earlier < 2; ++earlier) {
    if (earlier) std::ofstream(out, std::ios::binary) << "an earlier picture";
    const auto before = listing(dir);
    const test::CliRun r = test::run_cli("preview " + args + " -o " + test::quoted(out));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("error: " + who + ": ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(listing(dir), before);
    if (earlier) {
      EXPECT_EQ(test::slurp(out), "an earlier picture");
    } else {
      EXPECT_FALSE(fs::exists(out));
    }
    fs::remove(out);
  }
}

TEST(CliPreview, BadInputsGiveOneLineExitTwoAndNoFile) {
  const std::string dir = fresh_dir();
  const std::string plaque = test::quoted(test::project_data("samples/plaque/plaque.obj"));
  const std::string inputs = test::out_dir("_inputs");
  fs::create_directories(inputs);
  const std::string missing = inputs + "/missing.gcode";
  const std::string empty = inputs + "/empty.gcode", nan = inputs + "/nan.gcode", orphan = inputs + "/orphan.gcode";
  std::ofstream(empty) << "; nothing but comments\nG28\nM104 S200\n";
  std::ofstream(nan) << "G1 Z0.2\nG1 X10 Y10 E1\nG1 Xnan Y10 E2\n";
  std::ofstream(orphan) << "G1 Z0.2\nG1 X10 Y10 E1\n";  // no ;Source: line
  expect_refused(test::quoted(missing), missing, dir);
  expect_refused(test::quoted(inputs), inputs, dir);
  expect_refused(test::quoted(empty), empty, dir);
  expect_refused(test::quoted(nan), nan, dir);
  expect_refused(test::quoted(orphan) + " --compare", orphan, dir);
  // A G-code whose ;Source: mesh is gone (sliced elsewhere, or moved): the mesh is named, and
  // the error says what to give.
  const std::string gone_mesh = inputs + "/gone.obj", gone = inputs + "/gone.gcode";
  fs::copy_file(test::project_data("samples/cube/cube.obj"), gone_mesh, fs::copy_options::overwrite_existing);
  ASSERT_EQ(test::run_cli("slice -q " + test::quoted(gone_mesh) + " -o " + test::quoted(gone) +
                          " --set layer_height=0.3 --set first_layer_height=0.3").code, 0);
  fs::remove(gone_mesh);
  expect_refused(test::quoted(gone) + " --compare", gone_mesh, dir);
  EXPECT_NE(test::run_cli("preview " + test::quoted(gone) + " --compare -o " + test::quoted(dir + "/g.png")).err.find("--mesh FILE"),
            std::string::npos);
  expect_refused(test::quoted(orphan) + " --profile ultimaker3", "--profile", dir);
  expect_refused(plaque + " --view sideways", "--view", dir);
  // A PNG under another format's name: refused, naming the .png to use.
  {
    const test::CliRun jpg = test::run_cli("preview " + plaque + " -o " + test::quoted(dir + "/picture.JPG"));
    EXPECT_EQ(jpg.code, 2);
    EXPECT_EQ(jpg.err.rfind("error: -o: " + dir + "/picture.JPG: preview writes PNG pictures, not jpg; name the file " + dir +
                                "/picture.png",
                            0),
              0u)
        << jpg.err;
    EXPECT_FALSE(fs::exists(dir + "/picture.JPG"));
  }
  expect_refused(plaque + " --view 0,100", "--view", dir);
  expect_refused(plaque + " --px-per-mm 0", "--px-per-mm", dir);
  expect_refused(plaque + " --px-per-mm nan", "--px-per-mm", dir);
  expect_refused(plaque + " --px-per-mm 2000", "--px-per-mm", dir);  // some 700 megapixels
  expect_refused(plaque + " --dpi -300", "--dpi", dir);
  expect_refused(plaque + " --viewing-distance 0 --compare", "--viewing-distance", dir);
  expect_refused(plaque + " --frame 1,2,3", "--frame", dir);
  expect_refused(plaque + " --set layer_height=-1", "--set layer_height=-1", dir);
  expect_refused(plaque + " --tool-colours red", "--tool-colours", dir);
  expect_refused(plaque + " --tool-colours '#333333'", "--tool-colours", dir);
  expect_refused(plaque + " --tool-colours '#333333,#f0f0eb,#ffffff'", "--tool-colours", dir);
  expect_refused(plaque + " --tool-colours '#333333,#f0f0eg'", "--tool-colours", dir);
  expect_refused(plaque + " --tool-colours '#808080,#808080'", "--tool-colours", dir);
  expect_refused(plaque + " --set extruder1.colour=#333333", "--set extruder1.colour=#333333", dir);
  expect_refused(plaque + " --texture-only --compare", "--compare", dir);
  expect_refused(plaque + " --sag-ratio 0", "--sag-ratio", dir);
  // An output in a folder that does not exist.
  const test::CliRun r = test::run_cli("preview " + plaque + " -o " + dir + "/no/such/out.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("error: " + dir + "/no/such/out.png: ", 0), 0u) << r.err;
}

TEST(CliPreview, HelpExplainsEveryOptionWithItsUnit) {
  const test::CliRun r = test::run_cli("preview --help");
  ASSERT_EQ(r.code, 0);
  for (const char* option : {"--view", "--px-per-mm", "--dpi", "--show-tower", "--profile", "--set", "--no-hatching",
                             "--no-sag", "--sag-ratio",
                             "--texture-only", "--compare", "--mesh", "--viewing-distance", "--metrics", "--frame",
                             "--filament-diameter", "--tool-colours", "--lightness", "--quiet"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  }
  for (const char* words : {"px/mm", "dpi", "mm", "degrees", "exp(-f / (c ln L + d))", "0.525", "3.91", "11 cd/m^2",
                            "a / (2 pi (a^2 + r^2)^(3/2))", "normalised", "vertical", "diagonal", "horizontal",
                            "Murray-Davies", "Y = (1 - f) Y_dark + f Y_light", "linear light", "L*/100", "coverage",
                            "extruder0.colour", "sag_ratio", "sag_table", "tone_range"}) {
    EXPECT_NE(r.out.find(words), std::string::npos) << words;
  }
  for (const char* gone : {"--colors", "--black-color", "--white-color"}) {
    EXPECT_EQ(r.out.find(gone), std::string::npos) << gone << " was replaced by --tool-colours";
  }
  const test::CliRun top = test::run_cli("--help");
  EXPECT_NE(top.out.find("preview"), std::string::npos);
}

}  // namespace
}  // namespace hatch3d
