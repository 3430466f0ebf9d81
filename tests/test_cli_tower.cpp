// SPDX-License-Identifier: GPL-3.0-or-later
// The prime tower never meets the part: `hatch3d slice` end to end, the G-code read back move by
// move, with parts that fill the bed's corners one by one, a tower placed by hand, and a part that
// leaves the tower no room.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_run.h"
#include "gcode_moves.h"
#include "obj_text.h"

namespace hatch3d {
namespace {

constexpr double kBed = 220;        // generic-dual-marlin: 220 x 220 mm, origin at the front-left corner
constexpr double kClearance = 3;    // skirt_distance's default: what the tower keeps from the part
constexpr double kHalfWidth = 0.2;  // half a 0.4 mm line: a path's centre lies this far inside what it prints

// Boxes 50 x 50 x 1 mm, one per corner of the bed asked for (+1/-1 in x and y), centred `from_centre`
// mm from the bed's centre in x and y, as one OBJ in bed coordinates less the bed's centre (kept as
// it is with --no-center). At 80 mm they reach 5 mm from the bed's edges.
std::string corner_boxes(const std::vector<std::array<int, 2>>& corners, double from_centre = 80) {
  std::ostringstream s;
  int first = 1;
  for (const auto& [sx, sy] : corners) {
    const double cx = sx * from_centre, cy = sy * from_centre, half = 25;
    for (int i = 0; i < 8; ++i) {
      s << "v " << cx + ((i & 1) ? half : -half) << " " << cy + ((i & 2) ? half : -half) << " " << ((i & 4) ? 1.0 : 0.0)
        << "\n";
    }
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) s << "f " << first + q[0] << " " << first + q[1] << " " << first + q[2] << " " << first + q[3] << "\n";
    first += 8;
  }
  return s.str();
}

struct Box {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  void add(double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  bool empty() const { return x0 > x1; }
};

// Every extruding move's segment, by whether it is the tower's.
struct Printed {
  std::vector<test::GMove> tower, part;
};

Printed printed(const test::GcodeText& g) {
  Printed p;
  for (const test::GMove& m : g.moves) {
    if (!m.extrudes()) continue;
    if (m.feature == "PRIME-TOWER") {
      p.tower.push_back(m);
    } else if (m.feature != "SKIRT" && m.feature != "OOZE-SHIELD") {
      p.part.push_back(m);
    }
  }
  return p;
}

double point_to_segment(double px, double py, const test::GMove& m) {
  const double dx = m.x - m.x0, dy = m.y - m.y0, l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((px - m.x0) * dx + (py - m.y0) * dy) / l2, 0.0, 1.0) : 0;
  return std::hypot(px - (m.x0 + t * dx), py - (m.y0 + t * dy));
}

// The least distance between the tower's paths and the part's paths on the same layer (segments
// that do not cross: the least distance of an end to the other segment; a crossing counts 0).
double closest_approach(const Printed& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const test::GMove& t : p.tower) {
    for (const test::GMove& q : p.part) {
      if (q.layer != t.layer) continue;
      const double cross1 = (t.x - t.x0) * (q.y0 - t.y0) - (t.y - t.y0) * (q.x0 - t.x0);
      const double cross2 = (t.x - t.x0) * (q.y - t.y0) - (t.y - t.y0) * (q.x - t.x0);
      const double cross3 = (q.x - q.x0) * (t.y0 - q.y0) - (q.y - q.y0) * (t.x0 - q.x0);
      const double cross4 = (q.x - q.x0) * (t.y - q.y0) - (q.y - q.y0) * (t.x - q.x0);
      if (cross1 * cross2 < 0 && cross3 * cross4 < 0) return 0;
      d = std::min({d, point_to_segment(t.x0, t.y0, q), point_to_segment(t.x, t.y, q), point_to_segment(q.x0, q.y0, t),
                    point_to_segment(q.x, q.y, t)});
    }
  }
  return d;
}

struct Sliced {
  test::CliRun run;
  std::string gcode;
  test::GcodeText g;
};

Sliced slice(const std::string& mesh, const std::string& options, const std::string& name) {
  Sliced s;
  const std::string dir = test::out_dir("_" + name);
  std::filesystem::create_directories(dir);
  s.gcode = dir + "/" + name + ".gcode";
  std::filesystem::remove(s.gcode);
  s.run = test::run_cli("slice " + test::quoted(mesh) + " -o " + test::quoted(s.gcode) +
                        " --no-center --profile generic-dual-marlin --set layer_height=0.2 --set first_layer_height=0.2 "
                        "--set infill_density=0% " + options);
  if (s.run.code == 0) s.g = test::read_moves(test::slurp(s.gcode));
  return s;
}

