// SPDX-License-Identifier: GPL-3.0-or-later
// End to end, through the CLI: rules of the hatching and of horizontal hatching that only unit
// tests held, checked on what a user gets (the G-code, read back as text and by printrun's
// gcoder; hatched.json of hatch-outlines) on synthetic solids whose answers follow from the
// design, and on real models of ../shared/data (issue 14, "Tests that pin what they claim"):
//  - eq. 2's |nz|: a uniformly light solid shows its tone in the bands of its layers on the slopes
//    facing up and on those facing down alike;
//  - eq. 2's clamp: a surface flatter than max_slope gets max_slope's offset, no more;
//  - the bevel rule: a sharp outward corner reaches at most b times its offset beyond the model;
//  - eq. 5's clamp: hatched skin lines run at constant flow within [min_speed, max_speed].
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "gcode_moves.h"
#include "gcoder.h"
#include "obj_text.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRound = 0.0015;  // three G-code coordinates rounded to 1 um each, with room



// A solid of square sections centred on the z axis: rings[k] = (z, half-width), bottom up, with
// flat caps; faces counter-clockwise seen from outside, no texture (every face gets default_grey).
std::string square_solid(const std::vector<std::array<double, 2>>& rings) {
  std::ostringstream s;
  s.precision(17);
  const int corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};  // counter-clockwise seen from above
  for (const auto& [z, a] : rings)
    for (const auto& c : corner) s << "v " << c[0] * a << " " << c[1] * a << " " << z << "\n";
  const auto v = [](std::size_t ring, int k) { return 4 * ring + static_cast<std::size_t>(k % 4) + 1; };
  s << "f " << v(0, 3) << " " << v(0, 2) << " " << v(0, 1) << " " << v(0, 0) << "\n";
  for (std::size_t r = 0; r + 1 < rings.size(); ++r)
    for (int k = 0; k < 4; ++k) s << "f " << v(r, k) << " " << v(r, k + 1) << " " << v(r + 1, k + 1) << " " << v(r + 1, k) << "\n";
  const std::size_t top = rings.size() - 1;
  s << "f " << v(top, 0) << " " << v(top, 1) << " " << v(top, 2) << " " << v(top, 3) << "\n";
  return s.str();
}

struct Sliced {
  std::string path, text;
  test::GcodeText g;
  std::map<std::string, std::string> settings;  // ;SETTING key = value
};

// `hatch3d slice` with the generic Marlin profile (no nozzle offsets: both tools print in one
// frame), no prime tower or skirt, 0.2 mm layers, and `options`.
Sliced slice(const std::string& mesh, const std::string& options, const std::string& name) {
  Sliced s;
  const std::string dir = test::out_dir("_" + name);
  std::filesystem::create_directories(dir);
  s.path = dir + "/" + name + ".gcode";
  const test::CliRun r = test::run_cli("slice -q " + test::quoted(mesh) + " -o " + test::quoted(s.path) +
                                       " --profile generic-dual-marlin --set layer_height=0.2 --set first_layer_height=0.2"
                                       " --set prime_tower=false --set skirt_loops=0 " +
                                       options);
  EXPECT_EQ(r.code, 0) << r.err;
  s.text = test::slurp(s.path);
  s.g = test::read_moves(s.text);
  std::istringstream in(s.text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(";SETTING ", 0) != 0) continue;
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) s.settings[line.substr(9, eq - 9)] = line.substr(eq + 3);
  }
  return s;
}

double setting(const Sliced& s, const std::string& key) {
  const auto it = s.settings.find(key);
  EXPECT_NE(it, s.settings.end()) << key;
  return it == s.settings.end() ? NAN : std::stod(it->second);
}

// Per layer, the outer wall's extent in x and y (bed coordinates of its moves' ends).
struct Extent {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  std::vector<std::array<double, 2>> points;
  int tool = -1;
  double half(int axis) const { return 0.5 * (hi[axis] - lo[axis]); }
  double centre(int axis) const { return 0.5 * (hi[axis] + lo[axis]); }
};

