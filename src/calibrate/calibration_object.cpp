// SPDX-License-Identifier: GPL-3.0-or-later
// The calibration print's object as OBJ + MTL text, with the layout of its patches and markers.
//
// Profile (y from the front, z up), counter-clockwise seen from +x: the base (4 mm deep) on the
// bed, the back rising in three bands that lean back ever more (60, 45, 30 degrees from the
// horizontal, facing down), the top, and the front coming down: 30, 45 and 60 degree slopes facing
// up and a wall. Extruded along x over 11 blocks of 4 mm, one per share, between two marker
// blocks: on each face of each marker block one ArUco marker, so that a photo of any face has two
// markers on that face's plane, 45 mm apart, to rectify it by. Every face band is at least as
// tall as a marker with its margin (5.2 mm). All of it is one closed manifold surface (vertices
// shared by position; each marker block's bands split on one grid of x lines, so no edge of one
// band ends inside another's); the loader triangulates the two end caps (the profile is not
// convex).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "calibrate/calibrate.h"
#include "core/colour.h"
#include "core/setting_table.h"
#include "internal/marker_geometry.h"
#include "internal/obj_writer.h"

namespace hatch3d::calibrate {
namespace {

using detail::obj_number;
using detail::ObjWriter;

constexpr int kShares = 11;          // 0, 0.1, .. 1
constexpr double kBlockWidth = 4;    // mm along x
constexpr double kHeight = 16;       // mm: the top
constexpr double kBand = kHeight / 3;  // mm: each back band's height
// A band holds a marker (internal/marker_geometry.h) with a white margin of at least 0.5 mm above
// and below.
constexpr double kCell = detail::kMarkerCell;
using detail::kMarkerBlock;
using detail::kMarkerCells;
constexpr double kLeastBand = detail::kMarkerSide + 2 * 0.5;  // 5.2 mm: the wall and the front slopes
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


}  // namespace

CalibrationObject calibration_object(const tone::ToneMap& model, const std::string& mtl_name) {
  // The profile's corners, counter-clockwise, and for each edge from corner i to i + 1 (the last
  // back to the first) the surface it is.
  const auto step = [](const std::array<double, 2>& from, double slope, double length) {
    return std::array<double, 2>{from[0] + length * std::cos(slope * kDegrees), from[1] + length * std::sin(slope * kDegrees)};
  };
  std::vector<std::array<double, 2>> p = {{0, 0}, {4, 0}};
  std::vector<ProfileEdge> edges = {{"", 0, false}};  // the base, on the bed
  for (const double slope : {60.0, 45.0, 30.0}) {
    p.push_back(step(p.back(), slope, kBand / std::sin(slope * kDegrees)));
    edges.push_back({"down" + std::to_string(int(slope)), slope, false});
  }
  // The wall's top, then up the 60 and 45 degree slopes by the least band, and the 30 degree one
  // to the top.
  std::vector<std::array<double, 2>> front = {{0, kLeastBand}};
  front.push_back(step(front.back(), 60, kLeastBand));
  front.push_back(step(front.back(), 45, kLeastBand));
  front.push_back(step(front.back(), 30, (kHeight - front.back()[1]) / std::sin(30 * kDegrees)));
  edges.push_back({"top", 0, true});
  for (int i = 3; i >= 1; --i) {
    p.push_back(front[static_cast<std::size_t>(i)]);
    const int slope = i == 3 ? 30 : i == 2 ? 45 : 60;  // the edge down from front[i] to front[i - 1]
    edges.push_back({"up" + std::to_string(slope), double(slope), true});
  }
  p.push_back(front[0]);
  edges.push_back({"wall", 90, true});  // (0, kLeastBand) back to (0, 0)
  const std::size_t n = p.size();
  double depth = 0;
  for (const auto& c : p) depth = std::max(depth, c[0]);
  const double length = kShares * kBlockWidth + 2 * kMarkerBlock;

  // A point of band i (the edge from corner i to i + 1) at x and at t mm from corner i, in slice's
  // frame (centred on x = y = 0, standing on z = 0).
  const auto band_length = [&](std::size_t i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % n];
    return std::hypot(b[0] - a[0], b[1] - a[1]);
  };
  const auto at = [&](std::size_t i, double x, double t) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % n];
    const double len = band_length(i);
    // The band's ends exactly, so that neighbouring bands share their vertices.
    const std::array<double, 2> q = t <= 0 ? a : t >= len ? b : std::array<double, 2>{a[0] + (b[0] - a[0]) * t / len, a[1] + (b[1] - a[1]) * t / len};
    return Point3{x - length / 2, q[0] - depth / 2, q[1]};
  };

  CalibrationObject out;
  ObjWriter obj;
  std::ostringstream mtl;
  const auto grey_material = [&](const std::string& name, double grey) {
    mtl << "newmtl " << name << "\nKd " << obj_number(grey) << " " << obj_number(grey) << " " << obj_number(grey) << "\n\n";
  };
  grey_material("marker_black", 0);
  grey_material("marker_white", 1);
  // A rectangle of band i over [x0, x1] x [t0, t1], wound as the surface's outside wants (corner
  // i to i + 1 first, then along x).
  const auto rectangle = [&](const std::string& material, std::size_t i, double x0, double x1, double t0, double t1) {
    obj.face(material, {obj.vertex(at(i, x0, t0)), obj.vertex(at(i, x0, t1)), obj.vertex(at(i, x1, t1)), obj.vertex(at(i, x1, t0))});
  };

  // A marker block from x0: every band split on the same x lines (one per cell); on each face
  // band a marker, centred, whose cell (r, c) lies at x0 + (1 + c) cells and t0 + r cells from the
  // band's corner i: seen from outside, x runs to the right and t downward (right x down points
  // into the print), as the marker is drawn.
  int next_marker = 0;
  const auto marker_block = [&](double x0) {
    for (std::size_t i = 0; i < n; ++i) {
      const double len = band_length(i);
      if (edges[i].name.empty()) {  // the base: columns only
        for (int c = 0; c < kMarkerCells + 2; ++c) rectangle("marker_white", i, x0 + c * kCell, x0 + (c + 1) * kCell, 0, len);
        continue;
      }
      const int id = next_marker++;
      const MarkerCells cells = marker_cells(id);
      const double t0 = (len - kMarkerCells * kCell) / 2;
      std::vector<double> t_lines = {0};
      for (int r = 0; r <= kMarkerCells; ++r) t_lines.push_back(t0 + r * kCell);
      t_lines.push_back(len);
      // The margin columns: one polygon each between the outer x line (the band's corners only,
      // as the end cap and the next block have) and the marker's edge (every t line), as a fan.
      const double left = x0 + kCell, right = x0 + (kMarkerCells + 1) * kCell;
      for (std::size_t k = 0; k + 1 < t_lines.size(); ++k) {
        obj.face("marker_white", {obj.vertex(at(i, x0, 0)), obj.vertex(at(i, left, t_lines[k + 1])), obj.vertex(at(i, left, t_lines[k]))});
        obj.face("marker_white", {obj.vertex(at(i, x0 + (kMarkerCells + 2) * kCell, len)), obj.vertex(at(i, right, t_lines[k])),
                                  obj.vertex(at(i, right, t_lines[k + 1]))});
      }
      obj.face("marker_white", {obj.vertex(at(i, x0, 0)), obj.vertex(at(i, x0, len)), obj.vertex(at(i, left, len))});
      obj.face("marker_white", {obj.vertex(at(i, x0 + (kMarkerCells + 2) * kCell, len)), obj.vertex(at(i, x0 + (kMarkerCells + 2) * kCell, 0)),
                                obj.vertex(at(i, right, 0))});
      for (int c = 0; c < kMarkerCells; ++c) {
        const double xa = left + c * kCell, xb = xa + kCell;
        rectangle("marker_white", i, xa, xb, 0, t0);
        for (int r = 0; r < kMarkerCells; ++r)
          rectangle(cells.cells[static_cast<std::size_t>(r * cells.side + c)] ? "marker_white" : "marker_black", i, xa, xb,
                    t0 + r * kCell, t0 + (r + 1) * kCell);
        rectangle("marker_white", i, xa, xb, t0 + kMarkerCells * kCell, len);
      }
      out.layout.markers.push_back(
          {id, edges[i].name, {at(i, left, t0), at(i, right, t0), at(i, right, t0 + kMarkerCells * kCell), at(i, left, t0 + kMarkerCells * kCell)}});
    }
  };

  // The end cap at x = 0 (seen from -x: the profile clockwise) and its marker block.
  std::vector<std::size_t> cap;
  for (std::size_t i = n; i-- > 0;) cap.push_back(obj.vertex(at(i, 0, 0)));
  obj.face("marker_white", cap);
  marker_block(0);
  for (int k = 0; k < kShares; ++k) {
    const double share = k / double(kShares - 1);
    char name[16];
    std::snprintf(name, sizeof name, "share_%02d", k * 10);
    // The grey whose lightness is the tone that asks for this share (tone_source lightness).
    grey_material(name, colour::linear_to_srgb(colour::luminance_of_lightness(tone_for_share(model, share))));
    const double xa = kMarkerBlock + k * kBlockWidth, xb = xa + kBlockWidth;
    for (std::size_t i = 0; i < n; ++i) {
      const double len = band_length(i);
      rectangle(name, i, xa, xb, 0, len);
      const ProfileEdge& e = edges[i];
      if (e.name.empty()) continue;
      char id[32];
      std::snprintf(id, sizeof id, "s%02d-%s", k * 10, e.name.c_str());
      // Outward normal of the edge (y, z) -> (dz, -dy) for a counter-clockwise profile.
      const std::size_t j = (i + 1) % n;
      const double dy = p[j][0] - p[i][0], dz = p[j][1] - p[i][1];
      Patch patch{id, e.slope_deg, e.facing_up, share, true, at(i, (xa + xb) / 2, len / 2), {0, dz / len, -dy / len}};
      patch.face = e.name;
      patch.corners = {at(i, xa, 0), at(i, xb, 0), at(i, xb, len), at(i, xa, len)};
      out.layout.patches.push_back(patch);
    }
  }
  marker_block(length - kMarkerBlock);
  cap.clear();
  for (std::size_t i = 0; i < n; ++i) cap.push_back(obj.vertex(at(i, length, 0)));
  obj.face("marker_white", cap);

  std::ostringstream head;
  head << "# hatch3d calibration object: " << kShares << " blocks of " << obj_number(kBlockWidth)
       << " mm, one per white share, between two blocks of ArUco markers (4 x 4 dictionary, ids 0 .. " << next_marker - 1 << ")\n";
  head << "mtllib " << mtl_name << "\n";
  out.obj = obj.text_of(head.str());
  out.mtl = mtl.str();
  out.size_mm = {length, depth, kHeight};
  return out;
}

}  // namespace hatch3d::calibrate
