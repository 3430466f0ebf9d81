// SPDX-License-Identifier: GPL-3.0-or-later
// Several models on one plate, end to end: `hatch3d slice A B` arranges them apart on the bed,
// each with its own options, every layer prints all of them with that layer's tool, the tower
// keeps clear of both, and `preview --compare` rebuilds the same plate from the G-code alone
// (without the options slice was given).
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "gcode_moves.h"
#include "obj_text.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

constexpr double kBed = 220;  // generic-dual-marlin

// A box w x w x h mm standing on z = 0, centred on x = y = 0, as OBJ text.
std::string box_obj(double w, double h) {
  std::ostringstream s;
  for (int i = 0; i < 8; ++i)
    s << "v " << ((i & 1) ? w / 2 : -w / 2) << " " << ((i & 2) ? w / 2 : -w / 2) << " " << ((i & 4) ? h : 0.0) << "\n";
  s << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  return s.str();
}

struct Box {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  void add(double x, double y) { x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y); }
  double width() const { return x1 - x0; }
  double depth() const { return y1 - y0; }
};

double gap(const Box& a, const Box& b) { return std::max({b.x0 - a.x1, a.x0 - b.x1, b.y0 - a.y1, a.y0 - b.y1}); }

// The islands a layer's part moves make: moves joined when an end of one lies within `reach` of
// an end of another (single linkage), each island's box.
std::vector<Box> islands(const std::vector<test::GMove>& moves, double reach = 3) {
  std::vector<std::size_t> parent(moves.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  const auto find = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t i = 0; i < moves.size(); ++i) {
    for (std::size_t j = i + 1; j < moves.size(); ++j) {
      const auto near = [&](double ax, double ay, double bx, double by) { return std::hypot(ax - bx, ay - by) <= reach; };
      const test::GMove &a = moves[i], &b = moves[j];
      if (near(a.x, a.y, b.x, b.y) || near(a.x0, a.y0, b.x0, b.y0) || near(a.x, a.y, b.x0, b.y0) || near(a.x0, a.y0, b.x, b.y))
        parent[find(i)] = find(j);
    }
  }
  std::map<std::size_t, Box> boxes;
  for (std::size_t i = 0; i < moves.size(); ++i) {
    Box& b = boxes[find(i)];
    b.add(moves[i].x, moves[i].y);
    b.add(moves[i].x0, moves[i].y0);
  }
  std::vector<Box> out;
  for (const auto& [root, b] : boxes) out.push_back(b);
  std::sort(out.begin(), out.end(), [](const Box& a, const Box& b) { return a.width() < b.width(); });
  return out;
}

struct Printed {
  std::map<int, std::vector<test::GMove>> part_by_layer;
  Box tower;
  std::vector<test::GMove> all;
};

Printed printed(const test::GcodeText& g) {
  Printed p;
  for (const test::GMove& m : g.moves) {
    if (!m.extrudes()) continue;
    p.all.push_back(m);
    if (m.feature == "PRIME-TOWER") p.tower.add(m.x, m.y), p.tower.add(m.x0, m.y0);
    else if (m.feature != "SKIRT" && m.feature != "OOZE-SHIELD") p.part_by_layer[m.layer].push_back(m);
  }
  return p;
}

const char* kSettings = " --profile generic-dual-marlin --set layer_height=0.2 --set first_layer_height=0.2 --set infill_density=0%";

// Two boxes (20 mm, and 20 mm scaled by 1.5 after its own name) come out apart by part_spacing,
// each its own size, both on the first layers and only the taller one above the shorter's top;
// every layer's part is printed by one tool, the layers alternating; the tower clear of both.
TEST(Plate, TwoModelsAreArrangedApartEachWithItsOwnOptionsAndEveryLayerPrintsBoth) {
  const std::string low = test::write_temp("low.obj", box_obj(20, 3)), high = test::write_temp("high.obj", box_obj(20, 5));
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string gcode = dir + "/plate.gcode";
  const test::CliRun run = test::run_cli("slice " + test::quoted(low) + " " + test::quoted(high) + " --scale 1.5 -o " +
                                         test::quoted(gcode) + " --report " + test::quoted(dir + "/plate.json") + kSettings);
  ASSERT_EQ(run.code, 0) << run.err;
  const Printed p = printed(test::read_moves(test::slurp(gcode)));
  ASSERT_FALSE(p.part_by_layer.empty());
  const std::vector<Box> first = islands(p.part_by_layer.begin()->second);
  ASSERT_EQ(first.size(), 2u) << "the first layer should hold both models apart";
  // Each its own size (hatching moves the outer walls by up to a few tenths of a mm either way).
  EXPECT_NEAR(first[0].width(), 20, 0.5);
  EXPECT_NEAR(first[0].depth(), 20, 0.5);
  EXPECT_NEAR(first[1].width(), 30, 0.5);  // --scale 1.5 after high.obj: that one only
  EXPECT_NEAR(first[1].depth(), 30, 0.5);
  EXPECT_NEAR(gap(first[0], first[1]), 10, 0.5);  // part_spacing between the models' boxes
  // Both models up to the shorter one's top (3 mm), the 7.5 mm tall one alone above.
  int last_tool = -1;
  double top = 0;
  for (const auto& [layer, moves] : p.part_by_layer) {
    const double z = moves.front().z;
    top = std::max(top, z);
    EXPECT_EQ(islands(moves).size(), z <= 3 + 1e-6 ? 2u : 1u) << "layer " << layer << " at z " << z;
    // One tool prints the whole layer, every model of it; the next layer the other.
    const int tool = moves.front().tool;
    EXPECT_TRUE(std::all_of(moves.begin(), moves.end(), [&](const test::GMove& m) { return m.tool == tool; })) << layer;
    if (last_tool >= 0) {
      EXPECT_NE(tool, last_tool) << layer;
    }
    last_tool = tool;
  }
  EXPECT_NEAR(top, 7.5, 0.2 + 1e-6);
  // The tower keeps the skirt's 3 mm from both, and everything is on the bed.
  for (const Box& b : first) EXPECT_GE(gap(p.tower, b), 3.0 - 1e-6);
  for (const test::GMove& m : p.all) {
    ASSERT_TRUE(m.x >= 0 && m.x <= kBed && m.y >= 0 && m.y <= kBed) << m.line;
  }
  // The report lists the models with their placements.
  const nlohmann::json r = nlohmann::json::parse(test::slurp(dir + "/plate.json"));
  ASSERT_EQ(r.at("files").size(), 2u);
  EXPECT_NE(r["files"][1]["placement"].get<std::string>().find("scale=1.5 "), std::string::npos);
  EXPECT_NE(r["files"][0]["placement"].get<std::string>().find("scale=1 "), std::string::npos);
}