std::map<int, Extent> outer_walls(const test::GcodeText& g) {
  std::map<int, Extent> out;
  for (const test::GMove& m : g.moves) {
    if (m.layer < 0 || m.feature != "WALL-OUTER" || !m.extrudes()) continue;
    Extent& e = out[m.layer];
    e.tool = m.tool;
    for (const auto& p : {std::array<double, 2>{m.x0, m.y0}, std::array<double, 2>{m.x, m.y}}) {
      for (int a = 0; a < 2; ++a) e.lo[a] = std::min(e.lo[a], p[a]), e.hi[a] = std::max(e.hi[a], p[a]);
      e.points.push_back(p);
    }
  }
  return out;
}

// gcoder reads the file and counts the layers our scan saw.
void gcoder_agrees(const Sliced& s) {
  if (!test::printrun_available() && test::printrun_may_be_missing()) return;
  const nlohmann::json j = test::read_gcode(s.path);
  ASSERT_FALSE(j.empty());
  int last = -1;
  for (const test::GMove& m : s.g.moves)
    if (m.extrudes()) last = std::max(last, m.layer);
  EXPECT_EQ(j["layers"].get<int>(), last + 1);
}

// ---- Eq. 2's |nz| ----

// Two square pyramids base to base (45 degree faces: the layers' outlines are h apart): below the
// equator every face looks down, above it up. Uniformly light (tone 0.8, the paper's tone model:
// white share 0.8), hatched with eq. 2 alone (hatch_blend sum, k = 1). Seen from above, a layer
// of the upper half shows its top band out to the layer above; seen from below, a layer of the
// lower half its bottom band out to the layer below. Both ways the white bands must make up 0.8
// of what shows: white layers stick out. The signed nz of the paper's text pulls the white layers
// in below the equator: 0.2 there.
TEST(PinnedEndToEnd, Eq2SlopesFacingUpAndDownShowTheToneInTheirLayersBands) {
  HATCH3D_REQUIRE_PRINTRUN();
  const std::string mesh = test::write_temp("bipyramid.obj", square_solid({{0, 4}, {6, 10}, {12, 4}}));
  const double L = 0.8;
  const Sliced s = slice(mesh,
                         "--set tone_model=paper --set default_grey=0.8 --set hatch_blend=sum --set vertical_hatching=false"
                         " --set diagonal_weight=1",
                         "bipyramid");
  gcoder_agrees(s);
  const auto walls = outer_walls(s.g);
  ASSERT_EQ(walls.size(), 60u);  // 12 mm at 0.2 mm
  std::map<int, double> half;    // per layer: the wall's half-width, both axes alike
  for (const auto& [layer, e] : walls) {
    EXPECT_NEAR(e.half(0), e.half(1), kRound) << "layer " << layer;
    half[layer] = 0.5 * (e.half(0) + e.half(1));
  }
  // Bands of the layers sliced at 0.1 + 0.2 i: i = 0..29 below the equator (z = 6), 30..59 above;
  // 28 on each side, as many white as black.
  double white_up = 0, all_up = 0, white_down = 0, all_down = 0;
  for (int i = 2; i < 58; ++i) {
    const bool white = walls.at(i).tool == 1;  // the light filament's tool (the profile's extruder 1)
    if (i >= 30) {
      const double band = half[i] - half[i + 1];  // seen from above: beyond the layer above
      white_up += white ? band : 0;
      all_up += band;
    } else {
      const double band = half[i] - half[i - 1];  // seen from below: beyond the layer below
      white_down += white ? band : 0;
      all_down += band;
    }
  }
  ASSERT_GT(all_up, 0);
  ASSERT_GT(all_down, 0);
  EXPECT_NEAR(white_up / all_up, L, 0.005) << "white share of the bands facing up";
  EXPECT_NEAR(white_down / all_down, L, 0.005) << "white share of the bands facing down";
}

// hatch-outlines of a real model of ../shared/data with 0.2 mm layers, the paper's tone model, a
// uniform tone 0.8 and eq. 2 alone (plus `options`): its hatched.json.
nlohmann::json hatched_real_model(const std::string& mesh, const std::string& name, const char* scale, const std::string& options) {
  const std::string dir = test::out_dir(std::string("_") + (name.c_str() + 9));
  const test::CliRun r = test::run_cli("hatch-outlines -q " + test::quoted(mesh) + " -o " + test::quoted(dir) + " --scale " + scale +
                                       " --set layer_height=0.2 --set first_layer_height=0.2"
                                       " --set tone_model=paper --set default_grey=0.8 --set hatch_blend=sum"
                                       " --set vertical_hatching=false" + options);
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? nlohmann::json::parse(test::slurp(dir + "/hatched.json")) : nlohmann::json();
}

