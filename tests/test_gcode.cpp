// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 6, G-code: the written file read back by an independent parser (printrun's gcoder, via
// tests/gcode_read.py) agrees with the plan and with the summary; the time estimate agrees with
// hand-worked motion; bad machines and plans are refused without leaving a file behind.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "gcode/gcode.h"
#include "gcoder.h"
#include "toolpath/toolpath.h"

namespace hatch3d {
namespace {

namespace fs = std::filesystem;
using gcode::EmitSummary;
using gcode::Machine;
using toolpath::Feature;
using toolpath::LayerPlan;
using toolpath::Path;
using toolpath::Vec2;

constexpr double kPi = 3.14159265358979323846;

// A path through `points` with one width and speed for every segment.
Path path_of(std::vector<Vec2> points, bool closed, Feature feature, double width, double speed, bool retract = true) {
  Path p;
  p.feature = feature;
  p.closed = closed;
  p.points = std::move(points);
  p.width.assign(p.segment_count(), width);
  p.speed.assign(p.segment_count(), speed);
  p.retract = retract;
  return p;
}

// A square loop centred on (cx, cy), counter-clockwise from its lower left corner.
Path square(double cx, double cy, double side, Feature feature, double width, double speed, bool retract = true) {
  const double h = side / 2;
  return path_of({{cx - h, cy - h}, {cx + h, cy - h}, {cx + h, cy + h}, {cx - h, cy + h}}, true, feature, width, speed,
                 retract);
}

constexpr double kHeight = 0.2, kWidth = 0.4;

// The test part: a 20 mm square wall (outer and inner loop) and a little infill, with a 6 mm
// prime tower beside it printed first, on `tools.size()` layers; layer i prints with tools[i]
// (-1: an empty layer).
std::vector<LayerPlan> tower(const std::vector<int>& tools) {
  std::vector<LayerPlan> layers;
  for (std::size_t i = 0; i < tools.size(); ++i) {
    LayerPlan l;
    l.index = i;
    l.z = kHeight * static_cast<double>(i + 1);
    l.height = kHeight;
    l.extruder = tools[i] < 0 ? 0 : tools[i];
    l.colour = l.extruder == 0 ? hatch::Colour::black : hatch::Colour::white;
    if (tools[i] >= 0) {
      l.paths.push_back(square(25, 0, 6, Feature::prime_tower, kWidth, 30));
      l.paths.push_back(square(0, 0, 20, Feature::wall_outer, kWidth, 15));
      Path inner = square(0, 0, 20 - 2 * kWidth, Feature::wall_inner, kWidth, 25, false);
      inner.travel_via = {{-9.8, -9.8}};
      l.paths.push_back(inner);
      // Infill with a width-0 step between its two lines: a G1 without E.
      Path fill = path_of({{-9, -5}, {9, -5}, {9, 5}, {-9, 5}}, false, Feature::fill, kWidth, 40, false);
      fill.width[1] = 0;
      l.paths.push_back(fill);
    }
    layers.push_back(std::move(l));
  }
  return layers;
}

std::vector<int> alternating(std::size_t n) {
  std::vector<int> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<int>(i % 2);
  return t;
}

Machine dual_machine() {
  Machine m;
  m.extruders[1].offset_x = 18;  // as an Ultimaker 3's second nozzle
  m.extruders[1].offset_y = 0.5;
  m.extruders[1].filament_diameter = 2.85;  // a different filament: E per mm must follow it
  m.z_hop = 0.5;
  return m;
}

std::string temp_file(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) / ("hatch3d_gcode_" + std::string(info->name()));
  fs::create_directories(dir);
  fs::remove(dir / name);  // TempDir outlives the run: start clean
  return (dir / name).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

double filament_area(const gcode::Extruder& x) { return kPi * 0.25 * x.filament_diameter * x.filament_diameter; }

// The plan's extruding extent in bed coordinates: + origin - the nozzle offset of each layer's tool.
std::array<double, 4> bed_extent(const std::vector<LayerPlan>& layers, const Machine& m) {
  std::array<double, 4> box{1e9, 1e9, -1e9, -1e9};
  for (const LayerPlan& l : layers) {
    const auto& x = m.extruders[static_cast<std::size_t>(l.extruder)];
    for (const Path& p : l.paths) {
      for (const Vec2& q : p.points) {
        const double bx = q[0] + m.origin_x - x.offset_x, by = q[1] + m.origin_y - x.offset_y;
        box = {std::min(box[0], bx), std::min(box[1], by), std::max(box[2], bx), std::max(box[3], by)};
      }
    }
  }
  return box;
}

TEST(Gcode, GcoderReadsTheLayersToolsAndExtentOfTheAlternatingTower) {
  HATCH3D_REQUIRE_PRINTRUN();
  const Machine m = dual_machine();
  const auto layers = tower(alternating(10));
  const std::string file = temp_file("tower.gcode");
  const EmitSummary s = gcode::write_gcode(file, layers, m, {});
  const nlohmann::json g = test::read_gcode(file);
  ASSERT_FALSE(g.empty());

  EXPECT_EQ(g["layers"], 10);
  EXPECT_EQ(g["counts"]["comment_LAYER"], 10);
  EXPECT_EQ(s.layers, 10u);
  // One height per layer, going up, each printed by that layer's tool alone.
  ASSERT_EQ(g["extrusion_z"].size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_NEAR(g["extrusion_z"][i].get<double>(), layers[i].z, 1e-9) << "layer " << i;
    EXPECT_EQ(g["extrusion_tools"][i], nlohmann::json::array({static_cast<int>(i % 2)})) << "layer " << i;
  }
  // One T per change plus the first tool's in the start code.
  EXPECT_EQ(s.tool_changes, 9u);
  EXPECT_EQ(g["counts"]["T"]["T0"].get<int>() + g["counts"]["T"]["T1"].get<int>(), 1 + 9);
  EXPECT_EQ(g["counts"]["T"]["T0"], 5);
  EXPECT_EQ(g["counts"]["T"]["T1"], 5);
  // Absolute E, declared once; E restarts for each tool.
  EXPECT_EQ(g["counts"]["M82"], 1);
  EXPECT_EQ(g["counts"]["M83"], 0);
  EXPECT_EQ(g["nan_words"], 0);

  const auto box = bed_extent(layers, m);
  EXPECT_NEAR(g["bbox_x"][0].get<double>(), box[0], 1e-3);
  EXPECT_NEAR(g["bbox_y"][0].get<double>(), box[1], 1e-3);
  EXPECT_NEAR(g["bbox_x"][1].get<double>(), box[2], 1e-3);
  EXPECT_NEAR(g["bbox_y"][1].get<double>(), box[3], 1e-3);
  EXPECT_NEAR(s.min[0], box[0], 1e-3);
  EXPECT_NEAR(s.min[1], box[1], 1e-3);
  EXPECT_NEAR(s.max[0], box[2], 1e-3);
  EXPECT_NEAR(s.max[1], box[3], 1e-3);
  EXPECT_NEAR(s.min[2], kHeight, 1e-9);
  EXPECT_NEAR(s.max[2], 10 * kHeight, 1e-9);
}

// E per mm and filament per tool, for absolute and relative E.
void check_filament(bool relative) {
  Machine m = dual_machine();
  m.relative_e = relative;
  m.extruders[1].prime_after_change = 0.5;
  const auto layers = tower(alternating(10));
  const std::string file = temp_file(relative ? "relative.gcode" : "absolute.gcode");
  const EmitSummary s = gcode::write_gcode(file, layers, m, {});
  const nlohmann::json g = test::read_gcode(file);
  ASSERT_FALSE(g.empty());
  for (int t = 0; t < 2; ++t) {
    const auto& x = m.extruders[static_cast<std::size_t>(t)];
    const double gcoder_mm = g["filament_mm_per_tool"][static_cast<std::size_t>(t)];
    EXPECT_NEAR(gcoder_mm, s.filament_mm[static_cast<std::size_t>(t)], 0.005 * s.filament_mm[static_cast<std::size_t>(t)])
        << "tool " << t;
    EXPECT_NEAR(s.filament_mm3[static_cast<std::size_t>(t)], s.filament_mm[static_cast<std::size_t>(t)] * filament_area(x),
                1e-9);
    // Every extruding move: bead cross-section (eq. 5) over the filament's.
    const double expected = toolpath::bead_area(kWidth, kHeight) / filament_area(x);
    const auto& r = g["e_per_mm"][std::to_string(t)];
    EXPECT_NEAR(r[0].get<double>(), expected, 0.005 * expected) << "tool " << t << " (least E per mm)";
    EXPECT_NEAR(r[1].get<double>(), expected, 0.005 * expected) << "tool " << t << " (most E per mm)";
  }
  EXPECT_GT(s.filament_mm[0], 0);
  EXPECT_GT(s.filament_mm[1], 0);
  if (relative) {
    EXPECT_EQ(g["counts"]["M83"], 1);
    EXPECT_EQ(g["counts"]["M82"], 0);
    EXPECT_EQ(g["counts"]["G92_E0"], 10) << "one E reset per layer";
  } else {
    EXPECT_EQ(g["counts"]["M82"], 1);
    EXPECT_EQ(g["counts"]["M83"], 0);
  }
}

TEST(Gcode, ExtrusionPerMillimetreIsTheBeadOverTheFilamentAbsoluteE) {
  HATCH3D_REQUIRE_PRINTRUN();
  check_filament(false);
}

TEST(Gcode, ExtrusionPerMillimetreIsTheBeadOverTheFilamentRelativeE) {
  HATCH3D_REQUIRE_PRINTRUN();
  check_filament(true);
}

TEST(Gcode, OneToolCommandPerChangeAndEmptyLayersKeepTheTool) {
  HATCH3D_REQUIRE_PRINTRUN();
  const Machine m = dual_machine();
  // Changes before layers 2 and 5 only; the empty layer 3 (planned for tool 0) changes nothing.
  auto layers = tower({0, 0, 1, -1, 1, 0});
  layers[3].extruder = 0;
  const std::string file = temp_file("changes.gcode");
  const EmitSummary s = gcode::write_gcode(file, layers, m, {});
  const nlohmann::json g = test::read_gcode(file);
  ASSERT_FALSE(g.empty());
  EXPECT_EQ(s.tool_changes, 2u);
  EXPECT_EQ(g["counts"]["T"]["T0"], 2);
  EXPECT_EQ(g["counts"]["T"]["T1"], 1);
  EXPECT_EQ(g["counts"]["M109"], 1 + 2) << "the start's wait and one per change";
  EXPECT_EQ(g["layers"], 5);
  EXPECT_EQ(g["counts"]["comment_LAYER"], 6);
  const std::vector<int> tools = {0, 0, 1, 1, 0};
  ASSERT_EQ(g["extrusion_tools"].size(), tools.size());
  for (std::size_t i = 0; i < tools.size(); ++i) EXPECT_EQ(g["extrusion_tools"][i][0], tools[i]);
}

TEST(Gcode, MarlinHeaderAndTimeElapsedMatchTheSummary) {
  HATCH3D_REQUIRE_PRINTRUN();
  const Machine m = dual_machine();
  const auto layers = tower(alternating(6));
  const std::string file = temp_file("marlin.gcode");
  gcode::JobInfo job;
  job.sources = {{"tower.obj", ""}};
  job.settings = {"layer_height = 0.2", "wall_count = 2"};
  const EmitSummary s = gcode::write_gcode(file, layers, m, job);
  const nlohmann::json g = test::read_gcode(file);
  ASSERT_FALSE(g.empty());
  const auto& h = g["header"];
  EXPECT_EQ(h["FLAVOR"], "Marlin");
  EXPECT_EQ(h["TIME"], std::to_string(std::llround(s.time_s)));
  EXPECT_EQ(h["Layer height"], " 0.2");
  EXPECT_NEAR(std::stod(h["Filament used"].get<std::string>()), s.filament_mm[0] / 1000, 1e-5);
  EXPECT_NEAR(std::stod(h["MINX"].get<std::string>()), s.min[0], 1e-3);
  EXPECT_NEAR(std::stod(h["MAXY"].get<std::string>()), s.max[1], 1e-3);
  EXPECT_NEAR(std::stod(h["MAXZ"].get<std::string>()), s.max[2], 1e-3);
  // Cumulative time at the end of each layer, ending at the total.
  const auto& t = g["time_elapsed"];
  ASSERT_EQ(t.size(), 6u);
  double sum = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    sum += s.layer_time_s[i];
    EXPECT_NEAR(t[i].get<double>(), sum, 1e-6);
  }
  EXPECT_NEAR(t[5].get<double>(), s.time_s, 1e-6);
  const std::string text = slurp(file);
  EXPECT_EQ(count(text, ";SETTING layer_height = 0.2\n"), 1u);
  EXPECT_EQ(count(text, ";Source: tower.obj\n"), 1u);
  EXPECT_EQ(count(text, "\n;LAYER_COUNT:6\n"), 1u);
  EXPECT_EQ(s.lines, lines_of(text).size());
  EXPECT_EQ(g["lines"], s.lines);
}

TEST(Gcode, GriffinHeaderHasCurasFieldsWithTheSummarysNumbers) {
  HATCH3D_REQUIRE_PRINTRUN();
  Machine m = dual_machine();
  m.flavour = gcode::Flavour::griffin;
  m.name = "Ultimaker 3";
  m.extruders[0].name = "AA 0.4";
  m.extruders[1].initial_temperature = 200;
  const auto layers = tower(alternating(4));
  const std::string file = temp_file("um3.gcode");
  const EmitSummary s = gcode::write_gcode(file, layers, m, {});
  const std::string text = slurp(file);
  ASSERT_EQ(text.rfind(";START_OF_HEADER\n;HEADER_VERSION:0.1\n;FLAVOR:Griffin\n", 0), 0u);
  EXPECT_EQ(count(text, "\n;END_OF_HEADER\n"), 1u);
  const nlohmann::json g = test::read_gcode(file);
  ASSERT_FALSE(g.empty());
  const auto& h = g["header"];
  EXPECT_EQ(h["GENERATOR.NAME"], "hatch3d");
  EXPECT_TRUE(h.contains("GENERATOR.VERSION"));
  EXPECT_TRUE(std::regex_match(h["GENERATOR.BUILD_DATE"].get<std::string>(), std::regex(R"(\d{4}-\d\d-\d\d)")));
  EXPECT_EQ(h["TARGET_MACHINE.NAME"], "Ultimaker 3");
  EXPECT_EQ(h["EXTRUDER_TRAIN.0.INITIAL_TEMPERATURE"], "210");
  EXPECT_EQ(h["EXTRUDER_TRAIN.1.INITIAL_TEMPERATURE"], "200");
  for (int t = 0; t < 2; ++t) {
    const std::string p = "EXTRUDER_TRAIN." + std::to_string(t) + ".";
    EXPECT_EQ(h[p + "MATERIAL.VOLUME_USED"], std::to_string(std::llround(s.filament_mm3[static_cast<std::size_t>(t)])));
    EXPECT_EQ(h[p + "NOZZLE.DIAMETER"], "0.4");
  }
  EXPECT_EQ(h["EXTRUDER_TRAIN.0.NOZZLE.NAME"], "AA 0.4");
  EXPECT_EQ(h["EXTRUDER_TRAIN.1.NOZZLE.NAME"], "unknown");
  EXPECT_EQ(h["BUILD_PLATE.INITIAL_TEMPERATURE"], "60");
  EXPECT_EQ(h["PRINT.TIME"], std::to_string(std::llround(s.time_s)));
  EXPECT_EQ(h["PRINT.GROUPS"], "1");
  const char* axes = "XYZ";
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(std::stod(h[std::string("PRINT.SIZE.MIN.") + axes[a]].get<std::string>()), s.min[static_cast<std::size_t>(a)], 1e-3);
    EXPECT_NEAR(std::stod(h[std::string("PRINT.SIZE.MAX.") + axes[a]].get<std::string>()), s.max[static_cast<std::size_t>(a)], 1e-3);
  }
  EXPECT_NEAR(g["bbox_x"][0].get<double>(), s.min[0], 1e-3);
  EXPECT_NEAR(g["bbox_x"][1].get<double>(), s.max[0], 1e-3);
  const std::string uuid = h["SLICE_UUID"];
  EXPECT_TRUE(std::regex_match(uuid, std::regex("[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}"))) << uuid;
  EXPECT_EQ(g["layers"], 4);
}

