// SPDX-License-Identifier: GPL-3.0-or-later
// The appearance preview's stage (src/render) on inputs whose answer is known: a bead's drawn
// width and height are its eq. 5 cross-section's, walls of joined beads show no cracks and their
// corners are round, each filament shows its colour (albedo luminance Y of the colour, white share
// 0 and 1, the darker colour the dark filament), the camera's convention, G-code read as a
// printer moves (volume to width, layer heights, the machine transform undone, arcs, tools,
// feature types, the filaments' colours, refusals), a uniform grey target stays the grey its tone
// map asks for, the bundled cube's faces show their cells' tones, surface classes, the eye
// model's kernel (sum 1, Naesaenen's a, fine layer stripes blurred to their mean, coarse tones
// kept), physical mixing (layers of the two filaments blur to the Murray-Davies luminance, half
// white is L* 73, not 58), comparisons (a target against itself, a print lighter by a known
// amount in L* and in white share), determinism across thread counts, PNG files, and the sag of
// beads that overhang the layer below (by the overhang over A, at most a layer; none supported).
#include <png.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/colour.h"
#include "core/error.h"
#include "mesh/mesh.h"
#include "obj_text.h"
#include "render/render.h"
#include "test_paths.h"
#include "texture/texture.h"
#include "tone/tone.h"
#include "toolpath/toolpath.h"

