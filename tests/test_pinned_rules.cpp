// SPDX-License-Identifier: GPL-3.0-or-later
// Rules that a mutation run (scripts/mutate, scripts/mutants.tsv) found no test pinned, each
// checked here by the property it exists for (issue 14, "Tests that pin what they claim"):
//  - eq. 3's shortcut with unequal offsets: the samples the moved corner passes are dropped, so
//    the displaced outline never runs back along its own segment;
//  - a fold-back corner (rounding noise) moves along the long segment's normal: a straight edge
//    stays straight;
//  - eq. 4: a hatched skin segment's width follows the tone averaged over that segment;
//  - a tool change: the parked tool pulls back tool_change_retraction, the tool taking over
//    pushes back what it pulled plus prime_after_change, waits at its first-layer temperature
//    on its first layer and at its print temperature later, and is pre-heated to that same one;
//  - a travel retracts only when it leaves the part and is long enough;
//  - each island's walls come before its skin and infill, and (disabled: not so today) they are
//    printed from the inside out.
// The G-code is read back as text (gcode_moves.h), as a firmware sees it.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gcode/gcode.h"
#include "gcode_moves.h"
#include "hatch/hatch.h"
#include "hatched_prism.h"
#include "toolpath/toolpath.h"

namespace hatch3d {
namespace {

constexpr double kPi = 3.14159265358979323846;

using hatch::Vec2;

slice::Loop loop_of(const std::vector<Vec2>& points) {
  slice::Loop loop;
  for (const Vec2& p : points) {
    slice::OutlinePoint q;
    q.xy = p;
    loop.points.push_back(q);
    loop.segments.push_back({});
  }
  return loop;
}

// ---- Eq. 3's shortcut with unequal offsets ----

// The hole of a tube (a clockwise 18-gon: its corners are inward corners for outward offsets)
// whose texture changes at every corner, so that the two segments at each corner are offset by
// eq. 1's extremes, C + a and C - a. At a 20 degree turn the moved corner then slides along the
// outline: past the samples of one segment only (the other projection is negative). The rule
// drops the samples it passes; kept, they make the displaced outline run back along its segment
// to them and forward again (a spur on every corner of the hatched pictures, which the
// resolution is left to cut).
TEST(PinnedShortcut, UnequalOffsetsDropWhatTheCornerPassesSoTheOutlineRunsForward) {
  const std::size_t n = 18;
  std::vector<Vec2> ring;
  for (std::size_t k = 0; k < n; ++k) {
    const double a = -2 * kPi * static_cast<double>(k) / static_cast<double>(n);  // clockwise
    ring.push_back({5 * std::cos(a), 5 * std::sin(a)});
  }
  const slice::Loop loop = loop_of(ring);
  hatch::HatchSettings s;
  const auto offset = [](std::size_t i, double) { return i % 2 == 0 ? 0.18 : 0.02; };
  hatch::DisplaceStats stats;
  const hatch::DisplacedLoop d = hatch::displace_loop(loop, offset, s, stats);
  ASSERT_GT(d.points.size(), n);
  EXPECT_EQ(stats.shortcut_corners, n) << "every corner of a hole is an inward corner for outward offsets";
  EXPECT_GT(stats.dropped_samples, 0u);
  // Every edge of the displaced outline runs forward along the segment its first point belongs to.
  std::size_t backward = 0;
  for (std::size_t j = 0; j < d.points.size(); ++j) {
    const Vec2& p = d.points[j];
    const Vec2& q = d.points[(j + 1) % d.points.size()];
    const std::size_t i = d.segment[j];
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % n];
    const double along = (q[0] - p[0]) * (b[0] - a[0]) + (q[1] - p[1]) * (b[1] - a[1]);
    if (along < 0) {
      ++backward;
      ADD_FAILURE() << "edge " << j << " runs back along segment " << i << " from (" << p[0] << ", " << p[1] << ") to ("
                    << q[0] << ", " << q[1] << ")";
      if (backward > 3) break;
    }
  }
  // Where the offsets differ the corner lies at both offsets: C + a from one line, C - a from
  // the other (eq. 3), not at their mean.
  std::size_t at_both = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& b = ring[i];
    for (std::size_t j = 0; j < d.points.size(); ++j) {
      const Vec2& p = d.points[j];
      if (d.segment[j] != i) continue;
      // Distance right of the travel along a line through u and v.
      const auto right = [&p](const Vec2& u, const Vec2& v) {
        const double dx = v[0] - u[0], dy = v[1] - u[1];
        return ((p[0] - u[0]) * dy - (p[1] - u[1]) * dx) / std::hypot(dx, dy);
      };
      const Vec2& a = ring[(i + n - 1) % n];
      const Vec2& c = ring[(i + 1) % n];
      if (std::abs(right(a, b) - offset(i + n - 1, 1)) < 1e-9 && std::abs(right(b, c) - offset(i, 0)) < 1e-9) ++at_both;
      break;  // the first point of segment i is its corner
    }
  }
  EXPECT_EQ(at_both, n);
}