// Real models without texture (every face the default grey), of ../shared/data: hatched for a
// light tone with eq. 2 alone, every white layer is pushed out and every black one pulled in,
// wherever the surface faces: hatched.json's offsets of white layers never fall below C, those of
// black layers never rise above it. Each model has overhangs (faces looking down) on many layers.
TEST(PinnedEndToEnd, Eq2UniformlyLightRealModelsPushWhiteLayersOutOnOverhangsToo) {
  // Scaled to 20 mm high (the files have no unit).
  for (const auto& [name, scale] : {std::pair{"geometry/elephant.off", "33.2"}, std::pair{"geometry/femur.off", "20"}}) {
    SCOPED_TRACE(name);
    const std::string mesh = test::shared_data(name);
    HATCH3D_REQUIRE_SHARED(mesh);
    const auto j = hatched_real_model(mesh, name, scale, "");
    ASSERT_FALSE(j.is_null());
    const double c = j["settings"]["static_offset_mm"].get<double>();
    std::size_t layers = 0;
    for (const auto& l : j["layers"]) {
      if (l["min_offset_mm"].is_null()) continue;
      ++layers;
      const double lo = l["min_offset_mm"].get<double>(), hi = l["max_offset_mm"].get<double>();
      if (l["colour"] == "white") {
        EXPECT_GE(lo, c - 1e-12) << "white layer " << l["index"] << " pulled in somewhere";
      } else {
        EXPECT_LE(hi, c + 1e-12) << "black layer " << l["index"] << " pushed out somewhere";
      }
    }
    EXPECT_GT(layers, 90u);
  }
}

// ---- Eq. 2's clamp ----

// A 40 mm square slab with a roof sloping 5 degrees (its normals 85 degrees from horizontal: eq.
// 2's slope |nz| / |n_xy| = tan 85 = 11.4) up to a 6 mm flat top. With max_slope 80 the roof's
// layers get the offset of an 80 degree surface, C +- 1/2 (2L - 1) h tan 80, each layer measured
// against the roof's section at its slicing plane (z = 0.1 + 0.2 i).
TEST(PinnedEndToEnd, Eq2ARoofFlatterThanMaxSlopeGetsMaxSlopesOffsetNoMore) {
  HATCH3D_REQUIRE_PRINTRUN();
  const double tan5 = std::tan(5 * kPi / 180), rise = 17 * tan5;  // from half-width 20 to 3
  const std::string mesh = test::write_temp("roof.obj", square_solid({{0, 20}, {2, 20}, {2 + rise, 3}}));
  const double L = 0.8, h = 0.2;
  const Sliced s = slice(mesh,
                         "--set tone_model=paper --set default_grey=0.8 --set hatch_blend=sum --set vertical_hatching=false"
                         " --set diagonal_weight=1 --set max_slope=80",
                         "roof");
  gcoder_agrees(s);
  const double c = setting(s, "static_offset"), w = setting(s, "line_width");
  const double cap = 0.5 * (2 * L - 1) * h * std::tan(setting(s, "max_slope") * kPi / 180);
  std::size_t roof_layers = 0;
  for (const auto& [layer, e] : outer_walls(s.g)) {
    const double z = 0.1 + h * layer;
    if (z <= 2) continue;  // the slab's vertical sides: eq. 2 gives C there
    const double section = 20 - (z - 2) / tan5;
    const double offset = 0.5 * (e.half(0) + e.half(1)) + 0.5 * w - section;
    const double want = c + (e.tool == 1 ? cap : -cap);
    EXPECT_NEAR(offset, want, kRound) << "layer " << layer << " (tool " << e.tool << ")";
    ++roof_layers;
  }
  EXPECT_GE(roof_layers, 6u);
}