namespace hatch3d {
namespace {

namespace fs = std::filesystem;
using render::Bead;
using render::Box;
using render::Camera;
using render::Render;

constexpr double kPi = 3.14159265358979323846;

const double kYDark = colour::relative_luminance(tone::kDefaultDark);    // #333333: L* 21
const double kYLight = colour::relative_luminance(tone::kDefaultLight);  // #f0f0eb: L* 95

// A tone map whose filaments are pure black and white: the target shows each tone's own
// lightness (L* 0..100 scaled onto 0..100).
tone::ToneMap identity_tones() {
  tone::ToneSettings s;
  s.dark = {0, 0, 0};
  s.light = {1, 1, 1};
  return tone::ToneMap(s);
}

std::string slurp_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Bead bead(render::Vec3 from, render::Vec3 to, double width, double height, int tool = 0) {
  Bead b;
  b.from = from, b.to = to, b.width = width, b.height = height, b.tool = tool;
  return b;
}

Camera camera(const std::string& view, double ppm, const Box& box) {
  return render::make_camera(render::parse_view(view), ppm, box);
}

std::size_t at(const Render& r, int i, int j) {
  return static_cast<std::size_t>(j) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(i);
}

// The pixel whose area holds the model point p.
std::pair<int, int> pixel_of(const Camera& c, const render::Vec3& p) {
  const double sx = p[0] * c.right[0] + p[1] * c.right[1] + p[2] * c.right[2];
  const double sy = p[0] * c.up[0] + p[1] * c.up[1] + p[2] * c.up[2];
  return {static_cast<int>(std::floor((sx - c.left) * c.px_per_mm)), static_cast<int>(std::floor((c.top - sy) * c.px_per_mm))};
}

// Coverage summed along column i and along row j: the drawn extent in pixels, to a fraction of
// a pixel thanks to the samples.
double column_coverage(const Render& r, int i) {
  double s = 0;
  for (int j = 0; j < r.height; ++j) s += r.coverage[at(r, i, j)];
  return s;
}
double row_coverage(const Render& r, int j) {
  double s = 0;
  for (int i = 0; i < r.width; ++i) s += r.coverage[at(r, i, j)];
  return s;
}
int covered_in_column(const Render& r, int i) {
  int n = 0;
  for (int j = 0; j < r.height; ++j) n += r.covered(at(r, i, j));
  return n;
}

// ---------------------------------------------------------------------------------------------
// Beads

TEST(RenderBead, FootprintWidthAndHeightAreTheEq5CrossSections) {
  // Stadiums (w >= h) and a round bead narrower than its layer, at 300 dpi and finer.
  struct Case {
    double w, h;
  };
  for (const int samples : {3, 1}) {
    for (const double ppm : {render::kDefaultPxPerMm, 40.0}) {
      for (const Case c : {Case{0.35, 0.1}, Case{0.6, 0.2}, Case{0.07, 0.1}}) {
        SCOPED_TRACE("w " + std::to_string(c.w) + " h " + std::to_string(c.h) + " px/mm " + std::to_string(ppm) +
                     " samples " + std::to_string(samples));
        if (samples == 1 && c.w * ppm < 3) continue;  // one sample per pixel cannot see a sub-pixel bead's area
        render::Shading shading;
        shading.supersampling = samples;
        const std::vector<Bead> beads = {bead({-5, 0, 1}, {5, 0, 1}, c.w, c.h)};
        const Box box{{-6, -2, 0}, {6, 2, 2}};
        // From above the footprint is the width; from the front the height is the layer's, or the
        // round bead's diameter.
        const Camera top = camera("top", ppm, box);
        const Render r = render::render_beads(beads, top, {}, shading);
        const int mid = pixel_of(top, {0, 0, 1}).first;
        EXPECT_NEAR(column_coverage(r, mid), c.w * ppm, 1.0);
        EXPECT_NEAR(covered_in_column(r, mid), c.w * ppm, 1.0);
        const Camera front = camera("front", ppm, box);
        const Render f = render::render_beads(beads, front, {}, shading);
        EXPECT_NEAR(column_coverage(f, pixel_of(front, {0, 0, 1}).first), std::min(c.w, c.h) * ppm, 1.0);
        // The footprint's area: the segment and a round cap of half the width at each end.
        double area = 0;
        for (const float v : r.coverage) area += v;
        // One sample per pixel decides each edge pixel whole: only the widths are within a pixel.
        if (samples > 1) {
          EXPECT_NEAR(area, (10 * c.w + kPi * c.w * c.w / 4) * ppm * ppm, 0.03 * area + 2) << "px^2";
        }
        if (c.w * ppm > 3) {
          // Each end within a pixel.
          EXPECT_NEAR(row_coverage(r, pixel_of(top, {0, 0, 1}).second), (10 + c.w) * ppm, samples > 1 ? 1.0 : 2.0);
        }
      }
    }
  }
}

TEST(RenderBead, SeenFromEveryViewWithItsLitSideTowardTheEye) {
  const std::vector<Bead> beads = {bead({-2, -1, 1}, {2, 1, 1}, 0.5, 0.2)};
  const Box box{{-3, -3, 0}, {3, 3, 2}};
  for (const std::string view : {"front", "back", "left", "right", "top", "iso", "30,-20", "200,60", "0,-90"}) {
    SCOPED_TRACE(view);
    const Camera c = camera(view, 30, box);
    const Render r = render::render_beads(beads, c, {});
    double facing = 0;
    std::size_t covered = 0, away = 0;
    for (std::size_t i = 0; i < r.coverage.size(); ++i) {
      if (!r.covered(i)) continue;
      const double d = r.normal[i][0] * c.toward_eye[0] + r.normal[i][1] * c.toward_eye[1] + r.normal[i][2] * c.toward_eye[2];
      facing += d;
      away += d < -0.2;
      ++covered;
    }
    ASSERT_GT(covered, 100u);
    EXPECT_GT(facing / static_cast<double>(covered), 0.3) << "the normals seen should face the eye";
    EXPECT_EQ(away, 0u) << "pixels showing a surface that faces away (back faces drawn)";
  }
}

TEST(RenderBead, WallsOfJoinedBeadsShowNoCracksAndRoundCorners) {
  // A circular wall sampled every 0.1 mm (as the hatching samples outlines), five layers.
  const double radius = 5, w = 0.4, h = 0.2;
  std::vector<Bead> beads;
  const int n = 314;
  for (int layer = 1; layer <= 5; ++layer) {
    for (int k = 0; k < n; ++k) {
      const double a0 = 2 * kPi * k / n, a1 = 2 * kPi * (k + 1) / n;
      beads.push_back(bead({radius * std::cos(a0), radius * std::sin(a0), layer * h},
                           {radius * std::cos(a1), radius * std::sin(a1), layer * h}, w, h, layer % 2));
    }
  }
  const Box box{{-6, -6, 0}, {6, 6, 1.2}};
  const double ppm = 40;
  const Camera top = camera("top", ppm, box);
  const Render r = render::render_beads(beads, top, {});
  std::size_t holes = 0;
  for (int k = 0; k < 3600; ++k) {
    const double a = 2 * kPi * k / 3600;
    for (const double d : {-0.12, 0.0, 0.12}) {
      const auto [i, j] = pixel_of(top, {(radius + d) * std::cos(a), (radius + d) * std::sin(a), 1});
      holes += r.coverage[at(r, i, j)] < 1;
    }
  }
  EXPECT_EQ(holes, 0u) << "pixels on the wall from above that are not wholly covered";
  // From the front the stacked layers cover their band without a gap between layers.
  const Camera front = camera("front", ppm, box);
  const Render f = render::render_beads(beads, front, {});
  std::size_t gaps = 0;
  for (double x = -4; x <= 4; x += 0.05) {
    for (double z = 0.02; z < 0.98; z += 0.01) {
      const auto [i, j] = pixel_of(front, {x, -radius, z});
      gaps += f.coverage[at(f, i, j)] < 1;
    }
  }
  EXPECT_EQ(gaps, 0u) << "pixels between the layers of the wall that are not wholly covered";

  // A square corner: the joint is round (what a nozzle leaves), not a miter: inside half a
  // width of the corner point is covered, out along the diagonal beyond it is not.
  const std::vector<Bead> corner = {bead({-3, 0, 1}, {0, 0, 1}, w, h), bead({0, 0, 1}, {0, 3, 1}, w, h)};
  const Render c = render::render_beads(corner, top, {});
  const double s = std::sqrt(0.5);
  const auto [ci, cj] = pixel_of(top, {0.8 * w / 2 * s, -0.8 * w / 2 * s, 1});
  EXPECT_EQ(c.coverage[at(c, ci, cj)], 1.0f) << "the outside of the corner within half a width";
  const auto [mi, mj] = pixel_of(top, {0.62 * w * s, -0.62 * w * s, 1});  // a miter would reach 0.71 w
  EXPECT_EQ(c.coverage[at(c, mi, mj)], 0.0f) << "the joint reaches out like a miter";
}

TEST(RenderBead, EachFilamentShowsItsColourAndTheDarkerIsTheDarkOne) {
  const std::vector<Bead> beads = {bead({-3, -1, 1}, {3, -1, 1}, 0.6, 0.2, 0), bead({-3, 1, 1}, {3, 1, 1}, 0.6, 0.2, 1),
                                   bead({-3, 0, 1}, {3, 0, 1}, 0.6, 0.2, 2)};
  const Box box{{-4, -2, 0}, {4, 2, 2}};
  const Camera top = camera("top", 20, box);
  const auto [i0, j0] = pixel_of(top, {0, -1, 1});
  const auto [i1, j1] = pixel_of(top, {0, 1, 1});
  const auto [i2, j2] = pixel_of(top, {0, 0, 1});
  const Render r = render::render_beads(beads, top, {});
  // The albedo is the colour's luminance Y (linear light), the white share the filament's.
  EXPECT_NEAR(r.luminance[at(r, i0, j0)], kYDark, 1e-6);
  EXPECT_NEAR(r.luminance[at(r, i1, j1)], kYLight, 1e-6);
  EXPECT_EQ(r.white_share[at(r, i0, j0)], 0.0f);
  EXPECT_EQ(r.white_share[at(r, i1, j1)], 1.0f);
  EXPECT_EQ(r.white_share[at(r, i2, j2)], 0.5f) << "a third tool is neither filament";
  EXPECT_NEAR(r.luminance[at(r, i2, j2)], colour::relative_luminance(render::BeadStyle{}.other), 1e-6);
  // T0 light and T1 a dark red: the darker colour is the dark filament whatever its tool, and
  // the picture shows its colour.
  const render::Rgb red = *colour::parse_hex("#a02828");
  const render::BeadStyle swapped = render::filament_style({tone::kDefaultLight, red}, "test");
  EXPECT_EQ(swapped.dark_tool, 1);
  EXPECT_EQ(swapped.light_tool, 0);
  const Render s = render::render_beads(beads, top, swapped);
  EXPECT_EQ(s.white_share[at(s, i0, j0)], 1.0f);
  EXPECT_EQ(s.white_share[at(s, i1, j1)], 0.0f);
  EXPECT_NEAR(s.luminance[at(s, i1, j1)], colour::relative_luminance(red), 1e-6);
  const std::uint8_t* px = &s.rgb[3 * at(s, i1, j1)];
  EXPECT_GT(px[0], px[1] + 40) << "the dark filament is drawn red";
  // The shaded picture shows the dark filament darker than the light one.
  EXPECT_LT(r.rgb[3 * at(r, i0, j0)] + 60, r.rgb[3 * at(r, i1, j1)]);
  EXPECT_EQ(r.coverage[0], 0.0f);
  EXPECT_EQ(r.luminance[0], 0.0f);
  EXPECT_EQ(r.white_share[0], 0.0f);
  // Two equally light colours make no tone.
  EXPECT_THROW(render::filament_style({red, red}, "test"), InputError);
}

TEST(RenderBead, PrimeTowerAndSkirtAreHiddenUnlessAsked) {
  std::vector<Bead> beads = {bead({-3, 0, 1}, {3, 0, 1}, 0.5, 0.2), bead({-3, 2, 1}, {3, 2, 1}, 0.5, 0.2)};
  beads[1].role = render::BeadRole::prime_tower;
  const Box box{{-4, -1, 0}, {4, 3, 2}};
  const Camera top = camera("top", 20, box);
  const auto [i, j] = pixel_of(top, {0, 2, 1});
  EXPECT_EQ(render::render_beads(beads, top, {}).coverage[static_cast<std::size_t>(j * top.width + i)], 0.0f);
  render::BeadStyle shown;
  shown.show_support = true;
  EXPECT_EQ(render::render_beads(beads, top, shown).coverage[static_cast<std::size_t>(j * top.width + i)], 1.0f);
  EXPECT_LT(render::bead_box(beads, false).max[1], 1);
  EXPECT_GT(render::bead_box(beads, true).max[1], 2);
}

TEST(RenderBead, SameBeadsGiveTheSameBuffersWhateverTheThreads) {
  std::vector<Bead> beads;
  for (int k = 0; k < 2000; ++k) {
    const double a = 0.37 * k, z = 0.1 * (k / 100 + 1);
    beads.push_back(bead({3 * std::cos(a), 3 * std::sin(a), z}, {3 * std::cos(a + 0.3), 3 * std::sin(a + 0.4), z}, 0.4, 0.1, k % 2));
  }
  const Camera c = camera("iso", 30, render::grow(render::bead_box(beads, false), 1));
  const Render many = render::render_beads(beads, c, {});
  Render one;
  tbb::task_arena(1).execute([&] { one = render::render_beads(beads, c, {}); });
  EXPECT_EQ(many.rgb, one.rgb);
  EXPECT_EQ(many.luminance, one.luminance);
  EXPECT_EQ(many.white_share, one.white_share);
  EXPECT_EQ(many.coverage, one.coverage);
  EXPECT_EQ(many.depth, one.depth);
  // These beads overhang each other everywhere: the sag shows, the same way with one thread.
  render::BeadStyle rigid;
  rigid.sag = false;
  EXPECT_NE(render::render_beads(beads, c, rigid).rgb, many.rgb);
}

// The lowest row of column i whose pixel is mostly the white filament (white share of the
// covered samples above a half), -1 if none.
int lowest_white_row(const Render& r, int i) {
  for (int j = r.height - 1; j >= 0; --j)
    if (r.covered(at(r, i, j)) && r.white_share[at(r, i, j)] > 0.5f) return j;
  return -1;
}

TEST(RenderBead, BeadsOverhangingTheLayerBelowSagOverItByTheOverhangOverA) {
  // Two layers of 0.1 mm: a black bead on the bed, a white one above it moved towards the eye
  // (-y) by `shift`. Seen from the front, the white bead's lower edge hangs min(shift / 1.6, h)
  // lower with sag than rigid: 0.16 mm of overhang sags 0.1 mm (DESIGN.md eq. 1, A = 1.6).
  const double w = 0.4, h = 0.1, ppm = 200;
  struct Case {
    double shift, sag;
  };
  for (const Case c : {Case{0, 0}, Case{0.08, 0.05}, Case{0.16, 0.1}, Case{0.3, 0.1}, Case{-0.16, 0}}) {
    SCOPED_TRACE("shift " + std::to_string(c.shift));
    const std::vector<Bead> beads = {bead({-3, 0, h}, {3, 0, h}, w, h, 0), bead({-3, -c.shift, 2 * h}, {3, -c.shift, 2 * h}, w, h, 1)};
    const Box box{{-4, -1, -0.1}, {4, 1, 0.4}};
    const Camera front = camera("front", ppm, box);
    render::BeadStyle rigid;
    rigid.sag = false;
    const Render sagged = render::render_beads(beads, front, {});
    const Render stiff = render::render_beads(beads, front, rigid);
    for (const double x : {-1.0, 0.0, 2.0}) {
      const int i = pixel_of(front, {x, 0, 0}).first;
      const int js = lowest_white_row(sagged, i), jr = lowest_white_row(stiff, i);
      ASSERT_GE(js, 0);
      ASSERT_GE(jr, 0);
      // Rigid: the white bead's colour ends at its layer's bottom, z = h.
      EXPECT_NEAR(jr, pixel_of(front, {x, 0, h}).second, 1);
      EXPECT_NEAR((js - jr) / ppm, c.sag, 1.0 / ppm) << "rows " << js << " and " << jr;
    }
    if (c.shift == 0) {
      // A supported bead does not move at all.
      EXPECT_EQ(sagged.rgb, stiff.rgb);
      EXPECT_EQ(sagged.depth, stiff.depth);
    } else if (c.sag > 0) {
      // The hanging side is nearer than the black bead behind it: the depth buffer says so.
      const auto [i, j] = pixel_of(front, {0, 0, h - c.sag / 2});
      EXPECT_GT(sagged.depth[at(sagged, i, j)], stiff.depth[at(stiff, i, j)]);
      EXPECT_EQ(sagged.white_share[at(sagged, i, j)], 1.0f);
      // Its widest point is now a vertical strip of height s, lit like a wall facing the eye.
      const auto [is, js] = pixel_of(front, {0, 0, 1.5 * h - c.sag / 2});
      EXPECT_LT(sagged.normal[at(sagged, is, js)][1], -0.99f);
      EXPECT_LT(sagged.normal[at(sagged, i, j)][1], -0.5f) << "the hanging part faces the eye";
    }
    // The side that does not overhang stays put: from the back the white bead ends where it did.
    const Camera back = camera("back", ppm, box);
    const Render from_back = render::render_beads(beads, back, {});
    const Render from_back_rigid = render::render_beads(beads, back, rigid);
    if (c.shift >= 0) {
      for (const double x : {-1.0, 0.0, 2.0}) {
        const int i = pixel_of(back, {x, 0, 0}).first;
        EXPECT_EQ(lowest_white_row(from_back, i), lowest_white_row(from_back_rigid, i));
      }
      // The first layer has no layer below: the black bead does not hang (its colour ends at
      // the bed, z = 0, seen from the back where no white curtain hides it).
      const auto [ib, jb] = pixel_of(back, {0, 0, 0.005});
      EXPECT_EQ(from_back.white_share[at(from_back, ib, jb)], 0.0f);
    }
    EXPECT_EQ(sagged.coverage[at(sagged, pixel_of(front, {0, 0, 0}).first, pixel_of(front, {0, 0, -0.01}).second)], 0.0f)
        << "nothing hangs below the bed";
  }
  // The ratio is a plain option: A = 3.2 halves the sag.
  const std::vector<Bead> beads = {bead({-3, 0, h}, {3, 0, h}, w, h, 0), bead({-3, -0.16, 2 * h}, {3, -0.16, 2 * h}, w, h, 1)};
  const Camera front = camera("front", ppm, {{-4, -1, -0.1}, {4, 1, 0.4}});
  render::BeadStyle soft, rigid;
  soft.sag_ratio = 3.2;
  rigid.sag = false;
  const int i = pixel_of(front, {0, 0, 0}).first;
  EXPECT_NEAR((lowest_white_row(render::render_beads(beads, front, soft), i) -
               lowest_white_row(render::render_beads(beads, front, rigid), i)) / ppm,
              0.05, 1.0 / ppm);
}

TEST(RenderBead, WidthFromAreaInvertsEq5) {
  for (const double h : {0.1, 0.2, 0.3}) {
    for (const double w : {0.05, 0.1, 0.2, 0.35, 0.7, 1.2}) {
      EXPECT_NEAR(render::bead_width(toolpath::bead_area(w, h), h), w, 1e-12) << "w " << w << " h " << h;
    }
  }
  EXPECT_EQ(render::bead_width(0, 0.1), 0);
  EXPECT_EQ(render::bead_width(0.1, 0), 0);
}

// ---------------------------------------------------------------------------------------------
// G-code

double area_of(double diameter) { return kPi * diameter * diameter / 4; }

// E for a bead of width w, height h and length L with filament d.
double e_for(double w, double h, double length, double d = 1.75) { return toolpath::bead_area(w, h) * length / area_of(d); }

std::string fixed(double v, int decimals = 5) {
  char s[64];
  std::snprintf(s, sizeof s, "%.*f", decimals, v);
  return s;
}

TEST(RenderGcode, WidthFollowsFromTheExtrudedVolumeInAbsoluteAndRelativeE) {
  const double e = e_for(0.4, 0.2, 10);
  const std::string absolute = "M82\nG92 E0\nG1 Z0.2 F600\nG0 X0 Y0\nG1 X10 Y0 E" + fixed(e, 8) + "\nG1 X10 Y5 E" +
                               fixed(e + e_for(0.3, 0.2, 5), 8) + "\n";
  const std::string relative = "M83\nG1 Z0.2\nG0 X0 Y0\nG1 X10 Y0 E" + fixed(e, 8) + "\nG92 E0\nG1 X10 Y5 E" +
                               fixed(e_for(0.3, 0.2, 5), 8) + "\n";
  for (const std::string& text : {absolute, relative}) {
    const render::GcodeRead g = render::parse_gcode(text, "test.gcode");
    ASSERT_EQ(g.beads.size(), 2u);
    EXPECT_NEAR(g.beads[0].width, 0.4, 1e-6);
    EXPECT_NEAR(g.beads[1].width, 0.3, 1e-6);
    EXPECT_NEAR(g.beads[0].height, 0.2, 1e-12);
    EXPECT_EQ(g.beads[1].from, (render::Vec3{10, 0, 0.2}));
    EXPECT_EQ(g.beads[1].to, (render::Vec3{10, 5, 0.2}));
    EXPECT_FALSE(g.transformed);
    ASSERT_EQ(g.volume_mm3.size(), 1u);
    EXPECT_NEAR(g.volume_mm3[0], toolpath::bead_area(0.4, 0.2) * 10 + toolpath::bead_area(0.3, 0.2) * 5, 1e-6);
  }
  // --filament-diameter for files that do not say: 2.85 mm filament gives 2.65 times the volume.
  render::GcodeOptions o;
  o.filament_diameter = 2.85;
  EXPECT_NEAR(render::parse_gcode(absolute, "t", o).volume_mm3[0] /
                  render::parse_gcode(absolute, "t").volume_mm3[0],
              area_of(2.85) / area_of(1.75), 1e-9);
}

TEST(RenderGcode, RetractionsPrimesWipesAndTravelsAreNoBeads) {
  const double e = e_for(0.4, 0.2, 10);
  const std::string text = "G1 Z0.2\nG1 X0 Y0\nG1 E-5 F1500\nG1 E0\nG0 X20 Y20\nG1 X21 Y20 E-1\nG0 X20 Y20\nG1 E0\n"
                           "G1 X30 Y20 E" + fixed(e, 8) + "\nG1 E" + fixed(e + 3, 8) + "\nG0 X0 Y0\n";
  const render::GcodeRead g = render::parse_gcode(text, "t");
  ASSERT_EQ(g.beads.size(), 1u);
  EXPECT_EQ(g.beads[0].from, (render::Vec3{20, 20, 0.2}));
  EXPECT_NEAR(g.beads[0].width, 0.4, 1e-6);
  EXPECT_NEAR(g.volume_mm3[0], toolpath::bead_area(0.4, 0.2) * 10, 1e-6) << "the prime of 3 mm counts as no bead";
}

TEST(RenderGcode, LayerHeightIsTheZStepAndTheFirstLayerItsOwnZ) {
  // A 0.3 mm first layer, then 0.2 mm layers, with a z-hop travel between (no extrusion up there).
  std::string text = "M83\n";
  double z = 0;
  for (const double step : {0.3, 0.2, 0.2}) {
    z += step;
    text += "G0 Z" + fixed(z, 3) + "\nG0 X0 Y0\nG1 X10 Y0 E" + fixed(e_for(0.4, step, 10), 8) + "\nG0 Z" +
            fixed(z + 0.5, 3) + "\nG0 X5 Y5\nG0 Z" + fixed(z, 3) + "\nG1 X5 Y10 E" + fixed(e_for(0.4, step, 5), 8) + "\n";
  }
  const render::GcodeRead g = render::parse_gcode(text, "t");
  ASSERT_EQ(g.beads.size(), 6u);
  const double expected[6] = {0.3, 0.3, 0.2, 0.2, 0.2, 0.2};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(g.beads[i].height, expected[i], 1e-9) << "bead " << i;
    EXPECT_NEAR(g.beads[i].width, 0.4, 1e-6) << "bead " << i;
  }
  EXPECT_EQ(g.layers, 3u);
}

TEST(RenderGcode, SettingsUndoTheMachineTransformPerTool) {
  // Bed = model + origin (bed centre 110 + object_x 5, 110 - 3) - nozzle offset of the tool.
  const std::string settings =
      ";SETTING machine_width = 220\n;SETTING machine_depth = 220\n;SETTING machine_origin_at_center = false\n"
      ";SETTING object_x = 5\n;SETTING object_y = -3\n;SETTING apply_nozzle_offsets = true\n"
      ";SETTING extruder0.offset_x = 0\n;SETTING extruder0.offset_y = 0\n;SETTING extruder0.filament_diameter = 2.85\n"
      ";SETTING extruder1.offset_x = 18\n;SETTING extruder1.offset_y = 1\n;SETTING extruder1.filament_diameter = 2.85\n"
      ";SETTING black_extruder = 1\n;SETTING white_extruder = 0\n";
  const double e = e_for(0.35, 0.1, 10, 2.85);
  // The model segment (0, 0) -> (10, 0) printed by T0, then by T1.
  const std::string body = ";Source: some/mesh.obj\nM82\nT0\nG92 E0\nG0 Z0.1\nG0 X115 Y107\nG1 X125 Y107 E" + fixed(e, 8) +
                           "\nT1\nG92 E0\nG0 Z0.2\nG0 X97 Y106\nG1 X107 Y106 E" + fixed(e_for(0.35, 0.1, 10, 2.85), 8) + "\n";
  const render::GcodeRead g = render::parse_gcode(body + settings, "t");
  EXPECT_TRUE(g.transformed);
  EXPECT_EQ(g.source, "some/mesh.obj");
  EXPECT_EQ(g.black_tool, 1);
  EXPECT_EQ(g.white_tool, 0);
  ASSERT_EQ(g.beads.size(), 2u);
  for (const Bead& b : g.beads) {
    EXPECT_NEAR(b.from[0], 0, 1e-9);
    EXPECT_NEAR(b.from[1], 0, 1e-9);
    EXPECT_NEAR(b.to[0], 10, 1e-9);
    EXPECT_NEAR(b.width, 0.35, 1e-6) << "from the settings' 2.85 mm filament";
  }
  EXPECT_EQ(g.beads[1].tool, 1);
  // Without apply_nozzle_offsets nothing is added back.
  std::string off = body + settings;
  off.replace(off.find("apply_nozzle_offsets = true"), 27, "apply_nozzle_offsets = false");
  EXPECT_NEAR(render::parse_gcode(off, "t").beads[1].from[0], -18, 1e-9);
}

TEST(RenderGcode, ToolColoursAreTheSettingsElseTheOlderFilesBlackExtruderElseTheDefaults) {
  const std::string body = "M83\nG1 Z0.2\nG1 X10 Y0 E1\n";
  const render::Rgb red = *colour::parse_hex("#a02828");
  // extruderN.colour lines, as hatch3d writes them now.
  const render::GcodeRead now =
      render::parse_gcode(body + ";SETTING extruder0.colour = #f0f0eb\n;SETTING extruder1.colour = #A02828\n", "t");
  ASSERT_TRUE(now.tool_colour[0] && now.tool_colour[1]);
  EXPECT_EQ(render::tool_colours(now), (std::array<render::Rgb, 2>{tone::kDefaultLight, red}));
  // An older hatch3d file: black_extruder / white_extruder, drawn in the default colours.
  const render::GcodeRead older = render::parse_gcode(body + ";SETTING black_extruder = 1\n;SETTING white_extruder = 0\n", "t");
  EXPECT_EQ(older.black_tool, 1);
  EXPECT_EQ(render::tool_colours(older), (std::array<render::Rgb, 2>{tone::kDefaultLight, tone::kDefaultDark}));
  // Another slicer's file: T0 dark, T1 light.
  EXPECT_EQ(render::tool_colours(render::parse_gcode(body, "t")),
            (std::array<render::Rgb, 2>{tone::kDefaultDark, tone::kDefaultLight}));
  // A colour that is none is said and left at its default.
  const render::GcodeRead odd = render::parse_gcode(body + ";SETTING extruder1.colour = blue\n", "t");
  EXPECT_FALSE(odd.tool_colour[1].has_value());
  EXPECT_EQ(std::count_if(odd.warnings.begin(), odd.warnings.end(),
                          [](const std::string& w) { return w.find("extruder1.colour = 'blue'") != std::string::npos; }),
            1);
  EXPECT_EQ(render::tool_colours(odd)[1], tone::kDefaultLight);
  // parse_rgb reads colours as settings do, and names the option that gave a bad one.
  EXPECT_EQ(render::parse_rgb("f0F0eb", "--x"), tone::kDefaultLight);
  for (const std::string bad : {"red", "#12345", "#1234567", "#12345g", "", "#"}) {
    try {
      render::parse_rgb(bad, "--tool-colours");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "--tool-colours");
    }
  }
}

