// SPDX-License-Identifier: GPL-3.0-or-later
// max_deviation as a user meets it: a real scan (Phobos, 31k triangles) sliced with the default
// 0.01 mm and with simplification off. The simplified file has a fraction of the lines, its
// report counts them (lines, bytes, lines per second) as the file holds them, every point of the
// full outer walls lies within a tenth of the tolerance of the simplified walls (read back from
// the G-code text), and the print looks the same: preview --compare's tone error moves by less than 0.002.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "gcode_moves.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

using test::quoted;
using test::slurp;

struct Sliced {
  std::string gcode;
  nlohmann::json report, compare;
};

Sliced slice_phobos(const std::string& stem, const std::string& deviation) {
  const std::string mesh = test::shared_data("textured/phobos/m1phobos.obj");
  Sliced s;
  const test::CliRun r = test::run_cli("slice -q " + quoted(mesh) + " --set layer_height=0.2 --set max_deviation=" + deviation +
                                       " -o " + quoted(stem + ".gcode") + " --report " + quoted(stem + ".json"));
  EXPECT_EQ(r.code, 0) << r.err;
  s.gcode = slurp(stem + ".gcode");
  s.report = nlohmann::json::parse(slurp(stem + ".json"));
  const test::CliRun p = test::run_cli("preview -q " + quoted(stem + ".gcode") + " --compare --view front --px-per-mm 6 -o " +
                                       quoted(stem + ".compare.png"));
  EXPECT_EQ(p.code, 0) << p.err;
  s.compare = nlohmann::json::parse(slurp(stem + ".compare.json"));
  return s;
}

// Each layer's outer-wall beads, as segments in bed coordinates.
using Segments = std::vector<std::array<double, 4>>;
std::map<int, Segments> outer_walls(const std::string& gcode) {
  std::map<int, Segments> walls;
  for (const test::GMove& m : test::read_moves(gcode).moves) {
    if (m.feature == "WALL-OUTER" && m.extrudes()) walls[m.layer].push_back({m.x0, m.y0, m.x, m.y});
  }
  return walls;
}

double distance_to(const Segments& segments, double x, double y) {
  double best = INFINITY;
  for (const auto& s : segments) {
    const double dx = s[2] - s[0], dy = s[3] - s[1], l2 = dx * dx + dy * dy;
    const double t = l2 > 0 ? std::clamp(((x - s[0]) * dx + (y - s[1]) * dy) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(s[0] + t * dx - x, s[1] + t * dy - y));
  }
  return best;
}

TEST(CliSimplify, FewerLinesTheSameWallsAndTheSameLook) {
  HATCH3D_REQUIRE_SHARED(test::shared_data("textured/phobos/m1phobos.obj"));
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const Sliced full = slice_phobos(dir + "/full", "0");
  const Sliced simple = slice_phobos(dir + "/simple", "0.01");
  ASSERT_FALSE(full.gcode.empty());
  ASSERT_FALSE(simple.gcode.empty());

  // The report counts what the file holds.
  for (const Sliced* s : {&full, &simple}) {
    EXPECT_EQ(s->report.at("gcode_lines").get<std::size_t>(), static_cast<std::size_t>(std::count(s->gcode.begin(), s->gcode.end(), '\n')));
    EXPECT_EQ(s->report.at("gcode_bytes").get<std::size_t>(), s->gcode.size());
    const double mean = s->report.at("lines_per_second").at("mean").get<double>();
    EXPECT_NEAR(mean, s->report.at("gcode_lines").get<double>() / s->report.at("estimated_time_s").get<double>(), 1e-9 * mean);
    EXPECT_GE(s->report.at("lines_per_second").at("peak").get<double>(), mean);
  }
  const auto lines = [](const Sliced& s) { return s.report.at("gcode_lines").get<double>(); };
  EXPECT_LT(lines(simple), 0.5 * lines(full));
  EXPECT_LT(simple.report.at("lines_per_second").at("peak").get<double>(),
            full.report.at("lines_per_second").at("peak").get<double>());
  // The print takes as long: the same paths at the same speeds, fewer corners to slow down at.
  const auto time = [](const Sliced& s) { return s.report.at("estimated_time_s").get<double>(); };
  EXPECT_LE(time(simple), 1.01 * time(full));
  EXPECT_GE(time(simple), 0.9 * time(full));

  // Every point of the full outer walls lies within a tenth of max_deviation of the simplified
  // ones (the outer wall carries the tone: there a deviation is an error of the hatching offset),
  // plus the 1 um rounding of each file, layer by layer.
  const auto full_walls = outer_walls(full.gcode), simple_walls = outer_walls(simple.gcode);
  ASSERT_EQ(full_walls.size(), simple_walls.size());
  double worst = 0;
  std::size_t points = 0;
  for (const auto& [layer, segments] : full_walls) {
    const auto it = simple_walls.find(layer);
    ASSERT_NE(it, simple_walls.end()) << "layer " << layer;
    for (const auto& s : segments) {
      worst = std::max(worst, distance_to(it->second, s[2], s[3]));
      ++points;
    }
  }
  EXPECT_GT(points, 10000u);
  EXPECT_LE(worst, 0.001 + 0.002);

  // The hatching is intact: the print seen from the front matches the texture as well as before.
  EXPECT_NEAR(simple.compare.at("mae").get<double>(), full.compare.at("mae").get<double>(), 0.002);
  EXPECT_NEAR(simple.compare.at("print_mean").get<double>(), full.compare.at("print_mean").get<double>(), 0.002);
}

}  // namespace
}  // namespace hatch3d