// Real models: hatched.json's offsets, with max_slope 60 (many of the models' faces are flatter),
// stay within C +- 1/2 (2L - 1) h tan 60 on every layer, and the bound is reached.
TEST(PinnedEndToEnd, Eq2RealModelsOffsetsStayWithinTheMaxSlopeBound) {
  for (const auto& [name, scale] : {std::pair{"geometry/bunny00.off", "25.9"}, std::pair{"geometry/fandisk.off", "20"}}) {
    SCOPED_TRACE(name);
    const std::string mesh = test::shared_data(name);
    HATCH3D_REQUIRE_SHARED(mesh);
    const auto j = hatched_real_model(mesh, name, scale, " --set diagonal_weight=1 --set max_slope=60");
    ASSERT_FALSE(j.is_null());
    const double c = j["settings"]["static_offset_mm"].get<double>();
    const double bound = 0.5 * (2 * 0.8 - 1) * 0.2 * std::tan(60 * kPi / 180);
    double widest = 0;
    for (const auto& l : j["layers"]) {
      if (l["min_offset_mm"].is_null()) continue;
      const double lo = l["min_offset_mm"].get<double>(), hi = l["max_offset_mm"].get<double>();
      EXPECT_GE(lo, c - bound - 1e-12) << "layer " << l["index"];
      EXPECT_LE(hi, c + bound + 1e-12) << "layer " << l["index"];
      widest = std::max({widest, hi - c, c - lo});
    }
    EXPECT_NEAR(widest, bound, 1e-9) << "some face is flatter than max_slope";
  }
}

// ---- The bevel rule ----

// The print's reach beyond the model's corners, along each corner's bisector: the outer wall's
// farthest point there plus half a line, less the model corner's distance from the centre.
// `model_half` is the section's half-width (each layer of a box has the same).
std::vector<double> corner_reaches(const Extent& e, double model_half, double line_width) {
  std::vector<double> reach;
  const double cx = e.centre(0), cy = e.centre(1);
  for (const auto& [sx, sy] : {std::pair{1, 1}, std::pair{-1, 1}, std::pair{-1, -1}, std::pair{1, -1}}) {
    double far = -INFINITY;
    for (const auto& p : e.points) far = std::max(far, (sx * (p[0] - cx) + sy * (p[1] - cy)) / std::sqrt(2.0));
    reach.push_back(far + 0.5 * line_width - std::sqrt(2.0) * model_half);
  }
  return reach;
}

// Boxes with square corners (the bundled cube, and the glTF box of ../shared/data at 20 mm), every
// outline moved out by a static offset C = 0.4 mm and nothing else. Mitred, a right-angle corner
// would stick out C sqrt 2 beyond the model; DESIGN.md's bevel rule cuts it where the miter would
// leave b = 1.1 times the offset, so the print's corner reaches at most b C beyond the model's.
// The reference print without hatching gives the model's section (its walls are half a line
// inside it); the offset's own size is measured on the flat sides. With b = 1.5 (above sqrt 2)
// the miter stays: the same measurement then sees the mitred reach.
TEST(PinnedEndToEnd, BevelledCornersReachAtMostTheBevelRatioTimesTheOffset) {
  HATCH3D_REQUIRE_PRINTRUN();
  struct Model {
    std::string path, scale;
  };
  for (const Model& model : {Model{test::project_data("samples/cube/cube.obj"), "1"},
                             Model{test::shared_data("textured/box_gltf/BoxTextured.gltf"), "20 --unit mm"}}) {
    SCOPED_TRACE(model.path);
    if (!std::filesystem::exists(model.path)) continue;
    const std::string common = "--scale " + model.scale + " --set vertical_hatching=false --set diagonal_hatching=false"
                               " --set static_offset=0.4 --set horizontal_hatching=false";
    const std::string stem = std::filesystem::path(model.path).stem().string();
    const Sliced plain = slice(model.path, "--scale " + model.scale + " --no-hatching", "plain_" + stem);
    const Sliced bevelled = slice(model.path, common + " --set bevel_ratio=1.1", "bevelled_" + stem);
    const Sliced mitred = slice(model.path, common + " --set bevel_ratio=1.5", "mitred_" + stem);
    gcoder_agrees(bevelled);
    const double w = setting(bevelled, "line_width");
    const auto plain_walls = outer_walls(plain.g), bevelled_walls = outer_walls(bevelled.g), mitred_walls = outer_walls(mitred.g);
    ASSERT_GE(plain_walls.size(), 90u);
    std::size_t checked = 0;
    for (const auto& [layer, p] : plain_walls) {
      if (!bevelled_walls.count(layer) || !mitred_walls.count(layer)) continue;
      SCOPED_TRACE("layer " + std::to_string(layer));
      const double model_half = 0.5 * (p.half(0) + p.half(1)) + 0.5 * w;
      const Extent& b = bevelled_walls.at(layer);
      const double offset = 0.5 * (b.half(0) + b.half(1)) + 0.5 * w - model_half;
      EXPECT_NEAR(offset, 0.4, kRound) << "the flat sides move by C";
      for (const double reach : corner_reaches(b, model_half, w)) EXPECT_LE(reach, 1.1 * offset + kRound);
      const double miter = std::sqrt(2.0) * offset - (std::sqrt(2.0) - 1) * 0.5 * w;  // a round bead at a mitred corner
      for (const double reach : corner_reaches(mitred_walls.at(layer), model_half, w)) EXPECT_NEAR(reach, miter, kRound);
      ++checked;
    }
    EXPECT_GE(checked, 90u);
  }
}