TEST(RenderGcode, ToolCommandsAndFeatureTypes) {
  const double e = e_for(0.4, 0.2, 10);
  const std::string text = "M83\nG1 Z0.2\nM104 T1 S175 ; a temperature, not a tool change\n;TYPE:PRIME-TOWER\n"
                           "G1 X10 Y0 E" + fixed(e, 8) + "\nT1\n;TYPE:SKIRT\nG1 X10 Y10 E" + fixed(e, 8) +
                           "\n;TYPE:WALL-OUTER\nN12 G1 X0 Y10 E" + fixed(e, 8) + "*71\n;TYPE:Wipe tower\nG1 X0 Y0 E" + fixed(e, 8) + "\n";
  const render::GcodeRead g = render::parse_gcode(text, "t");
  ASSERT_EQ(g.beads.size(), 4u);
  EXPECT_EQ(g.beads[0].tool, 0);
  EXPECT_EQ(g.beads[0].role, render::BeadRole::prime_tower);
  EXPECT_EQ(g.beads[1].tool, 1);
  EXPECT_EQ(g.beads[1].role, render::BeadRole::skirt);
  EXPECT_EQ(g.beads[2].role, render::BeadRole::part);
  EXPECT_EQ(g.beads[3].role, render::BeadRole::prime_tower);
}