TEST(Gcode, IdenticalInputGivesAByteIdenticalFile) {
  Machine m = dual_machine();
  m.flavour = gcode::Flavour::griffin;
  const auto layers = tower(alternating(4));
  const std::string a = temp_file("a.gcode"), b = temp_file("b.gcode"), c = temp_file("c.gcode");
  gcode::write_gcode(a, layers, m, {});
  gcode::write_gcode(b, layers, m, {});
  EXPECT_EQ(slurp(a), slurp(b));
  auto moved = layers;
  moved[2].paths[1].points[0][0] += 0.01;
  gcode::write_gcode(c, moved, m, {});
  const auto uuid = [](const std::string& text) { return text.substr(text.find(";SLICE_UUID:"), 49); };
  EXPECT_NE(uuid(slurp(a)), uuid(slurp(c))) << "the UUID follows the body";
}

// The UUID as the header states it: two FNV-1a runs (64-bit, two start values) over every byte
// after the header, mixed into version 8, variant 10xx form. Written here from that statement.
std::string uuid_of_body(const std::string& body) {
  std::uint64_t a = 14695981039346656037ull, b = 0x84222325cbf29ce4ull;
  for (const char c : body) {
    a = (a ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    b = (b ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  }
  b ^= a >> 29;
  char digits[33];
  std::snprintf(digits, sizeof digits, "%016llx%016llx", static_cast<unsigned long long>(a), static_cast<unsigned long long>(b));
  std::string d(digits);
  d[12] = '8';
  d[16] = "0123456789abcdef"[0x8 | ((b >> 60) & 0x3)];
  return d.substr(0, 8) + "-" + d.substr(8, 4) + "-" + d.substr(12, 4) + "-" + d.substr(16, 4) + "-" + d.substr(20, 12);
}

TEST(Gcode, TheUuidIsTheDigestOfAllAfterTheHeaderHoweverTheLayersEnd) {
  // The writer begins the digest while the layers come, from the start code the first layers
  // make likely: it must come out the same when the end proves that guess wrong (empty layers
  // at the top change the layer count, a tool first used late changes the start code) and when
  // the print is too short to guess.
  std::vector<std::pair<std::string, std::vector<int>>> cases;
  cases.emplace_back("every layer prints", alternating(40));
  std::vector<int> empty_top = alternating(40);
  empty_top[38] = empty_top[39] = -1;
  cases.emplace_back("empty layers at the top", empty_top);
  std::vector<int> late_tool(40, 0);
  late_tool[30] = 1;
  cases.emplace_back("the second tool from layer 30", late_tool);
  cases.emplace_back("five layers", alternating(5));
  for (const auto& [name, tools] : cases) {
    Machine m = dual_machine();
    m.flavour = gcode::Flavour::griffin;
    const std::string path = temp_file("u.gcode");
    gcode::write_gcode(path, tower(tools), m, {});
    const std::string text = slurp(path);
    const std::size_t uuid_at = text.find(";SLICE_UUID:");
    const std::size_t generated = text.find(";Generated with hatch3d ");
    ASSERT_NE(uuid_at, std::string::npos) << name;
    ASSERT_NE(generated, std::string::npos) << name;
    const std::size_t body = text.find('\n', generated) + 1;  // the job had no sources: nothing else in the header
    EXPECT_EQ(text.substr(uuid_at + 12, 36), uuid_of_body(text.substr(body))) << name;
  }
}

TEST(Gcode, EstimateEqualsTheWrittenSummary) {
  for (const bool relative : {false, true}) {
    Machine m = dual_machine();
    m.relative_e = relative;
    const auto layers = tower(alternating(8));
    const EmitSummary w = gcode::write_gcode(temp_file("w.gcode"), layers, m, {});
    const EmitSummary e = gcode::estimate_print(layers, m);
    EXPECT_EQ(e.layers, w.layers);
    EXPECT_EQ(e.tool_changes, w.tool_changes);
    EXPECT_EQ(e.lines, w.lines);
    EXPECT_EQ(e.time_s, w.time_s);
    EXPECT_EQ(e.feature_time_s, w.feature_time_s);
    EXPECT_EQ(e.travel_time_s, w.travel_time_s);
    EXPECT_EQ(e.retract_time_s, w.retract_time_s);
    EXPECT_EQ(e.tool_change_time_s, w.tool_change_time_s);
    EXPECT_EQ(e.filament_mm, w.filament_mm);
    EXPECT_EQ(e.filament_mm3, w.filament_mm3);
    EXPECT_EQ(e.layer_time_s, w.layer_time_s);
    EXPECT_EQ(e.min, w.min);
    EXPECT_EQ(e.max, w.max);
    EXPECT_EQ(e.retractions, w.retractions);
    // The parts add up to the whole.
    double parts = w.travel_time_s + w.retract_time_s + w.tool_change_time_s, layers_sum = 0;
    for (double t : w.feature_time_s) parts += t;
    for (double t : w.layer_time_s) layers_sum += t;
    EXPECT_NEAR(parts, w.time_s, 1e-9 * w.time_s);
    EXPECT_NEAR(layers_sum, w.time_s, 1e-9 * w.time_s);
    EXPECT_GT(w.feature_time_s[static_cast<std::size_t>(Feature::prime_tower)], 0);
    EXPECT_GT(w.retractions, 0u);
  }
}

// ---- Time estimate, worked by hand ----

Machine timing_machine(double acceleration, double jerk) {
  Machine m;
  m.acceleration = acceleration;
  m.jerk = jerk;
  return m;
}

// One layer with the given paths for tool 0.
std::vector<LayerPlan> one_layer(std::vector<Path> paths) {
  LayerPlan l;
  l.z = 0.2;
  l.height = 0.2;
  l.paths = std::move(paths);
  return {l};
}

TEST(Gcode, AStraightMoveAcceleratesCruisesAndDecelerates) {
  // 100 mm at 50 mm/s, 1000 mm/s^2, from rest to rest: 0.05 s to reach 50 mm/s over
  // 50^2 / 2000 = 1.25 mm, the same to stop, and 97.5 mm at 50 mm/s = 1.95 s: 2.05 s.
  const auto s = gcode::estimate_print(
      one_layer({path_of({{0, 0}, {100, 0}}, false, Feature::wall_outer, kWidth, 50)}), timing_machine(1000, 0));
  EXPECT_NEAR(s.feature_time_s[static_cast<std::size_t>(Feature::wall_outer)], 2.05, 1e-6);
}

TEST(Gcode, AMoveTooShortToReachItsSpeedIsATriangle) {
  // 2 mm at 50 mm/s would need 2.5 mm to speed up and stop: it peaks at sqrt(a L) = 44.7 mm/s
  // halfway, so t = 2 sqrt(L / a).
  const auto s = gcode::estimate_print(one_layer({path_of({{0, 0}, {2, 0}}, false, Feature::wall_outer, kWidth, 50)}),
                                       timing_machine(1000, 0));
  EXPECT_NEAR(s.feature_time_s[static_cast<std::size_t>(Feature::wall_outer)], 2 * std::sqrt(2.0 / 1000), 1e-9);
}

TEST(Gcode, RightAngleCornersAreSlowerThanAStraightLine) {
  // 100 mm in four 25 mm segments at 100 mm/s, 1000 mm/s^2, jerk 5 mm/s, from rest (after the
  // un-retraction) to rest. Straight, the junctions keep full speed: 0.1 + 0.1 + 90 / 100 = 1.1 s.
  // A square's corners change each axis by the whole speed, so they are taken at the jerk,
  // 5 mm/s: the first and last side take 0.1 + 0.095 + (25 - 5 - 4.9875) / 100 = 0.345125 s,
  // the middle ones 0.095 + 0.095 + (25 - 2 * 4.9875) / 100 = 0.34025 s.
  const Machine m = timing_machine(1000, 5);
  const auto wall = static_cast<std::size_t>(Feature::wall_outer);
  const auto line = gcode::estimate_print(
      one_layer({path_of({{0, 0}, {25, 0}, {50, 0}, {75, 0}, {100, 0}}, false, Feature::wall_outer, kWidth, 100)}), m);
  const auto loop = gcode::estimate_print(one_layer({square(0, 0, 25, Feature::wall_outer, kWidth, 100)}), m);
  EXPECT_NEAR(line.feature_time_s[wall], 1.1, 1e-9);
  EXPECT_NEAR(loop.feature_time_s[wall], 2 * 0.345125 + 2 * 0.34025, 1e-9);
  EXPECT_GT(loop.feature_time_s[wall], line.feature_time_s[wall]);
}

TEST(Gcode, SpeedLimitsOfTheMachineCapTheFeedrate) {
  // 100 mm asked at 200 mm/s on a machine limited to 100 mm/s: 0.1 + 0.1 + 90 / 100 s.
  Machine m = timing_machine(1000, 0);
  m.max_speed_xy = 100;
  const auto s = gcode::estimate_print(
      one_layer({path_of({{0, 0}, {100, 0}}, false, Feature::wall_outer, kWidth, 200)}), m);
  EXPECT_NEAR(s.feature_time_s[static_cast<std::size_t>(Feature::wall_outer)], 1.1, 1e-9);
}

TEST(Gcode, PreheatMakesToolChangesWaitOnlyWhenALayerIsShorterThanTheHeatUp) {
  Machine m = dual_machine();
  // 35 C from standby at 1.4 C/s: 25 s of heating before each change.
  const double heat = (m.extruders[1].print_temperature - m.extruders[1].standby_temperature) / 1.4;
  // Long layers (a 150 mm square at 5 mm/s is > 100 s): the next tool is hot in time.
  std::vector<LayerPlan> slow;
  for (int i = 0; i < 4; ++i) {
    LayerPlan l = one_layer({square(0, 0, 150, Feature::wall_outer, kWidth, 5)})[0];
    l.z = 0.2 * (i + 1);
    l.extruder = i % 2;
    slow.push_back(l);
  }
  const std::string file = temp_file("slow.gcode");
  const EmitSummary s = gcode::write_gcode(file, slow, m, {});
  EXPECT_NEAR(s.tool_change_time_s, 2.0 * 3, 1e-9) << "no waiting, only the fixed 2 s per change";
  // The pre-heat comes late in the layer before the change: after some printing, about
  // `heat` seconds before its end.
  const auto lines = lines_of(slurp(file));
  for (int layer = 0; layer < 3; ++layer) {
    const std::string next = "M104 T" + std::to_string((layer + 1) % 2) + " S210";
    std::size_t begin = 0, end = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (lines[i] == ";LAYER:" + std::to_string(layer)) begin = i;
      if (lines[i] == ";LAYER:" + std::to_string(layer + 1)) end = i;
    }
    std::size_t preheats = 0, printed_before = 0;
    for (std::size_t i = begin; i < end; ++i) {
      if (lines[i] == next) ++preheats;
      if (preheats == 0 && lines[i].find(" E") != std::string::npos && lines[i].rfind("G1 ", 0) == 0) ++printed_before;
    }
    EXPECT_EQ(preheats, 1u) << "layer " << layer;
    EXPECT_GT(printed_before, 0u) << "layer " << layer << ": pre-heat should not start at the layer's start";
  }
  EXPECT_GT(s.layer_time_s[0], heat);

  // Short layers (a few seconds): the pre-heat starts with the layer before the change, and
  // the change waits for the rest: 2 s + heat - (the moves of the layer before).
  // (Jerk 0 and no travel retraction: every lift starts and ends at rest.)
  m.jerk = 0;
  std::vector<LayerPlan> quick;
  for (int i = 0; i < 4; ++i) {
    LayerPlan l = one_layer({square(0, 0, 20, Feature::wall_outer, kWidth, 30, false)})[0];
    l.z = 0.2 * (i + 1);
    l.extruder = i % 2;
    quick.push_back(l);
  }
  const std::string quick_file = temp_file("quick.gcode");
  const EmitSummary q = gcode::write_gcode(quick_file, quick, m, {});
  // The pre-heat follows this layer's standby command for the same tool, not the other way round.
  const auto quick_lines = lines_of(slurp(quick_file));
  int layer = -1;
  std::map<int, std::string> last_m104;  // per layer: the last M104 for the next layer's tool
  for (const std::string& line : quick_lines) {
    if (line.rfind(";LAYER:", 0) == 0) layer = std::stoi(line.substr(7));
    if (layer >= 0 && line.rfind("M104 T" + std::to_string((layer + 1) % 2) + " ", 0) == 0) last_m104[layer] = line;
  }
  for (int l = 0; l < 3; ++l) EXPECT_EQ(last_m104[l], "M104 T" + std::to_string((l + 1) % 2) + " S210") << "layer " << l;
  // In a layer that starts with a change, the pre-heat can only follow the standby command,
  // after the old tool's 16 mm retraction at 25 mm/s and the 0.2 mm lift at 10 mm/s (3000 mm/s^2:
  // 1/300 s and 1/60 mm to reach 10 mm/s, twice, and the rest at 10 mm/s).
  const double before_standby = 16.0 / 25 + 2.0 / 300 + (0.2 - 2.0 / 60) / 10;
  double change = 0, total = 0;  // change: the tool change part of layer i
  for (std::size_t i = 1; i < 4; ++i) {
    const double heating = q.layer_time_s[i - 1] - change - (i > 1 ? before_standby : 0);
    ASSERT_LT(heating, heat);
    change = 2 + heat - heating;
    total += change;
  }
  EXPECT_NEAR(q.tool_change_time_s, total, 1e-9);
}

// ---- Text ----

TEST(Gcode, NumbersAreRoundedOnceWithoutNegativeZeroOrNaN) {
  Machine m = dual_machine();
  m.origin_x = 0, m.origin_y = 0;
  m.extruders[1].offset_x = m.extruders[1].offset_y = 0;
  // Points a hair below zero round to 0 (and fit the bed); coordinates with many digits.
  auto layers = one_layer({path_of({{5, -0.0004}, {10.123456789, 0.0002}, {-0.0001, 20.98765}}, false,
                                   Feature::wall_outer, 0.37, 21.123)});
  const std::string file = temp_file("numbers.gcode");
  gcode::write_gcode(file, layers, m, {});
  const std::regex word(R"(([XYZEF])(-?\d+)(?:\.(\d+))?)");
  std::size_t moves = 0;
  for (const std::string& line : lines_of(slurp(file))) {
    if (line.rfind("G0", 0) != 0 && line.rfind("G1", 0) != 0) continue;
    ++moves;
    std::istringstream in(line.substr(0, line.find(';')));
    std::string w;
    in >> w;
    while (in >> w) {
      std::smatch mt;
      ASSERT_TRUE(std::regex_match(w, mt, word)) << line;
      const std::size_t decimals = mt[3].length();
      EXPECT_LE(decimals, w[0] == 'E' ? 5u : w[0] == 'F' ? 1u : 3u) << line;
      EXPECT_FALSE(std::regex_match(w, std::regex(R"([XYZEF]-0(\.0*)?)"))) << line;
    }
  }
  EXPECT_GT(moves, 3u);
  const std::string text = slurp(file);
  EXPECT_EQ(count(text, " X5 Y0\n"), 1u) << "(5, -0.0004) is printed as 5, 0";
  EXPECT_EQ(count(text, "G1 F1267.4 X10.123 Y0 E"), 1u) << "21.123 mm/s is 1267.38 mm/min";
  EXPECT_EQ(count(text, "G1 X0 Y20.988 E"), 1u);
  EXPECT_EQ(count(text, "nan"), 0u);
}

TEST(Gcode, WidthZeroSegmentsMoveWithoutExtruding) {
  Machine m = dual_machine();
  m.comments = gcode::Comments::cura;  // Cura's ;TYPE: names
  const auto layers = tower({0});
  const auto written = [&](const Machine& machine) {
    const std::string file = temp_file("fill.gcode");
    gcode::write_gcode(file, layers, machine, {});
    return slurp(file);
  };
  const std::string text = written(m);
  // PrusaSlicer's names for the same features, in the same order, each layer announced.
  m.comments = gcode::Comments::prusa;
  const std::string prusa = written(m);
  EXPECT_EQ(count(prusa, ";LAYER_CHANGE\n;Z:"), count(prusa, ";LAYER:"));
  EXPECT_LT(prusa.find(";TYPE:Wipe tower\n"), prusa.find(";TYPE:External perimeter\n"));
  EXPECT_LT(prusa.find(";TYPE:External perimeter\n"), prusa.find(";TYPE:Perimeter\n"));
  EXPECT_LT(prusa.find(";TYPE:Perimeter\n"), prusa.find(";TYPE:Internal infill\n"));
  EXPECT_NE(prusa.find(";WIDTH:"), std::string::npos);
  EXPECT_EQ(prusa.find(";TYPE:WALL-OUTER"), std::string::npos);
  // The fill's step from (9, -5) to (9, 5), bed (119, 105) -> (119, 115), at 40 mm/s.
  EXPECT_EQ(count(text, "G1 X119 Y115\n"), 1u) << text.substr(text.find(";TYPE:FILL"), 200);
  EXPECT_EQ(count(text, ";TYPE:PRIME-TOWER\n"), 1u);
  EXPECT_LT(text.find(";TYPE:PRIME-TOWER"), text.find(";TYPE:WALL-OUTER"));
  EXPECT_LT(text.find(";TYPE:WALL-OUTER"), text.find(";TYPE:WALL-INNER"));
  EXPECT_LT(text.find(";TYPE:WALL-INNER"), text.find(";TYPE:FILL"));
}

TEST(Gcode, StartAndEndCodePlaceholdersAreSubstituted) {
  Machine m = dual_machine();
  m.bed_temperature = 65;
  m.extruders[0].print_temperature = 205;
  m.extruders[1].initial_temperature = 221;
  m.extruders[1].standby_temperature = 160;
  m.start_code =
      "M190 S{bed_temperature}\nM104 T0 S{print_temperature_0} ; {print_temperature_1} {initial_temperature_0} "
      "{initial_temperature_1} {standby_temperature_0} {standby_temperature_1}\nT{first_tool}\n; {layer_height} "
      "{machine_width} {machine_depth} {machine_height} {not a placeholder}";
  m.end_code = "M140 S0 ; was {bed_temperature}";
  const auto layers = tower({1, 0});
  const std::string file = temp_file("codes.gcode");
  const EmitSummary s = gcode::write_gcode(file, layers, m, {});
  const std::string text = slurp(file);
  EXPECT_EQ(count(text, "M190 S65\nM104 T0 S205 ; 210 210 221 175 160\nT1\n; 0.2 220 220 250 {not a placeholder}\n"), 1u);
  EXPECT_EQ(count(text, "M140 S0 ; was 65\n"), 1u);
  EXPECT_EQ(count(text, "\nT1\n"), 1u) << "the start code selected the first tool: no second T1";
  EXPECT_EQ(s.tool_changes, 1u);
}

// ---- Refusals ----

// No file, and no temporary beside it.
void expect_nothing_written(const std::string& file) {
  EXPECT_FALSE(fs::exists(file));
  const fs::path dir = fs::path(file).parent_path();
  if (fs::exists(dir)) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      EXPECT_EQ(entry.path().filename().string().find(fs::path(file).filename().string()), std::string::npos)
          << "left behind: " << entry.path();
    }
  }
}