// ---- Eq. 5's clamp ----

// Horizontal hatching prints each skin segment at the speed that keeps the flow c constant,
// v = c / A(w), clamped to [min_speed, max_speed]. The outermost skins (first and top layer) of a
// box textured on every face (the glTF box of ../shared/data: a logo on white; the bundled cube:
// digits) ask for wide and for thin lines; with min_speed 20 and max_speed 40 mm/s both limits
// are met (first_layer_speed 40 keeps the first layer's own limit out of it). Read back from the
// G-code: every skin move there runs within the limits; where it runs between them, the filament
// it feeds per second times the filament's cross-section is c; at the upper limit (thin beads)
// the flow is less, at the lower (wide beads) more.
TEST(PinnedEndToEnd, HatchedSkinRunsAtConstantFlowWithinTheSpeedLimits) {
  HATCH3D_REQUIRE_PRINTRUN();
  struct Model {
    std::string path, scale;
  };
  for (const Model& model : {Model{test::shared_data("textured/box_gltf/BoxTextured.gltf"), "20 --unit mm"},
                             Model{test::project_data("samples/cube/cube.obj"), "1"}}) {
    SCOPED_TRACE(model.path);
    if (!std::filesystem::exists(model.path)) continue;
    const Sliced s = slice(model.path, "--scale " + model.scale + " --set min_speed=20 --set max_speed=40 --set first_layer_speed=40",
                           "skin_" + std::filesystem::path(model.path).stem().string());
    gcoder_agrees(s);
    const double lo = setting(s, "min_speed"), hi = setting(s, "max_speed"), c = setting(s, "hatch_flow");
    int top = -1;
    for (const test::GMove& m : s.g.moves)
      if (m.extrudes() && m.feature == "TOP-SKIN") top = std::max(top, m.layer);
    ASSERT_GT(top, 0);
    const double feed_step = 0.1 / 60;  // F is printed in 0.1 mm/min
    std::size_t at_lo = 0, at_hi = 0, between = 0;
    for (const test::GMove& m : s.g.moves) {
      // The hatched skins: the bottom layer's (SKIN) and the top's (TOP-SKIN).
      if (!((m.layer == 0 && m.feature == "SKIN") || (m.layer == top && m.feature == "TOP-SKIN")) || !m.extrudes()) continue;
      const double d = setting(s, "extruder" + std::to_string(m.tool) + ".filament_diameter");
      EXPECT_GE(m.feed, lo - feed_step) << "line " << m.line;
      EXPECT_LE(m.feed, hi + feed_step) << "line " << m.line;
      if (m.xy_length() < 0.2) continue;  // E is rounded to 10 nm of filament: too coarse for short moves
      const double flow = m.de / m.xy_length() * m.feed * kPi * d * d / 4;
      if (std::abs(m.feed - hi) <= feed_step) {
        ++at_hi;
        EXPECT_LE(flow, c * 1.02) << "line " << m.line;
      } else if (std::abs(m.feed - lo) <= feed_step) {
        ++at_lo;
        EXPECT_GE(flow, c * 0.98) << "line " << m.line;
      } else {
        ++between;
        EXPECT_NEAR(flow, c, 0.02 * c) << "line " << m.line;
      }
    }
    EXPECT_GT(at_lo, 0u);
    EXPECT_GT(at_hi, 0u);
    EXPECT_GT(between, 0u);
  }
}

}  // namespace
}  // namespace hatch3d