// ---- Fold-backs ----

// A long straight edge with a 10 um fold-back in it, as the resolution leaves where it rounds a
// crossing: (10, 0) -> (9.99, 1e-4) and on. Both corners of the fold-back turn by nearly 180
// degrees, where eq. 3 explodes; they take the mean offset along the normal of the long
// segment beside them. The edge's offset must stay on the one line y = -d: along the short
// segment's normal the corner would jump 2 d into the part, a notch in a straight wall.
TEST(PinnedFoldBack, ARoundingFoldBackInAStraightEdgeLeavesItsOffsetStraight) {
  const slice::Loop loop = loop_of({{0, 0}, {10, 0}, {9.99, 1e-4}, {20, 2e-4}, {20, 10}, {0, 10}});
  hatch::HatchSettings s;
  s.sampling_mm = 1000;  // corners only
  for (const double d : {0.1, 0.18, -0.05}) {
    SCOPED_TRACE("offset " + std::to_string(d));
    hatch::DisplaceStats stats;
    const hatch::DisplacedLoop out = hatch::displace_loop(loop, [d](std::size_t, double) { return d; }, s, stats);
    ASSERT_FALSE(out.points.empty());
    // The points that belong to the fold-back's two corners (segments 1 and 2 start there).
    std::size_t checked = 0;
    for (std::size_t j = 0; j < out.points.size(); ++j) {
      if (out.segment[j] != 1 && out.segment[j] != 2) continue;
      ++checked;
      EXPECT_NEAR(out.points[j][1], -d, 1e-3) << "corner of segment " << out.segment[j] << " at x " << out.points[j][0];
      EXPECT_NEAR(out.points[j][0], out.segment[j] == 1 ? 10 : 9.99, 1e-3);
    }
    EXPECT_EQ(checked, 2u);
  }
}

// ---- Eq. 4: the width of a segment from the tone over that segment ----

using test::prism;

// A 20 mm square whose top and bottom show a tone rising linearly from 0.1 to 0.9 along x.
// Eq. 4 gives each segment the tone averaged over it: over a linear ramp, the mean of the
// segment's points (checked here with 21 of them, not with the ends the planner uses). A width
// from the tone at one end lags the texture by half a piece in the direction the line runs.
TEST(PinnedHorizontalHatching, EachSegmentsWidthIsFromTheToneAveragedOverIt) {
  toolpath::ToolpathSettings s;
  s.prime_tower = false;
  s.skirt_loops = 0;
  const hatch::Region square{{{-10, -10}, {10, -10}, {10, 10}, {-10, 10}}, {}};
  const auto tone = [](double x) { return 0.5 + 0.04 * x; };
  const toolpath::SkinLightness ramp = [&](double x, double, double, bool) { return std::optional<double>(tone(x)); };
  const auto plans = toolpath::plan_toolpaths(prism({square}, 12), ramp, s);
  for (const std::size_t i : {std::size_t{0}, std::size_t{11}}) {  // the hatched bottom (black) and top (white)
    SCOPED_TRACE("layer " + std::to_string(i));
    const toolpath::LayerPlan& plan = plans[i];
    ASSERT_GT(plan.stats.hatched_skin_segments, 100u);
    const bool white = plan.colour == hatch::Colour::white;
    std::size_t checked = 0, off = 0;
    double worst = 0;
    for (const toolpath::Path& p : plan.paths) {
      if (p.feature != toolpath::Feature::skin && p.feature != toolpath::Feature::top_skin) continue;
      for (std::size_t k = 0; k < p.segment_count(); ++k) {
        const Vec2& a = p.points[k];
        const Vec2& b = p.points[k + 1];
        if (std::abs(b[0] - a[0]) < 1e-3) continue;  // no gradient along it: says nothing
        double mean = 0;
        for (int m = 0; m <= 20; ++m) mean += tone(a[0] + (b[0] - a[0]) * m / 20.0) / 21;
        const double want = (white ? mean : 1 - mean) * s.hatch_line_distance;
        worst = std::max(worst, std::abs(p.width[k] - want));
        off += std::abs(p.width[k] - want) > 1e-9 ? 1 : 0;
        ++checked;
      }
    }
    EXPECT_GT(checked, 100u);
    EXPECT_EQ(off, 0u) << "largest difference " << worst << " mm";
  }
}