TEST(RenderGcode, ArcsAndInchesAreReadAsTheyMove) {
  // A half circle of radius 5 (G3, counter-clockwise from (5, 0) to (-5, 0) about the origin),
  // extruding a 0.4 x 0.2 bead all along it.
  const double length = kPi * 5;
  const std::string arc = "M83\nG1 Z0.2\nG0 X5 Y0\nG3 X-5 Y0 I-5 J0 E" + fixed(e_for(0.4, 0.2, length), 8) + "\n";
  const render::GcodeRead g = render::parse_gcode(arc, "t");
  ASSERT_GT(g.beads.size(), 10u);
  double total = 0, widest = 0;
  for (const Bead& b : g.beads) {
    total += std::hypot(b.to[0] - b.from[0], b.to[1] - b.from[1]);
    widest = std::max(widest, std::abs(std::hypot(b.to[0], b.to[1]) - 5));
    EXPECT_GE(b.to[1], -1e-9) << "a counter-clockwise arc from +x to -x runs through +y";
    EXPECT_NEAR(b.width, 0.4, 0.002);
  }
  EXPECT_NEAR(total, length, 0.01);
  EXPECT_LT(widest, 1e-9) << "chord ends lie on the circle";
  EXPECT_NEAR(g.volume_mm3[0], toolpath::bead_area(0.4, 0.2) * length, 1e-6);
  // The same half circle by R, clockwise the other way round.
  const render::GcodeRead r = render::parse_gcode("M83\nG1 Z0.2\nG0 X-5 Y0\nG2 X5 Y0 R5 E1\n", "t");
  for (const Bead& b : r.beads) EXPECT_GE(b.to[1], -1e-9);
  // G20: inches.
  const render::GcodeRead in = render::parse_gcode("G20\nM83\nG1 Z0.01\nG1 X1 Y0 E0.01\n", "t");
  ASSERT_EQ(in.beads.size(), 1u);
  EXPECT_NEAR(in.beads[0].to[0], 25.4, 1e-12);
  EXPECT_NEAR(in.beads[0].height, 0.254, 1e-12);
}