// The tower goes to a corner the part leaves free, one corner after another, and when all four
// are taken, to the middle of an edge: never within the skirt's distance of the part, always on
// the bed. (Before the placement existed, the tower stood 25 mm inside the back-right corner
// whatever stood there.)
TEST(PrimeTower, AutoPlacementKeepsClearOfPartsThatFillTheBedsCornersOneByOne) {
  const std::vector<std::array<int, 2>> order = {{1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
  for (std::size_t filled = 1; filled <= order.size(); ++filled) {
    const std::vector<std::array<int, 2>> corners(order.begin(), order.begin() + static_cast<long>(filled));
    const std::string mesh = test::write_temp("corners_" + std::to_string(filled) + ".obj", corner_boxes(corners));
    const Sliced s = slice(mesh, "--report " + test::quoted(mesh + ".json"), "corners_" + std::to_string(filled));
    ASSERT_EQ(s.run.code, 0) << s.run.err;
    const Printed p = printed(s.g);
    ASSERT_FALSE(p.tower.empty()) << filled;
    ASSERT_FALSE(p.part.empty()) << filled;
    // Path centres: what is printed reaches half a line width further on each side.
    EXPECT_GE(closest_approach(p) - 2 * kHalfWidth, kClearance - 1e-6) << filled << " corners filled";
    Box tower;
    for (const test::GMove& m : p.tower) tower.add(m.x, m.y), tower.add(m.x0, m.y0);
    EXPECT_GE(tower.x0 - kHalfWidth, 0) << filled;
    EXPECT_GE(tower.y0 - kHalfWidth, 0) << filled;
    EXPECT_LE(tower.x1 + kHalfWidth, kBed) << filled;
    EXPECT_LE(tower.y1 + kHalfWidth, kBed) << filled;
    // Every layer has the tower (each tool primes on it), so every layer keeps it clear.
    std::vector<int> tower_layers, part_layers;
    for (const auto& m : p.tower) tower_layers.push_back(m.layer);
    for (const auto& m : p.part) part_layers.push_back(m.layer);
    EXPECT_EQ(*std::max_element(tower_layers.begin(), tower_layers.end()),
              *std::max_element(part_layers.begin(), part_layers.end()));
    // The user is told where it went; the report says so too.
    EXPECT_NE(s.run.err.find("note: prime tower at the "), std::string::npos) << s.run.err;
    EXPECT_NE(test::slurp(mesh + ".json").find("\"placed\""), std::string::npos);
  }
}

// The usual place (25 mm inside the back-right corner) stays the place when it is free, silently.
TEST(PrimeTower, AFreeUsualPlaceIsKeptWithoutANote) {
  const std::string mesh = test::write_temp("front_left.obj", corner_boxes({{-1, -1}}));
  const Sliced s = slice(mesh, "", "front_left");
  ASSERT_EQ(s.run.code, 0) << s.run.err;
  EXPECT_EQ(s.run.err.find("note:"), std::string::npos) << s.run.err;
  Box tower;
  for (const test::GMove& m : printed(s.g).tower) tower.add(m.x, m.y);
  EXPECT_NEAR((tower.x0 + tower.x1) / 2, kBed - 25, 1e-3);
  EXPECT_NEAR((tower.y0 + tower.y1) / 2, kBed - 25, 1e-3);
}

// With an ooze shield the tower keeps clear of the shield as well: its distance and a line more.
// (The box stands 60 mm from the centre towards the back right, where the tower would go; at 80
// the shield and its skirt would leave the bed.)
TEST(PrimeTower, WithAnOozeShieldTheTowerKeepsClearOfTheShieldToo) {
  const std::string mesh = test::write_temp("shielded.obj", corner_boxes({{1, 1}}, 60));
  const Sliced s = slice(mesh, "--set ooze_shield=true", "shielded");
  ASSERT_EQ(s.run.code, 0) << s.run.err;
  Printed p;
  for (const test::GMove& m : s.g.moves) {
    if (!m.extrudes()) continue;
    if (m.feature == "PRIME-TOWER") p.tower.push_back(m);
    if (m.feature == "OOZE-SHIELD") p.part.push_back(m);  // the shield's, a feature of its own
  }
  ASSERT_FALSE(p.part.empty()) << "no shield found";
  EXPECT_GT(closest_approach(p) - 2 * kHalfWidth, 0.0);
}

// A tower placed by hand where the part stands is refused, naming the setting; nothing is written.
TEST(PrimeTower, AGivenPlaceInThePartIsRefusedNamingTheSetting) {
  const std::string mesh = test::write_temp("given.obj", corner_boxes({{1, 1}}));
  const Sliced s = slice(mesh, "--set prime_tower_x=190 --set prime_tower_y=190", "given");
  EXPECT_EQ(s.run.code, 2);
  EXPECT_EQ(s.run.err.rfind("error: --set prime_tower_x=190: ", 0), 0u) << s.run.err;
  EXPECT_NE(s.run.err.find("auto"), std::string::npos) << s.run.err;
  EXPECT_EQ(std::count(s.run.err.begin(), s.run.err.end(), '\n'), 1) << s.run.err;
  EXPECT_FALSE(std::filesystem::exists(s.gcode));
  // The same place, clear of the part, is taken as given.
  const Sliced clear = slice(mesh, "--set prime_tower_x=30 --set prime_tower_y=30", "given_clear");
  EXPECT_EQ(clear.run.code, 0) << clear.run.err;
}

// A part that leaves no room anywhere: one line naming the mesh and what to do, exit 2, no file.
TEST(PrimeTower, NoRoomAnywhereIsOneLineAndNoFile) {
  std::ostringstream box;
  const double half = 106;  // 212 mm of a 220 mm bed: 4 mm to spare at each edge
  for (int i = 0; i < 8; ++i)
    box << "v " << ((i & 1) ? half : -half) << " " << ((i & 2) ? half : -half) << " " << ((i & 4) ? 1.0 : 0.0) << "\n";
  box << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  const std::string mesh = test::write_temp("full.obj", box.str());
  const Sliced s = slice(mesh, "", "full");
  EXPECT_EQ(s.run.code, 2);
  EXPECT_EQ(s.run.err.rfind("error: " + mesh + ": no room on the bed for the 15 mm prime tower", 0), 0u) << s.run.err;
  EXPECT_NE(s.run.err.find("prime_tower=false"), std::string::npos) << s.run.err;
  EXPECT_FALSE(std::filesystem::exists(s.gcode));
  // Without a tower the same part prints.
  EXPECT_EQ(slice(mesh, "--set prime_tower=false", "full_no_tower").run.code, 0);
}

}  // namespace
}  // namespace hatch3d