// ---- Tool changes in the G-code ----

toolpath::Path square_wall(double cx, double cy, double side, bool retract) {
  toolpath::Path p;
  p.feature = toolpath::Feature::wall_outer;
  p.closed = true;
  const double h = side / 2;
  p.points = {{cx - h, cy - h}, {cx + h, cy - h}, {cx + h, cy + h}, {cx - h, cy + h}};
  p.width.assign(4, 0.4);
  p.speed.assign(4, 20);
  p.retract = retract;
  return p;
}

// Eight 0.2 mm layers, the tools alternating from tool 0; each layer two squares 15 mm apart,
// the travel between them retracted (so a tool is parked with and without a travel retraction
// before it).
std::vector<toolpath::LayerPlan> alternating_layers() {
  std::vector<toolpath::LayerPlan> layers;
  for (std::size_t i = 0; i < 8; ++i) {
    toolpath::LayerPlan l;
    l.index = i;
    l.height = 0.2;
    l.z = 0.2 * static_cast<double>(i + 1);
    l.extruder = static_cast<int>(i % 2);
    l.colour = l.extruder == 0 ? hatch::Colour::black : hatch::Colour::white;
    l.paths = {square_wall(i % 4 < 2 ? -10 : 10, 0, 8, true), square_wall(i % 4 < 2 ? 10 : -10, 0, 8, true)};
    layers.push_back(std::move(l));
  }
  return layers;
}

// Two tools that differ in every number a tool change uses.
gcode::Machine two_tools(bool relative_e) {
  gcode::Machine m;
  m.relative_e = relative_e;
  auto& a = m.extruders[0];
  a.initial_temperature = 220, a.print_temperature = 205, a.standby_temperature = 170;
  a.retraction_distance = 4, a.tool_change_retraction = 12, a.prime_after_change = 0.8;
  auto& b = m.extruders[1];
  b.initial_temperature = 215, b.print_temperature = 200, b.standby_temperature = 165;
  b.retraction_distance = 5, b.tool_change_retraction = 14, b.prime_after_change = 1.3;
  return m;
}