TEST(RenderGcode, MalformedNumbersNonFiniteValuesAndFilesWithoutExtrusionAreRefused) {
  const auto refused = [](const std::string& text, const std::string& says) {
    try {
      render::parse_gcode(text, "bad.gcode");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "bad.gcode");
      EXPECT_NE(e.reason().find(says), std::string::npos) << e.reason();
      EXPECT_EQ(e.reason().find('\n'), std::string::npos) << "one line";
    }
  };
  refused("G1 Z0.2\nG1 X1.2.3 Y0 E1\n", "line 2");
  refused("G1 Z0.2\nG1 Xnan Y0 E1\n", "non-finite");
  refused("G1 Z0.2\nG1 X1 Yinf E1\n", "non-finite");
  refused("G1 Z0.2\nG1 X1 Y0 E#\n", "line 2");
  refused("", "no extrusion");
  refused("G0 X10 Y10\nG1 X20 Y20\nG1 E5\n", "no extrusion");
  refused(std::string("\x89PNG\r\n\x1a\n\0\0\0", 12), "");
  EXPECT_THROW(render::read_gcode(::testing::TempDir() + "no-such-file.gcode"), InputError);
  EXPECT_THROW(render::read_gcode(::testing::TempDir()), InputError);
}

TEST(RenderGcode, CommandNumbersBeyondAnyCodeAreIgnored) {
  // Found by scripts/fuzz (fuzz_gcode_read): a G number beyond an int was cast to one (undefined
  // behaviour). Such commands move nothing; the moves around them are read as usual.
  const render::GcodeRead r =
      render::parse_gcode("M83\nG1 Z0.2 F600\nG4444444444444444444444444444441 Z01\nG-3 X7\n"
                          "G1 X10 Y0 E1\nG1 X10 Y10 E1\n",
                          "big.gcode");
  ASSERT_EQ(r.beads.size(), 2u);
  EXPECT_EQ(r.beads[0].from[2], 0.2);
  EXPECT_EQ(r.beads[1].to[0], 10.0);
  EXPECT_EQ(r.beads[1].to[1], 10.0);
}

TEST(RenderGcode, ArcsOfAbsurdRadiusAreReadWithoutOverflow) {
  // Found by scripts/fuzz (fuzz_gcode_read): an arc whose centre lies 7.7e110 mm away (G-code
  // numbers have no exponent: 111 digits) has a chord step of 0, and its infinite chord count was
  // cast to int (undefined behaviour). It is now drawn with the most chords an arc gets; the
  // lines before and after it read as usual.
  const std::string far = "77" + std::string(109, '0');
  const render::GcodeRead r = render::parse_gcode(
      "M83\nG1 Z0.2 F600\nG1 X1 Y1 E0.1\nG3 X0 Y10 J" + far + " E2\nG1 X0 Y0 E0.1\n", "far.gcode");
  ASSERT_GE(r.beads.size(), 3u);
  EXPECT_EQ(r.beads.back().to[0], 0.0);
  EXPECT_EQ(r.beads.back().to[1], 0.0);
  // A centre so far that its distance overflows a double is refused with the line.
  const std::string huge = "15" + std::string(307, '0');
  try {
    render::parse_gcode("M83\nG1 Z0.2 F600\nG3 X0 Y10 I" + huge + " J" + huge + " E2\n", "inf.gcode");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find("beyond any number"), std::string::npos) << e.reason();
  }
}

// ---------------------------------------------------------------------------------------------
// Camera

TEST(RenderCamera, FrontLooksAlongPlusYWithXRightAndZUp) {
  const render::View front = render::parse_view("front");
  EXPECT_EQ(front.azimuth_deg, 0);
  EXPECT_EQ(front.elevation_deg, 0);
  const Camera c = render::make_camera(front, 10, {{-5, -5, 0}, {5, 5, 10}});
  EXPECT_NEAR(c.toward_eye[1], -1, 1e-15) << "the eye is on the -y side";
  EXPECT_EQ(c.width, 100);
  EXPECT_EQ(c.height, 100);
  // A bead on the -y side in front of one on the +y side, one higher up, one to the right.
  const std::vector<Bead> beads = {bead({-4, 3, 2}, {4, 3, 2}, 0.5, 0.3, 1), bead({-4, -3, 2}, {0, -3, 2}, 0.5, 0.3, 0),
                                   bead({2, 0, 8}, {4, 0, 8}, 0.5, 0.3, 0)};
  const Render r = render::render_beads(beads, c, {});
  const auto [i_left, j_low] = pixel_of(c, {-2, 0, 1.85});
  const auto [i_right, j_low2] = pixel_of(c, {2, 0, 1.85});
  EXPECT_EQ(r.white_share[at(r, i_left, j_low)], 0.0f) << "the nearer (-y) black bead hides the white one";
  EXPECT_EQ(r.white_share[at(r, i_right, j_low2)], 1.0f) << "the white bead shows where nothing is before it";
  const auto [i_high, j_high] = pixel_of(c, {3, 0, 7.85});
  EXPECT_LT(j_high, j_low) << "z up";
  EXPECT_GT(i_high, c.width / 2) << "x right";
  EXPECT_EQ(r.coverage[at(r, i_high, j_high)], 1.0f);
  // The other named views.
  EXPECT_EQ(render::parse_view("right").azimuth_deg, 90);
  EXPECT_EQ(render::parse_view("back").azimuth_deg, 180);
  EXPECT_EQ(render::parse_view("left").azimuth_deg, 270);
  EXPECT_EQ(render::parse_view("top").elevation_deg, 90);
  EXPECT_NEAR(render::parse_view("iso").elevation_deg, 35.2644, 1e-4);
  const render::View custom = render::parse_view("30,-15.5");
  EXPECT_EQ(custom.azimuth_deg, 30);
  EXPECT_EQ(custom.elevation_deg, -15.5);
  const Camera right = render::make_camera(render::parse_view("right"), 10, {{-5, -5, 0}, {5, 5, 10}});
  EXPECT_NEAR(right.toward_eye[0], 1, 1e-15);
  EXPECT_NEAR(right.right[1], 1, 1e-15) << "the right view has +y to the right";
  const Camera top = render::make_camera(render::parse_view("top"), 10, {{-5, -5, 0}, {5, 5, 10}});
  EXPECT_NEAR(top.up[1], 1, 1e-15) << "the top view has +y up";
}

TEST(RenderCamera, AbsurdResolutionsViewsAndFramesAreRefused) {
  const Box box{{0, 0, 0}, {10, 10, 10}};
  const render::View v;
  for (const double ppm : {0.0, -1.0, std::nan(""), HUGE_VAL, 2000.0}) {
    EXPECT_THROW(render::make_camera(v, ppm, box), InputError) << ppm;  // 2000 px/mm: 400 megapixels
  }
  EXPECT_NO_THROW(render::make_camera(v, 500, box));  // 25 megapixels
  EXPECT_THROW(render::make_camera(v, 10, {{0, 0, 0}, {std::nan(""), 1, 1}}), InputError);
  EXPECT_THROW(render::make_camera(v, 10, {{1, 0, 0}, {0, 1, 1}}), InputError);
  for (const std::string bad : {"sideways", "10", "10,95", "nan,0", "0,nan", "1,2,3", ",", "inf,0", "FRONT"}) {
    EXPECT_THROW(render::parse_view(bad), InputError) << bad;
  }
  try {
    render::make_camera(v, 2000, box);
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "--px-per-mm");
    EXPECT_NE(e.reason().find("megapixels"), std::string::npos) << e.reason();
  }
}

// ---------------------------------------------------------------------------------------------
// Target

// A box x in [-a, a], y in [-b, b], z in [0, c]; `front_mtl` on the -y face (UVs u = x, v = z
// across it), `other_mtl` elsewhere (empty: no material).
std::string box_obj(double a, double b, double c, const std::string& mtllib, const std::string& front_mtl,
                    const std::string& other_mtl) {
  std::ostringstream o;
  if (!mtllib.empty()) o << "mtllib " << mtllib << "\n";
  const double x[2] = {-a, a}, y[2] = {-b, b}, z[2] = {0, c};
  for (int k = 0; k < 8; ++k) o << "v " << x[k & 1] << " " << y[(k >> 1) & 1] << " " << z[(k >> 2) & 1] << "\n";
  o << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
  // Vertex k+1 is (x[k&1], y[k>>1&1], z[k>>2]). Faces counter-clockwise from outside.
  if (!front_mtl.empty()) o << "usemtl " << front_mtl << "\n";
  o << "f 1/1 2/2 6/3 5/4\n";  // -y
  if (!other_mtl.empty()) o << "usemtl " << other_mtl << "\n";
  o << "f 2 4 8 6\nf 4 3 7 8\nf 3 1 5 7\nf 5 6 8 7\nf 1 3 4 2\n";
  return o.str();
}

