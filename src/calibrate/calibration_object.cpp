// SPDX-License-Identifier: GPL-3.0-or-later
// The calibration print's object as OBJ + MTL text, with the layout of its patches.
//
// Profile (y from the front, z up), counter-clockwise seen from +x: the base (4 mm deep) on the
// bed, the back rising in three bands that lean back ever more (60, 45, 30 degrees from the
// horizontal, facing down), the top, and the front coming down: 30, 45 and 60 degree slopes facing
// up and a 4 mm wall. Extruded along x over 11 blocks of 5 mm, one per share; the blocks share
// their boundary vertices, so the object is one closed manifold surface, and the loader
// triangulates the two end caps (the profile is not convex).
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "calibrate/calibrate.h"
#include "core/colour.h"
#include "core/setting_table.h"

namespace hatch3d::calibrate {
namespace {

constexpr int kShares = 11;         // 0, 0.1, .. 1
constexpr double kBlockWidth = 5;   // mm along x
constexpr double kBand = 16.0 / 3;  // mm: each back band's height
constexpr double kDegrees = 3.14159265358979323846 / 180;

struct ProfileEdge {
  std::string name;  // the patch's surface, or "" for the base and its ends
  double slope_deg;
  bool facing_up;
};

// The tone whose share through `model` is `share` (white_share is non-decreasing in the tone).
double tone_for_share(const tone::ToneMap& model, double share) {
  if (share <= model.white_share(0.0)) return 0.0;
  if (share >= model.white_share(1.0)) return 1.0;
  double lo = 0, hi = 1;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (model.white_share(mid) < share ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::string text(double v) { return settings::format_number(std::round(v * 1e6) / 1e6); }

}  // namespace

CalibrationObject calibration_object(const tone::ToneMap& model, const std::string& mtl_name) {
  // The profile's corners, counter-clockwise, and for each edge from corner i to i + 1 (the last
  // back to the first) the surface it is.
  const auto step = [](const std::array<double, 2>& from, double slope, double rise) {
    return std::array<double, 2>{from[0] + rise / std::tan(slope * kDegrees), from[1] + rise};
  };
  std::vector<std::array<double, 2>> p = {{0, 0}, {4, 0}};
  std::vector<ProfileEdge> edges = {{"", 0, false}};  // the base, on the bed
  for (const double slope : {60.0, 45.0, 30.0}) {
    p.push_back(step(p.back(), slope, kBand));
    edges.push_back({"down" + std::to_string(int(slope)), slope, false});
  }
  std::vector<std::array<double, 2>> front = {{0, 4}};  // the wall's top, then up the slopes
  for (const double slope : {60.0, 45.0, 30.0}) front.push_back(step(front.back(), slope, 4));
  const double top = front.back()[1];
  edges.push_back({"top", 0, true});
  for (int i = 3; i >= 1; --i) {
    p.push_back(front[static_cast<std::size_t>(i)]);
    const int slope = i == 3 ? 30 : i == 2 ? 45 : 60;  // the edge down from front[i] to front[i - 1]
    edges.push_back({"up" + std::to_string(slope), double(slope), true});
  }
  p.push_back(front[0]);
  edges.push_back({"wall", 90, true});  // (0, 4) back to (0, 0)
  const std::size_t n = p.size();

  CalibrationObject out;
  std::ostringstream obj, mtl;
  obj << "# hatch3d calibration object: " << kShares << " blocks of " << text(kBlockWidth) << " mm, one per white share\n";
  obj << "mtllib " << mtl_name << "\n";
  for (int k = 0; k <= kShares; ++k)
    for (const auto& c : p) obj << "v " << text(k * kBlockWidth) << " " << text(c[0]) << " " << text(c[1]) << "\n";
  const auto vertex = [n](int k, std::size_t i) { return static_cast<std::size_t>(k) * n + i + 1; };  // 1-based
  for (int k = 0; k < kShares; ++k) {
    const double share = k / double(kShares - 1);
    char name[16];
    std::snprintf(name, sizeof name, "share_%02d", k * 10);
    // The grey whose lightness is the tone that asks for this share (tone_source lightness).
    const double grey = colour::linear_to_srgb(colour::luminance_of_lightness(tone_for_share(model, share)));
    mtl << "newmtl " << name << "\nKd " << text(grey) << " " << text(grey) << " " << text(grey) << "\n\n";
    obj << "usemtl " << name << "\n";
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      obj << "f " << vertex(k, i) << " " << vertex(k, j) << " " << vertex(k + 1, j) << " " << vertex(k + 1, i) << "\n";
      const ProfileEdge& e = edges[i];
      if (e.name.empty()) continue;
      char id[32];
      std::snprintf(id, sizeof id, "s%02d-%s", k * 10, e.name.c_str());
      // Outward normal of the edge (y, z) -> (dz, -dy) for a counter-clockwise profile; the centre
      // in the object's frame (moved to slice's below).
      const double dy = p[j][0] - p[i][0], dz = p[j][1] - p[i][1], len = std::hypot(dy, dz);
      calibrate::Patch patch{id, e.slope_deg, e.facing_up, share, true,
                             {(k + 0.5) * kBlockWidth, 0.5 * (p[i][0] + p[j][0]), 0.5 * (p[i][1] + p[j][1])},
                             {0, dz / len, -dy / len}};
      out.layout.patches.push_back(patch);
    }
    // The end caps, in the first and last block's grey.
    if (k == 0) {
      obj << "f";
      for (std::size_t i = n; i-- > 0;) obj << " " << vertex(0, i);
      obj << "\n";
    }
    if (k == kShares - 1) {
      obj << "f";
      for (std::size_t i = 0; i < n; ++i) obj << " " << vertex(kShares, i);
      obj << "\n";
    }
  }
  double depth = 0;
  for (const auto& c : p) depth = std::max(depth, c[0]);
  // Slice centres the object on x = y = 0 (it stands on z = 0 already).
  for (calibrate::Patch& patch : out.layout.patches) patch.centre = {patch.centre[0] - kShares * kBlockWidth / 2, patch.centre[1] - depth / 2, patch.centre[2]};
  out.obj = obj.str();
  out.mtl = mtl.str();
  out.size_mm = {kShares * kBlockWidth, depth, top};
  return out;
}

}  // namespace hatch3d::calibrate