// Options before the first file shape every model.
TEST(Plate, OptionsBeforeTheFirstFileApplyToEveryModel) {
  const std::string a = test::write_temp("a.obj", box_obj(20, 2)), b = test::write_temp("b.obj", box_obj(20, 2));
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string gcode = dir + "/both.gcode";
  const test::CliRun run =
      test::run_cli("slice --scale 0.5 " + test::quoted(a) + " " + test::quoted(b) + " -o " + test::quoted(gcode) + kSettings);
  ASSERT_EQ(run.code, 0) << run.err;
  const Printed p = printed(test::read_moves(test::slurp(gcode)));
  const std::vector<Box> first = islands(p.part_by_layer.begin()->second);
  ASSERT_EQ(first.size(), 2u);
  for (const Box& box : first) EXPECT_NEAR(box.width(), 10, 0.5);
}

// Models that cannot stand side by side: one line, exit 2, no G-code.
TEST(Plate, ModelsThatDoNotFitTheBedAreOneLineAndNoFile) {
  const std::string big = test::write_temp("big.obj", box_obj(100, 2));
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string gcode = dir + "/five.gcode";
  std::string files;
  for (int i = 0; i < 5; ++i) files += test::quoted(big) + " ";
  const test::CliRun run = test::run_cli("slice " + files + "-o " + test::quoted(gcode) + kSettings);
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err.rfind("error: " + big + ": the 5 models do not fit on the bed", 0), 0u) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_FALSE(std::filesystem::exists(gcode));
}

// The G-code records each model and its placement, so a comparison needs no options repeated:
// the target covers what the print covers. (Before, preview loaded the first ;Source: model alone,
// unscaled and centred: a target half the size, beside the other model's print, exit 0.)
TEST(Plate, PreviewComparesWithThePlateTheGcodeRecordsWithoutTheSliceOptions) {
  const std::string cube = test::project_data("samples/cube/cube.obj"), sphere = test::project_data("samples/sphere/sphere.obj");
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string gcode = dir + "/pair.gcode";
  ASSERT_EQ(test::run_cli("slice " + test::quoted(cube) + " --scale 0.5 " + test::quoted(sphere) + " --fit 15 -o " +
                          test::quoted(gcode) + " --set layer_height=0.2 --set first_layer_height=0.2 -q")
                .code,
            0);
  const std::string png = dir + "/pair.png";
  const test::CliRun run = test::run_cli("preview " + test::quoted(gcode) + " --compare --view front -o " + test::quoted(png) +
                                         " --px-per-mm 4 -q");
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json c = nlohmann::json::parse(test::slurp(dir + "/pair.json"));
  const double target = c.at("target_pixels").get<double>(), print = c.at("print_pixels").get<double>();
  const double both = c.at("pixels").get<double>();
  ASSERT_GT(target, 0);
  EXPECT_GT(both / std::max(target, print), 0.9) << "target " << target << ", print " << print << ", both " << both;
}

// A G-code that does not record its placement (an older hatch3d's), previewed without the --scale
// it was sliced with: the mesh and the print do not line up, and a comparison of them would mean
// nothing: one line, exit 2, no picture. (Before, a warning and a tone error, exit 0.)
TEST(Plate, AComparisonOfAPrintAndAMeshThatDoNotLineUpIsRefused) {
  const std::string cube = test::project_data("samples/cube/cube.obj");
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string gcode = dir + "/big.gcode", old = dir + "/old.gcode";
  ASSERT_EQ(test::run_cli("slice " + test::quoted(cube) + " --scale 2 -o " + test::quoted(gcode) +
                          " --set layer_height=0.3 --set first_layer_height=0.3 -q")
                .code,
            0);
  // The recorded placement: the comparison lines up with no --scale given.
  EXPECT_EQ(test::run_cli("preview " + test::quoted(gcode) + " --compare -o " + test::quoted(dir + "/new.png") + " --px-per-mm 3 -q")
                .code,
            0);
  std::istringstream in(test::slurp(gcode));
  std::ofstream out(old);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(";Placement:", 0) != 0) out << line << "\n";
  out.close();
  const std::string png = dir + "/old.png";
  const test::CliRun run = test::run_cli("preview " + test::quoted(old) + " --compare -o " + test::quoted(png) + " --px-per-mm 3");
  EXPECT_EQ(run.code, 2) << run.err;
  EXPECT_NE(run.err.find("do not line up"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("--scale"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(png));
  // Given the option, it compares.
  EXPECT_EQ(test::run_cli("preview " + test::quoted(old) + " --compare --scale 2 -o " + test::quoted(png) + " --px-per-mm 3 -q").code,
            0);
}

}  // namespace
}  // namespace hatch3d