TEST(RenderTarget, UniformlyGreyMeshGivesThatGrey) {
  const std::string path = test::write_temp("grey.obj", box_obj(5, 3, 8, "", "", ""));
  const mesh::TexturedMesh m = mesh::load_mesh(path);
  texture::ToneOptions options;
  options.default_grey = 0.37;
  const texture::MeshTones tones = texture::prepare_tones(m, options);
  // The default tone map (#333333 and #f0f0eb, range filaments): L* 37 is asked of the print as
  // L* 21 + 0.37 (95 - 21), printed with the Murray-Davies share of white. Pure black and white
  // filaments show the tone itself.
  const tone::ToneMap filaments, identity = identity_tones();
  EXPECT_NEAR(filaments.target_lightness(0.37), filaments.dark_lightness() + 0.37 * (filaments.light_lightness() - filaments.dark_lightness()), 1e-12);
  EXPECT_NEAR(identity.target_lightness(0.37), 0.37, 1e-9);
  for (const tone::ToneMap* map : {&filaments, &identity}) {
    for (const std::string view : {"front", "iso", "top", "200,-30"}) {
      SCOPED_TRACE(view);
      const Camera c = camera(view, 12, render::grow(render::mesh_box(m), 1));
      const Render r = render::render_mesh(m, tones, *map, c);
      std::size_t covered = 0;
      for (std::size_t i = 0; i < r.coverage.size(); ++i) {
        if (r.coverage[i] <= 0) continue;
        ++covered;
        ASSERT_NEAR(r.luminance[i], map->target_luminance(0.37), 1e-6) << "pixel " << i;
        ASSERT_NEAR(r.white_share[i], map->white_share(0.37), 1e-6) << "pixel " << i;
      }
      EXPECT_GT(covered, 1000u);
      // The lightness picture shows L* of that luminance: the lightness asked for.
      const render::Image l = render::lightness_image(r);
      for (std::size_t i = 0; i < r.coverage.size(); ++i) {
        if (r.coverage[i] < 1) continue;
        ASSERT_EQ(l.pixels[2 * i], std::lround(255 * map->target_lightness(0.37))) << "pixel " << i;
        ASSERT_EQ(l.pixels[2 * i + 1], 255);
      }
    }
  }
  // Shown as the grey whose CIE lightness is 37.
  EXPECT_NEAR(texture::tone_of_color({render::grey_of_tone(0.37, texture::ToneSource::lightness),
                                      render::grey_of_tone(0.37, texture::ToneSource::lightness),
                                      render::grey_of_tone(0.37, texture::ToneSource::lightness), 1},
                                     texture::ToneSource::lightness),
              0.37, 1e-9);
  EXPECT_NEAR(render::grey_of_tone(0.05, texture::ToneSource::lightness),
              render::grey_of_tone(texture::tone_of_color({render::grey_of_tone(0.05, texture::ToneSource::lightness), 0, 0, 1},
                                                          texture::ToneSource::red),
                                   texture::ToneSource::red),
              1e-12);
}

TEST(RenderTarget, CubeSampleFacesShowTheirCellsTones) {
  const std::string path = test::project_data("samples/cube/cube.obj");
  const mesh::TexturedMesh m = mesh::load_mesh(path);
  const texture::MeshTones tones = texture::prepare_tones(m);
  // data/README.md: digit n on face n, on a background of tone 0.92, 0.78, ... 0.22.
  const std::pair<const char*, double> faces[] = {{"front", 0.92}, {"right", 0.78}, {"top", 0.64},
                                                  {"0,-90", 0.50}, {"left", 0.36},  {"back", 0.22}};
  for (const auto& [view, tone] : faces) {
    SCOPED_TRACE(view);
    const Camera c = camera(view, 8, render::grow(render::mesh_box(m), 1));
    const Render r = render::render_mesh(m, tones, identity_tones(), c);
    std::vector<float> seen;
    for (std::size_t i = 0; i < r.coverage.size(); ++i)
      if (r.coverage[i] == 1) seen.push_back(static_cast<float>(colour::lightness_of_luminance(r.luminance[i])));
    ASSERT_GT(seen.size(), 10000u);
    std::nth_element(seen.begin(), seen.begin() + static_cast<long>(seen.size() / 2), seen.end());
    EXPECT_NEAR(seen[seen.size() / 2], tone, 0.01) << "the background of the face's digit";
  }
}

TEST(RenderTarget, SurfaceClassesFollowTheNormalsSlope) {
  using render::SurfaceClass;
  const auto cls = [](double elevation_deg, double max_slope = 80) {
    const double e = elevation_deg * kPi / 180;
    return render::surface_class({static_cast<float>(std::cos(e)), 0.0f, static_cast<float>(std::sin(e))}, max_slope);
  };
  EXPECT_EQ(cls(0), SurfaceClass::vertical);
  EXPECT_EQ(cls(9.9), SurfaceClass::vertical);
  EXPECT_EQ(cls(-9.9), SurfaceClass::vertical);
  EXPECT_EQ(cls(10.1), SurfaceClass::diagonal);
  EXPECT_EQ(cls(45), SurfaceClass::diagonal);
  EXPECT_EQ(cls(-79.9), SurfaceClass::diagonal);
  EXPECT_EQ(cls(80.1), SurfaceClass::horizontal);
  EXPECT_EQ(cls(-90), SurfaceClass::horizontal);
  EXPECT_EQ(cls(70, 60), SurfaceClass::horizontal) << "max_slope decides";
  EXPECT_EQ(render::surface_class({0, 0, 0}, 80), SurfaceClass::none);
  // On the can seen from above at an angle: its side is vertical, its top horizontal.
  const mesh::TexturedMesh m = mesh::load_mesh(test::project_data("samples/can/can.obj"));
  const texture::MeshTones tones = texture::prepare_tones(m);
  const Camera c = camera("0,30", 8, render::grow(render::mesh_box(m), 1));
  const Render r = render::render_mesh(m, tones, tone::ToneMap(), c);
  const auto [si, sj] = pixel_of(c, {0, -16.5, 20});
  const auto [ti, tj] = pixel_of(c, {0, 0, 40});
  EXPECT_EQ(render::surface_class(r.normal[at(r, si, sj)], 80), SurfaceClass::vertical);
  EXPECT_EQ(render::surface_class(r.normal[at(r, ti, tj)], 80), SurfaceClass::horizontal);
}

TEST(RenderTarget, RealMeshSilhouettesMirrorBetweenOppositeViews) {
  // The duck of ../shared/data: orthographic silhouettes from opposite sides are mirror images.
  const std::string path = test::shared_data("textured/duck/duck.dae");
  HATCH3D_REQUIRE_SHARED(path);
  mesh::LoadOptions lo;
  lo.scale = 0.1;
  const mesh::TexturedMesh m = mesh::load_mesh(path, lo);
  const texture::MeshTones tones = texture::prepare_tones(m);
  const Box box = render::grow(render::mesh_box(m), 1);
  const double ppm = 600 / std::max(box.max[0] - box.min[0], box.max[2] - box.min[2]);
  const tone::ToneMap identity = identity_tones();
  const Render front = render::render_mesh(m, tones, identity, camera("front", ppm, box));
  const Render back = render::render_mesh(m, tones, identity, camera("back", ppm, box));
  ASSERT_EQ(front.width, back.width);
  ASSERT_EQ(front.height, back.height);
  std::size_t covered = 0, differ = 0;
  double lo_tone = 1, hi_tone = 0;
  for (int j = 0; j < front.height; ++j) {
    for (int i = 0; i < front.width; ++i) {
      const bool f = front.covered(at(front, i, j)), b = back.covered(at(back, front.width - 1 - i, j));
      covered += f;
      differ += f != b;
      if (f) {
        const double l = colour::lightness_of_luminance(front.luminance[at(front, i, j)]);
        lo_tone = std::min(lo_tone, l), hi_tone = std::max(hi_tone, l);
      }
    }
  }
  ASSERT_GT(covered, 20000u);
  EXPECT_LT(static_cast<double>(differ), 0.02 * static_cast<double>(covered));
  EXPECT_GT(hi_tone - lo_tone, 0.2) << "the texture shows";
}

// ---------------------------------------------------------------------------------------------
// The eye model and the comparison