TEST(Gcode, AbsurdMachinesAreRefusedAndLeaveNoFile) {
  std::vector<std::pair<std::string, void (*)(Machine&)>> cases = {
      {"machine_width", [](Machine& m) { m.width = 0; }},
      {"acceleration", [](Machine& m) { m.acceleration = -1; }},
      {"travel_speed", [](Machine& m) { m.travel_speed = std::numeric_limits<double>::quiet_NaN(); }},
      {"max_speed_e", [](Machine& m) { m.max_speed_e = 0; }},
      {"bed_temperature", [](Machine& m) { m.bed_temperature = 450; }},
      {"machine.extruders", [](Machine& m) { m.extruders.clear(); }},
      {"extruder1.nozzle_diameter", [](Machine& m) { m.extruders[1].nozzle_diameter = 0; }},
      {"extruder0.filament_diameter", [](Machine& m) { m.extruders[0].filament_diameter = -1.75; }},
      {"extruder1.print_temperature", [](Machine& m) { m.extruders[1].print_temperature = 451; }},
      {"extruder0.standby_temperature", [](Machine& m) { m.extruders[0].standby_temperature = -5; }},
      {"extruder0.heat_up_rate", [](Machine& m) { m.extruders[0].heat_up_rate = 0; }},
      {"extruder1.retraction_speed", [](Machine& m) { m.extruders[1].retraction_speed = 0; }},
  };
  const auto layers = tower(alternating(2));
  for (const auto& [name, spoil] : cases) {
    Machine m = dual_machine();
    spoil(m);
    try {
      gcode::validate(m);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), name);
    }
    const std::string file = temp_file("absurd.gcode");
    EXPECT_THROW(gcode::write_gcode(file, layers, m, {}), InputError) << name;
    EXPECT_THROW(gcode::estimate_print(layers, m), InputError) << name;
    expect_nothing_written(file);
  }
  EXPECT_NO_THROW(gcode::validate(Machine{}));
}