std::string written(const std::vector<toolpath::LayerPlan>& layers, const gcode::Machine& m, const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("hatch3d_pinned_" + std::string(info->name()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  gcode::write_gcode(path, layers, m, {});
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The filament a tool moves without printing: what the parked tool pulls back, and what the
// tool taking over pushes before its first bead. A nozzle parked with its filament pulled back by
// tool_change_retraction does not ooze; taking over, it must push that back and prime_after_change
// more (what oozed or dried meanwhile), or its first beads are starved.
TEST(PinnedToolChange, TheParkedToolPullsBackItsRetractionAndTheNextPushesItBackPlusItsPrime) {
  for (const bool relative : {false, true}) {
    SCOPED_TRACE(relative ? "relative E" : "absolute E");
    const gcode::Machine m = two_tools(relative);
    const test::GcodeText g = test::read_moves(written(alternating_layers(), m, relative ? "rel.gcode" : "abs.gcode"));
    std::map<int, double> pulled_when_parked;  // per tool: filament pulled back when it was last parked
    std::size_t changes = 0;
    for (const test::GCommand& c : g.commands) {
      if (c.code != "T" || c.layer < 0) continue;
      ++changes;
      const int to = c.tool;
      ASSERT_GT(c.moves_before, 0u);
      const int from = g.moves[c.moves_before - 1].tool;
      ASSERT_NE(from, to);
      // Back from the T to the old tool's last bead.
      double pulled = 0;
      for (std::size_t k = c.moves_before; k-- > 0 && !g.moves[k].extrudes();)
        if (g.moves[k].filament_only()) pulled -= g.moves[k].de;
      EXPECT_NEAR(pulled, m.extruders[static_cast<std::size_t>(from)].tool_change_retraction, 1e-4)
          << "tool " << from << " parked at layer " << c.layer;
      pulled_when_parked[from] = pulled;
      // Forward from the T to the new tool's first bead.
      double pushed = 0;
      for (std::size_t k = c.moves_before; k < g.moves.size() && !g.moves[k].extrudes(); ++k)
        if (g.moves[k].filament_only()) pushed += g.moves[k].de;
      EXPECT_NEAR(pushed, pulled_when_parked[to] + m.extruders[static_cast<std::size_t>(to)].prime_after_change, 1e-4)
          << "tool " << to << " taking over at layer " << c.layer;
    }
    EXPECT_EQ(changes, 7u);
  }
}

// Temperatures at a tool change: the tool taking over waits (M109) at its initial temperature on
// the first layer it prints and at its print temperature on every later one, and the pre-heat in
// the layer before (M104 T) aims at that same temperature, so the wait is short and the layer is
// printed at the temperature its settings name.
TEST(PinnedToolChange, TheToolTakingOverIsHeatedToItsFirstLayerOrPrintTemperature) {
  const gcode::Machine m = two_tools(false);
  const test::GcodeText g = test::read_moves(written(alternating_layers(), m, "temperatures.gcode"));
  std::map<int, int> first_layer;  // per tool: the first layer it extrudes on
  for (const test::GMove& mv : g.moves)
    if (mv.extrudes() && mv.layer >= 0 && !first_layer.count(mv.tool)) first_layer[mv.tool] = mv.layer;
  ASSERT_EQ(first_layer.size(), 2u);
  std::size_t changes = 0, initial = 0;
  for (std::size_t i = 0; i < g.commands.size(); ++i) {
    const test::GCommand& c = g.commands[i];
    if (c.code != "T" || c.layer < 0) continue;
    ++changes;
    const auto& x = m.extruders[static_cast<std::size_t>(c.tool)];
    const bool first = first_layer[c.tool] == c.layer;
    initial += first ? 1 : 0;
    const double want = first ? x.initial_temperature : x.print_temperature;
    SCOPED_TRACE("T" + std::to_string(c.tool) + " at layer " + std::to_string(c.layer));
    // The wait after the T, before any move of the new tool's layer.
    double waited = NAN;
    for (std::size_t j = i + 1; j < g.commands.size() && g.commands[j].moves_before == c.moves_before; ++j)
      if (g.commands[j].code == "M109" && g.commands[j].tool == c.tool) waited = g.commands[j].s;
    EXPECT_EQ(waited, want);
    // The last heating command for this tool before the change is its pre-heat.
    double preheat = NAN;
    for (std::size_t j = 0; j < i; ++j)
      if (g.commands[j].code == "M104" && g.commands[j].tool_named && g.commands[j].tool == c.tool && g.commands[j].layer >= 0)
        preheat = g.commands[j].s;
    EXPECT_EQ(preheat, want);
  }
  EXPECT_EQ(changes, 7u);
  EXPECT_EQ(initial, 1u) << "tool 1 starts at layer 1; tool 0's first layer follows the start code";
}


// ---- Retraction ----

toolpath::Path line_path(toolpath::Feature feature, std::vector<Vec2> points, bool retract) {
  toolpath::Path p;
  p.feature = feature;
  p.points = std::move(points);
  p.width.assign(p.segment_count(), 0.4);
  p.speed.assign(p.segment_count(), 20);
  p.retract = retract;
  return p;
}

// The planner marks a travel that leaves the part (retract) or stays inside it (combed); the
// G-code pulls the filament back only before a travel that leaves the part and is at least
// min_travel_for_retraction long: inside the part oozing lands where the part is, and very short
// travels ooze nothing worth the time.
TEST(PinnedRetraction, OnlyTravelsLeavingThePartAndLongEnoughRetract) {
  gcode::Machine m;
  toolpath::LayerPlan l;
  l.z = 0.2;
  l.height = 0.2;
  l.paths = {square_wall(0, 0, 8, false),
             // 9.9 mm from the square's start, marked as inside the part: no retraction.
             line_path(toolpath::Feature::wall_inner, {{3, 3}, {3, -3}}, false),
             // 1 mm away, leaving the part: shorter than min_travel_for_retraction (1.5 mm).
             line_path(toolpath::Feature::fill, {{2, -3}, {2, 3}}, true),
             // 18 mm away, leaving the part: retracted.
             line_path(toolpath::Feature::skin, {{20, 3}, {20, -3}}, true)};
  l.paths[0].feature = toolpath::Feature::prime_tower;
  const test::GcodeText g = test::read_moves(written({l}, m, "retraction.gcode"));
  // Per ;TYPE: block, the filament pulled back between the previous block's last bead and its first.
  std::map<std::string, double> pulled;
  std::string previous;
  double back = 0;
  for (const test::GMove& mv : g.moves) {
    if (mv.layer < 0) continue;
    if (mv.extrudes()) {
      if (mv.feature != previous) pulled[mv.feature] = back;
      previous = mv.feature;
      back = 0;
    } else if (mv.filament_only() && mv.de < 0) {
      back -= mv.de;
    }
  }
  ASSERT_EQ(pulled.size(), 4u);
  EXPECT_EQ(pulled["WALL-INNER"], 0.0) << "a travel inside the part";
  EXPECT_EQ(pulled["FILL"], 0.0) << "a travel shorter than min_travel_for_retraction";
  EXPECT_NEAR(pulled["SKIN"], m.extruders[0].retraction_distance, 1e-4) << "a long travel leaving the part";
}

// ---- Wall order ----

// Each island is printed walls first, then what lies inside them (skin, infill): lines that end
// on the inner wall are laid against it, and the walls of one island are not broken up by the
// travels of another's infill.
TEST(PinnedWalls, EachIslandsWallsComeBeforeItsSkinAndInfill) {
  toolpath::ToolpathSettings s;
  s.prime_tower = false;
  s.skirt_loops = 0;
  const hatch::Region a{{{-10, -10}, {-2, -10}, {-2, 10}, {-10, 10}}, {}}, b{{{2, -10}, {10, -10}, {10, 10}, {2, 10}}, {}};
  const auto plans = toolpath::plan_toolpaths(prism({a, b}, 20), nullptr, s);
  std::size_t islands = 0;
  for (const toolpath::LayerPlan& plan : plans) {
    SCOPED_TRACE("layer " + std::to_string(plan.index));
    std::map<bool, std::vector<toolpath::Feature>> order;  // per island (by the side of x = 0)
    for (const toolpath::Path& p : plan.paths) order[p.points[0][0] > 0].push_back(p.feature);
    ASSERT_EQ(order.size(), 2u);
    for (const auto& [right, features] : order) {
      const auto is_wall = [](toolpath::Feature f) {
        return f == toolpath::Feature::wall_outer || f == toolpath::Feature::wall_inner;
      };
      const auto first_inside = std::find_if_not(features.begin(), features.end(), is_wall);
      ASSERT_NE(first_inside, features.begin()) << "no wall first";
      EXPECT_EQ(std::find_if(first_inside, features.end(), is_wall), features.end())
          << (right ? "right" : "left") << " island: a wall after its skin or infill";
      EXPECT_NE(first_inside, features.end()) << "nothing inside the walls";
      ++islands;
    }
  }
  EXPECT_EQ(islands, 40u);
}

// Walls are printed from the inside out, the outer wall last: the outer wall, the one whose
// offsets show the tone, is laid against the inner walls already there instead of into the air
// (plan_toolpaths.cpp says so where it groups the walls). DISABLED: it fails today. The walls are
// grouped inside out, but order_paths then orders them by nearest neighbour from where the head
// is, which is the outer wall first on every layer (the bundled cube's G-code: WALL-OUTER before
// WALL-INNER on all its layers). Reported with the mutation run (bench/mutants.md,
// walls-outside-in); enable it with the fix.
TEST(PinnedWalls, DISABLED_EachIslandsWallsArePrintedFromTheInsideOut) {
  toolpath::ToolpathSettings s;
  s.prime_tower = false;
  s.skirt_loops = 0;
  s.wall_count = 3;
  const hatch::Region a{{{-10, -10}, {-2, -10}, {-2, 10}, {-10, 10}}, {}}, b{{{2, -10}, {10, -10}, {10, 10}, {2, 10}}, {}};
  const auto plans = toolpath::plan_toolpaths(prism({a, b}, 20), nullptr, s);
  for (const toolpath::LayerPlan& plan : plans) {
    SCOPED_TRACE("layer " + std::to_string(plan.index));
    // Per island (by the side of x = 0), the walls' areas in print order.
    std::map<bool, std::vector<std::pair<toolpath::Feature, double>>> walls;
    for (const toolpath::Path& p : plan.paths) {
      if (p.feature != toolpath::Feature::wall_outer && p.feature != toolpath::Feature::wall_inner) continue;
      double area = 0;
      for (std::size_t k = 0; k < p.points.size(); ++k) {
        const Vec2& u = p.points[k];
        const Vec2& v = p.points[(k + 1) % p.points.size()];
        area += 0.5 * (u[0] * v[1] - v[0] * u[1]);
      }
      walls[p.points[0][0] > 0].push_back({p.feature, std::abs(area)});
    }
    ASSERT_EQ(walls.size(), 2u);
    for (const auto& [right, order] : walls) {
      ASSERT_EQ(order.size(), 3u);
      EXPECT_EQ(order.back().first, toolpath::Feature::wall_outer) << (right ? "right" : "left") << " island";
      for (std::size_t k = 1; k < order.size(); ++k) EXPECT_GT(order[k].second, order[k - 1].second) << "wall " << k;
    }
  }
}

}  // namespace
}  // namespace hatch3d