TEST(RenderEye, KernelSumsToOneWithNaesaenensSpread) {
  for (const double distance : {150.0, 300.0, 1000.0}) {
    render::EyeModel eye;
    eye.viewing_distance_mm = distance;
    const render::BlurKernel k = render::eye_kernel(eye, render::kDefaultPxPerMm);
    EXPECT_NEAR(std::accumulate(k.weights.begin(), k.weights.end(), 0.0), 1.0, 1e-12);
    // 2 pi a = (mm per degree) / (c ln L + d).
    const double mm_per_degree = 2 * distance * std::tan(0.5 * kPi / 180);
    EXPECT_NEAR(2 * kPi * k.a_mm, mm_per_degree / (0.525 * std::log(11.0) + 3.91), 1e-12);
    // Cut where 1 % of the weight is left outside: about 100 a.
    EXPECT_NEAR(k.radius_px / render::kDefaultPxPerMm, 100 * k.a_mm, 1.0 / render::kDefaultPxPerMm + 1e-9);
    // Radially symmetric and falling.
    const int r = k.radius_px, side = 2 * r + 1;
    const auto w = [&](int x, int y) { return k.weights[static_cast<std::size_t>((y + r) * side + x + r)]; };
    EXPECT_DOUBLE_EQ(w(3, 1), w(-1, 3));
    EXPECT_GT(w(0, 0), w(1, 0));
    EXPECT_GT(w(1, 0), w(5, 0));
  }
  EXPECT_NEAR(render::eye_kernel({}, render::kDefaultPxPerMm).a_mm, 0.1612, 0.0001);
  render::EyeModel bad;
  bad.viewing_distance_mm = -1;
  EXPECT_THROW(render::eye_kernel(bad, 10), InputError);
  bad.viewing_distance_mm = std::nan("");
  EXPECT_THROW(render::eye_kernel(bad, 10), InputError);
}

TEST(RenderEye, UniformFieldStaysUniformWhateverTheCoverage) {
  const int w = 300, h = 200;
  std::vector<float> values(w * h, 0.3f), weights(w * h, 1.0f);
  // Holes and partial coverage: the normalised blur must not mix the background in.
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      if ((i / 17 + j / 11) % 3 == 0) weights[j * w + i] = (i + j) % 2 ? 0.0f : 0.5f;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (weights[i] == 0) values[i] = 0.9f;  // what an uncovered pixel holds must not matter
  const std::vector<float> out = render::blur(values, weights, w, h, render::eye_kernel({}, render::kDefaultPxPerMm));
  std::size_t checked = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (weights[i] > 0) {
      ASSERT_NEAR(out[i], 0.3f, 1e-5) << "pixel " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, out.size() / 2);
}

TEST(RenderEye, LayerStripesBlurToTheirMeanAndCoarseTonesRemain) {
  // 0.1 mm black and white layers at 300 dpi (a 2.36 px period) vanish at 300 mm; a tone step
  // 10 mm wide stays.
  const double ppm = render::kDefaultPxPerMm;
  const int w = 400, h = 400;
  std::vector<float> fine(w * h), coarse(w * h), ones(w * h, 1.0f);
  // The share of each pixel row that is white (as a supersampled render averages it).
  const auto white = [&](double y_mm) { return std::floor(y_mm / 0.2) * 0.1 + std::min(0.1, std::fmod(y_mm, 0.2)); };
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      fine[j * w + i] = static_cast<float>((white((j + 1) / ppm) - white(j / ppm)) * ppm);
      coarse[j * w + i] = static_cast<int>(std::floor(i / ppm / 10)) % 2 ? 0.8f : 0.2f;
    }
  }
  const render::BlurKernel k = render::eye_kernel({}, ppm);
  const std::vector<float> f = render::blur(fine, ones, w, h, k), c = render::blur(coarse, ones, w, h, k);
  double mean = 0;
  for (int j = 150; j < 250; ++j) mean += f[j * w + 200];
  mean /= 100;
  for (int j = 150; j < 250; ++j) EXPECT_NEAR(f[j * w + 200], mean, 0.03) << "the layers show at 300 mm";
  EXPECT_NEAR(mean, 0.5, 0.05);
  EXPECT_LT(c[200 * w + 60], 0.3) << "10 mm dark band";
  EXPECT_GT(c[200 * w + 180], 0.7) << "10 mm light band";
}

Render plaque_target(const std::string& view) {
  static const mesh::TexturedMesh m = mesh::load_mesh(test::project_data("samples/plaque/plaque.obj"));
  static const texture::MeshTones tones = texture::prepare_tones(m);
  return render::render_mesh(m, tones, tone::ToneMap(), camera(view, 6, render::grow(render::mesh_box(m), 1)));
}

TEST(RenderCompare, TargetAgainstItselfHasNoErrorAndFullCorrelation) {
  const Render t = plaque_target("front");
  const render::Comparison c = render::compare_renders(t, t, render::eye_kernel({}, 6), 80);
  for (const render::ToneMetrics* m : {&c.lightness, &c.coverage}) {
    ASSERT_GT(m->all.pixels, 10000u);
    EXPECT_EQ(*m->all.mae, 0.0);
    EXPECT_NEAR(*m->all.correlation, 1.0, 1e-9);
    EXPECT_EQ(m->vertical.pixels, m->all.pixels) << "from the front the plaque shows its vertical face only";
    EXPECT_EQ(m->horizontal.pixels, 0u);
  }
  // The plaque's texture seen in L*/100: within what the default filaments can show.
  EXPECT_GT(*c.lightness.all.target_mean, tone::ToneMap().dark_lightness());
  EXPECT_LT(*c.lightness.all.target_mean, tone::ToneMap().light_lightness());
  // The JSON: the lightness metric at the top with its units, the coverage one beside it; a
  // class with no pixels has null metrics in both.
  const std::string json = render::comparison_json(c, {{"input", "\"plaque\""}});
  EXPECT_EQ(json.find("{\n  \"input\": \"plaque\",\n  \"metric\": \"lightness\",\n  \"units\": \"L*/100\""), 0u) << json;
  const auto coverage = json.find("\"coverage\": {");
  ASSERT_NE(coverage, std::string::npos) << json;
  EXPECT_NE(json.find("\"metric\": \"white share\"", coverage), std::string::npos) << json;
  for (const std::size_t from : {std::size_t{0}, coverage}) {
    const auto h = json.find("\"horizontal\"", from);
    ASSERT_NE(h, std::string::npos);
    EXPECT_NE(json.find("\"mae\": null", h), std::string::npos) << json;
    EXPECT_NE(json.find("\"correlation\": null", h), std::string::npos) << json;
  }
  EXPECT_LT(json.find("\"horizontal\""), coverage) << "the headline's classes come first";
}