// The reason write_gcode gives for `layers`, which must be refused.
std::string refusal(const std::vector<LayerPlan>& layers, const Machine& m, const std::string& file) {
  try {
    gcode::write_gcode(file, layers, m, {});
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), file);
    expect_nothing_written(file);
    return e.reason();
  }
  ADD_FAILURE() << "accepted";
  return {};
}

TEST(Gcode, PlansTheMachineCannotPrintAreRefusedAndLeaveNoFile) {
  const Machine m = dual_machine();
  const std::string file = temp_file("bad.gcode");

  auto tool5 = tower(alternating(4));
  tool5[2].extruder = 5;
  EXPECT_NE(refusal(tool5, m, file).find("extruder 5"), std::string::npos);

  auto nan = tower(alternating(4));
  nan[3].paths[1].points[2][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(refusal(nan, m, file), "non-finite coordinate in layer 3");

  Machine small = m;
  small.width = 120;  // the prime tower at x = 110 + 28 = 138 falls off
  EXPECT_EQ(refusal(tower(alternating(2)), small, file).rfind("the print does not fit the build volume: x", 0), 0u);

  // A bed whose origin is its centre: the same print fits around (0, 0), and only there.
  Machine centred = m;
  centred.origin_at_center = true;
  centred.origin_x = centred.origin_y = 0;
  EXPECT_NO_THROW(gcode::estimate_print(tower(alternating(2)), centred));
  centred.origin_x = 90;  // the prime tower reaches x = 90 + 28 > 110
  EXPECT_EQ(refusal(tower(alternating(2)), centred, file).rfind("the print does not fit the build volume: x", 0), 0u);

  Machine low = m;
  low.height = 10;  // the lowest build volume a setting allows; the tower reaches 12 mm
  EXPECT_EQ(refusal(tower(alternating(60)), low, file).rfind("the print does not fit the build volume: z", 0), 0u);

  auto stopped = tower(alternating(2));
  stopped[1].paths[2].speed[1] = 0;
  EXPECT_NE(refusal(stopped, m, file).find("layer 1: a speed"), std::string::npos);

  auto down = tower(alternating(4));
  down[2].z = 0.1;
  EXPECT_NE(refusal(down, m, file).find("layers must go up"), std::string::npos);

  Machine unknown = m;
  unknown.start_code = "M104 S{nozzle_temperature}";
  try {
    gcode::write_gcode(file, tower({0}), unknown, {});
    ADD_FAILURE() << "unknown placeholder accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("{nozzle_temperature}"), std::string::npos) << e.what();
  }
  expect_nothing_written(file);
  Machine single = m;
  single.extruders.resize(1);
  single.start_code = "M104 S{print_temperature_1}";
  EXPECT_THROW(gcode::write_gcode(file, tower({0}), single, {}), InputError);
  expect_nothing_written(file);

  EXPECT_THROW(gcode::estimate_print({}, m), InputError) << "nothing to print";
}

TEST(Gcode, APrintLeavingTheBuildVolumeIsRefusedAtTheFirstLayerOutside) {
  // A sweep fed 1 m models (glTF in metres read as mm) and a 2 m tall one: every layer was
  // planned (minutes, 13 GB) before the box was compared with the machine. The box only grows,
  // so the layer that leaves the volume ends the print; nothing is written.
  const std::string file = temp_file("outside.gcode");
  Machine low = dual_machine();
  low.height = 10.1;  // layers at z = 0.2 .. 10 fit; 10.2 (layer 50) does not
  auto layers = tower(alternating(60));
  gcode::GcodeWriter writer(file, low, {}, layers.size());
  for (std::size_t i = 0; i < 50; ++i) writer.add(layers[i]);
  try {
    writer.add(layers[50]);
    ADD_FAILURE() << "layer 50 above the machine accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.reason().rfind("the print does not fit the build volume: z", 0), 0u) << e.what();
    EXPECT_NE(e.reason().find("(by layer 50)"), std::string::npos) << e.what();
  }
  expect_nothing_written(file);

  Machine narrow = dual_machine();
  narrow.width = 30;  // the part (x -10..10 around origin 110) is off a 30 mm bed from layer 0
  gcode::GcodeWriter off(file, narrow, {}, layers.size());
  EXPECT_THROW(off.add(layers[0]), InputError);
  expect_nothing_written(file);
}

TEST(Gcode, AnUnwritableTargetIsRefusedBeforeAnyLayerIsPlanned) {
  // A sweep: `slice -o /nonexistent/x.gcode` ran the whole pipeline before it was told.
  const fs::path here = fs::path(temp_file("x")).parent_path();
  const std::string missing = (here / "no such folder" / "out.gcode").string();
  try {
    gcode::GcodeWriter writer(missing, dual_machine(), {}, 3);
    ADD_FAILURE() << "a file in a missing folder accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), missing);
  }
  EXPECT_THROW({ gcode::GcodeWriter writer(here.string(), dual_machine(), {}, 3); }, InputError) << "a folder";
  EXPECT_NO_THROW({ gcode::GcodeWriter writer("", dual_machine(), {}, 3); }) << "an estimate writes nothing";
}

TEST(Gcode, APrintOfOnlyThePrimeTowerAndSkirtIsRefused) {
  // A sweep sliced a cube with one face missing: every outline open, and 1000 layers of prime
  // tower came out with exit 0. Layers that hold only tower and skirt print nothing of the part.
  const Machine m = dual_machine();
  const std::string file = temp_file("tower_only.gcode");
  auto layers = tower(alternating(4));
  for (auto& l : layers) {
    l.paths.resize(1);  // the prime tower
    l.paths.push_back(square(0, 0, 30, Feature::skirt, kWidth, 20));
  }
  EXPECT_NE(refusal(layers, m, file).find("nothing of the part to print"), std::string::npos);
  // An estimate is no file: it is given (`slice --report` estimates the print without hatching,
  // whose thinnest parts may have no wall left where the hatched print has one).
  EXPECT_NO_THROW(gcode::estimate_print(layers, m));
  // One segment of the part on one layer is a print.
  layers[2].paths.push_back(path_of({{-5, 0}, {5, 0}}, false, Feature::wall_outer, kWidth, 15));
  EXPECT_NO_THROW(gcode::write_gcode(file, layers, m, {}));
}

TEST(Gcode, UnknownPlaceholdersAreFoundByTheMachineCheckAndNamedAsTheSetting) {
  // Found by validate(), which runs before any layer is planned (a sweep found `--set
  // start_gcode={nope}` refused only when the file was finished, naming "start_code").
  for (const bool end : {false, true}) {
    Machine m = dual_machine();
    (end ? m.end_code : m.start_code) = "M104 S{nozzle_temperature}";
    try {
      gcode::validate(m);
      ADD_FAILURE() << "unknown placeholder accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), end ? "end_gcode" : "start_gcode");
      EXPECT_NE(e.reason().find("{nozzle_temperature}"), std::string::npos) << e.what();
    }
  }
  Machine known = dual_machine();
  known.start_code = "M104 T1 S{standby_temperature_1}\nM190 S{bed_temperature}";
  known.end_code = "M104 T0 S0 ; was {print_temperature_0}";
  EXPECT_NO_THROW(gcode::validate(known));
}

TEST(Gcode, AFailedWriteLeavesNothingAndKeepsAnOldFile) {
  const Machine m = dual_machine();
  const auto layers = tower(alternating(2));
  const fs::path missing = fs::path(temp_file("x")).parent_path() / "no such folder";
  const std::string file = (missing / "out.gcode").string();
  EXPECT_THROW(gcode::write_gcode(file, layers, m, {}), InputError);
  EXPECT_FALSE(fs::exists(missing));

  // A refused plan does not replace a file written before.
  const std::string old = temp_file("old.gcode");
  gcode::write_gcode(old, layers, m, {});
  const std::string before = slurp(old);
  auto bad = layers;
  bad[1].extruder = 7;
  EXPECT_THROW(gcode::write_gcode(old, bad, m, {}), InputError);
  EXPECT_EQ(slurp(old), before);
}

// The layers' text waits in a temporary file (std::tmpfile, in /tmp) and is copied after the
// header by the kernel; where the target is on another file system, which the kernel's copy
// refuses, read and written back. Either way the same bytes.
TEST(Gcode, TheFileIsTheSameOnEveryFileSystem) {
  Machine m = dual_machine();
  const auto layers = tower(alternating(40));
  const std::string here = temp_file("here.gcode");
  gcode::write_gcode(here, layers, m, {});
  const std::string text = slurp(here);
  ASSERT_GT(text.size(), 10000u);
  EXPECT_EQ(text.substr(0, 1), ";");
  EXPECT_NE(text.find(";LAYER:39"), std::string::npos);
  struct stat tmp {}, shm {};
  if (::stat("/tmp", &tmp) != 0 || ::stat("/dev/shm", &shm) != 0 || ::access("/dev/shm", W_OK) != 0 || tmp.st_dev == shm.st_dev)
    GTEST_SKIP() << "no writable /dev/shm on a file system of its own";
  const std::string there = "/dev/shm/hatch3d_test_" + std::to_string(::getpid()) + ".gcode";
  gcode::write_gcode(there, layers, m, {});
  EXPECT_EQ(slurp(there), text);
  fs::remove(there);
}

// copy_all: the whole source from its start, whatever its position, after what the target had.
TEST(AtomicFile, CopyAllAppendsTheWholeSourceAfterWhatIsWritten) {
  std::string body;
  for (int i = 0; i < 300000; ++i) body += static_cast<char>('a' + i % 23);
  auto check = [&](const std::string& source_dir, const char* what) {
    const std::string source = source_dir + "/hatch3d_copy_source_" + std::to_string(::getpid());
    { std::ofstream(source, std::ios::binary) << body; }
    const int from = ::open(source.c_str(), O_RDONLY);
    ASSERT_GE(from, 0);
    ::lseek(from, 1234, SEEK_SET);  // not at the start
    const std::string target = temp_file(std::string("copy_") + what);
    write_fd_atomically(target, [&](int to) {
      write_all(target, to, "head", 4);
      copy_all(target, from, to);
      write_all(target, to, "tail", 4);
    });
    ::close(from);
    fs::remove(source);
    EXPECT_EQ(slurp(target), "head" + body + "tail") << what;
  };
  check(fs::path(temp_file("x")).parent_path().string(), "same file system");
  struct stat tmp {}, shm {};
  if (::stat(fs::path(temp_file("x")).parent_path().c_str(), &tmp) == 0 && ::stat("/dev/shm", &shm) == 0 &&
      ::access("/dev/shm", W_OK) == 0 && tmp.st_dev != shm.st_dev)
    check("/dev/shm", "another file system");
}

TEST(Gcode, ProgressGoesUpToOne) {
  std::vector<double> seen;
  gcode::JobInfo job;
  job.progress = [&](const char*, double f) { seen.push_back(f); };
  gcode::write_gcode(temp_file("p.gcode"), tower(alternating(5)), dual_machine(), job);
  ASSERT_FALSE(seen.empty());
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i], seen[i - 1]);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
}

}  // namespace
}  // namespace hatch3d