TEST(RenderCompare, PrintLighterByATenthHasThatErrorAndStillCorrelates) {
  Render t = plaque_target("iso");
  // Lighter by 0.1 in L*/100 (from a target scaled into 0.8 of its lightness), and, separately,
  // by 0.1 in white share.
  for (float& v : t.luminance) v = static_cast<float>(colour::luminance_of_lightness(0.8 * colour::lightness_of_luminance(v)));
  Render p = t;
  for (float& v : p.luminance) v = static_cast<float>(colour::luminance_of_lightness(colour::lightness_of_luminance(v) + 0.1));
  for (float& v : t.white_share) v *= 0.8f;
  for (std::size_t i = 0; i < p.white_share.size(); ++i) p.white_share[i] = t.white_share[i] + 0.1f;
  const render::Comparison c = render::compare_renders(t, p, render::eye_kernel({}, 6), 80);
  // L* is not linear in Y: where the texture varies within the blur, the blurred L* differ by
  // about, not exactly, 0.1.
  EXPECT_NEAR(*c.lightness.all.mae, 0.1, 2e-3);
  EXPECT_NEAR(*c.lightness.all.correlation, 1.0, 1e-3);
  EXPECT_NEAR(*c.lightness.all.print_mean - *c.lightness.all.target_mean, 0.1, 2e-3);
  EXPECT_NEAR(*c.coverage.all.mae, 0.1, 1e-4);
  EXPECT_NEAR(*c.coverage.all.correlation, 1.0, 1e-6);
  EXPECT_NEAR(*c.coverage.all.print_mean - *c.coverage.all.target_mean, 0.1, 1e-4);
  EXPECT_GT(c.lightness.vertical.pixels, 0u);
  EXPECT_GT(c.lightness.horizontal.pixels, 0u) << "iso sees the top";
  EXPECT_EQ(c.lightness.vertical.pixels + c.lightness.diagonal.pixels + c.lightness.horizontal.pixels,
            c.lightness.all.pixels);
  // The error map (third panel) is red where the print is lighter: 0.1 of the full 0.25.
  const render::Image image = render::comparison_image(t, p, c, render::Shading{}.background);
  const render::ComparisonLayout layout = render::comparison_layout(t.width, t.height);
  ASSERT_EQ(image.width, layout.width);
  ASSERT_EQ(image.height, layout.height);
  const auto [ex, ey] = layout.panel[2];
  std::size_t reddish = 0, compared = 0;
  for (int y = 0; y < t.height; ++y) {
    for (int x = 0; x < t.width; ++x) {
      if (!c.compared[at(t, x, y)]) continue;
      const std::uint8_t* e = &image.pixels[3 * (static_cast<std::size_t>(ey + y) * image.width + ex + x)];
      ++compared;
      // 0.1 of the way to the full colour at 0.25: (235, 165, 163).
      reddish += std::abs(e[0] - 235) <= 3 && std::abs(e[1] - 165) <= 8 && std::abs(e[2] - 163) <= 8;
    }
  }
  ASSERT_GT(compared, 1000u);
  EXPECT_GT(reddish, 0.95 * compared);
  // Each panel is labelled above (ink in the strip over it), and the scale under the error panel
  // runs from the darker colour through white to the lighter one.
  const auto pixel = [&](int x, int y) { return &image.pixels[3 * (static_cast<std::size_t>(y) * image.width + x)]; };
  for (const auto& [px, py] : layout.panel) {
    std::size_t ink = 0;
    for (int y = 0; y < py; ++y)
      for (int x = px; x < px + t.width; ++x) ink += pixel(x, y)[0] < 60;
    EXPECT_GT(ink, 20u) << "no label over the panel at x " << px;
  }
  const int bar_y = layout.scale_bar_top + layout.text_scale;
  const std::uint8_t* left = pixel(ex + t.width / 10 + 1, bar_y);
  const std::uint8_t* middle = pixel(ex + t.width / 2, bar_y);
  const std::uint8_t* right = pixel(ex + t.width - t.width / 10 - 2, bar_y);
  EXPECT_GT(left[2], 180);
  EXPECT_LT(left[0], 60);
  EXPECT_GT(middle[0] + middle[1] + middle[2], 3 * 240);
  EXPECT_GT(right[0], 180);
  EXPECT_LT(right[2], 60);
  // A flat print has no correlation to report.
  Render flat = t;
  for (float& v : flat.luminance) v = 0.2f;
  for (float& v : flat.white_share) v = 0.5f;
  const render::Comparison f = render::compare_renders(t, flat, render::eye_kernel({}, 6), 80);
  EXPECT_FALSE(f.lightness.all.correlation.has_value());
  EXPECT_FALSE(f.coverage.all.correlation.has_value());
  Render other = t;
  other.width -= 1;
  EXPECT_THROW(render::compare_renders(t, other, render::eye_kernel({}, 6), 80), std::invalid_argument);
}

// Layers of the two filaments, seen from the front with rigid beads: each shows its full height,
// so the share of the light one is its height over the pair's.
std::vector<Bead> filament_layers(double dark_height, double light_height, double top) {
  std::vector<Bead> beads;
  double z = 0;
  for (int k = 0; z < top; ++k) {
    const double h = k % 2 ? light_height : dark_height;
    z += h;
    beads.push_back(bead({-10, 0, z}, {10, 0, z}, 0.45, h, k % 2));
  }
  return beads;
}

TEST(RenderCompare, FilamentsMixAsLightNotAsLightness) {
  // Murray-Davies: a pattern with a share f of the light filament looks like
  // Y = (1 - f) Y_dark + f Y_light. With #333333 and #f0f0eb half white is L* 73, not 58.
  const tone::ToneMap tones;
  EXPECT_NEAR(100 * colour::lightness_of_luminance(tones.luminance_of_share(0.5)), 73.3, 0.5);
  EXPECT_NEAR(100 * (tones.dark_lightness() + tones.light_lightness()) / 2, 58, 0.5);
  render::BeadStyle rigid;
  rigid.sag = false;
  // 10 px/mm: the layers' edges fall on pixel edges, so that a window of whole periods holds
  // exactly the share.
  const double ppm = 10;
  struct Case {
    double dark_h, light_h;
  };
  for (const Case k : {Case{0.1, 0.1}, Case{0.3, 0.1}, Case{0.1, 0.3}}) {
    const double f = k.light_h / (k.dark_h + k.light_h);
    SCOPED_TRACE("white share " + std::to_string(f));
    const std::vector<Bead> beads = filament_layers(k.dark_h, k.light_h, 12);
    const Camera front = camera("front", ppm, {{-11, -1, 0}, {11, 1, 12}});
    const Render print = render::render_beads(beads, front, rigid);
    const render::BlurKernel eye = render::eye_kernel({}, ppm);
    render::EyeModel far;
    far.viewing_distance_mm = 1000;
    const render::BlurKernel far_eye = render::eye_kernel(far, ppm);
    const std::vector<float> y = render::blur(print.luminance, print.coverage, print.width, print.height, eye);
    const std::vector<float> share = render::blur(print.white_share, print.coverage, print.width, print.height, eye);
    const std::vector<float> y_far = render::blur(print.luminance, print.coverage, print.width, print.height, far_eye);
    const double mixed = (1 - f) * kYDark + f * kYLight;
    ASSERT_NEAR(mixed, tones.luminance_of_share(f), 1e-12);
    // At 300 mm layers of 0.2 to 0.4 mm are at the eye's limit: a trace of them is left in each
    // pixel; over whole periods, and in each pixel seen from a metre, the blurred luminance is
    // the mix.
    for (const double x : {-5.0, 0.0, 5.0}) {
      for (const double z : {3.0, 6.0, 9.0}) {
        const auto [i0, j0] = pixel_of(front, {x - 1, 0, z + 1.2 - 0.05});
        const auto [i1, j1] = pixel_of(front, {x + 1, 0, z - 1.2 + 0.05});
        double ys = 0, fs = 0, n = 0;
        for (int j = j0; j <= j1; ++j) {
          for (int i = i0; i <= i1; ++i) {
            EXPECT_NEAR(y_far[at(print, i, j)], mixed, 0.02 * mixed) << "pixel " << i << ", " << j;
            ys += y[at(print, i, j)], fs += share[at(print, i, j)], ++n;
          }
        }
        EXPECT_NEAR(ys / n, mixed, 0.002 * mixed) << "x " << x << " z " << z;
        EXPECT_NEAR(fs / n, f, 0.001) << "x " << x << " z " << z;
      }
    }
    // Compared with targets: one of the Murray-Davies lightness agrees; one of the mean of the
    // filaments' L* weighted by the share (what blurring L* would give) is far darker.
    Render target = print;
    const double lab_mean = (1 - f) * tones.dark_lightness() + f * tones.light_lightness();
    const double wrong = colour::luminance_of_lightness(lab_mean);
    for (float& v : target.luminance) v = static_cast<float>(mixed);
    const render::Comparison right = render::compare_renders(target, print, far_eye, 80);
    for (float& v : target.luminance) v = static_cast<float>(wrong);
    const render::Comparison dark = render::compare_renders(target, print, far_eye, 80);
    const double seen = colour::lightness_of_luminance(mixed);
    EXPECT_NEAR(*right.lightness.all.print_mean, seen, 0.005);
    EXPECT_LT(*right.lightness.all.mae, 0.01);
    EXPECT_NEAR(*dark.lightness.all.target_mean, lab_mean, 0.001);
    EXPECT_NEAR(*dark.lightness.all.mae, seen - lab_mean, 0.01);
    EXPECT_GT(seen - lab_mean, f == 0.5 ? 0.14 : 0.08) << "light mixes far lighter than lightness";
  }
}

// ---------------------------------------------------------------------------------------------
// PNG

TEST(RenderPng, WrittenPicturesReadBackAsTheyWereAndFailuresLeaveNothing) {
  const std::string dir = ::testing::TempDir() + "hatch3d_render_png";
  fs::create_directories(dir);
  render::Image image{7, 5, 3, {}};
  for (int i = 0; i < 7 * 5 * 3; ++i) image.pixels.push_back(static_cast<std::uint8_t>(i * 37 % 256));
  const std::string path = dir + "/a.png";
  render::write_png(path, image);
  png_image read{};
  read.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&read, path.c_str()));
  read.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> back(PNG_IMAGE_SIZE(read));
  ASSERT_TRUE(png_image_finish_read(&read, nullptr, back.data(), 0, nullptr));
  EXPECT_EQ(read.width, 7u);
  EXPECT_EQ(read.height, 5u);
  EXPECT_EQ(back, image.pixels);
  // Same image, same bytes.
  render::write_png(dir + "/b.png", image);
  EXPECT_EQ(slurp_file(path), slurp_file(dir + "/b.png"));
  EXPECT_THROW(render::write_png(dir + "/missing/c.png", image), InputError);
  EXPECT_FALSE(fs::exists(dir + "/missing"));
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
}

}  // namespace
}  // namespace hatch3d
