// SPDX-License-Identifier: GPL-3.0-or-later
// The sag sweep: one wall whose bands push the layers apart by 0.01 mm more each, as in the
// paper's experiment (its §6: amplitudes at 0.01 mm intervals), so that a measurement of each
// band says how far a bead overhanging the one below by that much sags; an ArUco marker at each
// end of its front, so that a photo of the front is rectified by them.
#include <algorithm>
#include <cmath>
#include <cstdio>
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

constexpr int kBands = 17;              // amplitudes 0, 0.01 .. 0.16 mm
constexpr double kStep = 0.01;          // mm
constexpr double kLargest = kStep * (kBands - 1);
constexpr double kWidth = 30, kDepth = 3, kBandHeight = 1;  // mm
// A marker at each end of the front, as on the tone patches' object (internal/marker_geometry.h).
constexpr double kCell = detail::kMarkerCell;
using detail::kMarkerBlock;
using detail::kMarkerCells;

using detail::obj_number;
using detail::ObjWriter;

}  // namespace

std::vector<std::string> sag_sweep_settings(double h) {
  // Eq. 1 with f(z) = A z: a = A h |2L - 1| / 2, so A = 2 x 0.16 / h makes share 1 the largest
  // amplitude and share 1/2 + a / (A h) amplitude a. The paper's tone model (share = tone) and the
  // sum blend apply eq. 1 as written; a wall has no diagonal term.
  return {"hatch_blend=sum", "tone_model=paper", "diagonal_weight=0", "sag_table=",
          "sag_ratio=" + settings::format_number(2 * kLargest / h)};
}

CalibrationObject calibration_sweep(const tone::ToneMap& model, const std::string& mtl_name, double h) {
  CalibrationObject out;
  ObjWriter obj;
  std::ostringstream mtl;
  out.layout.layer_height_mm = h;
  out.layout.dark_lightness = model.dark_lightness();
  out.layout.light_lightness = model.light_lightness();
  const auto grey_material = [&](const std::string& name, double lightness) {
    // The paper's model reads the tone as the share (tone_source lightness: the grey's L*/100).
    const double grey = colour::linear_to_srgb(colour::luminance_of_lightness(lightness));
    mtl << "newmtl " << name << "\nKd " << obj_number(grey) << " " << obj_number(grey) << " " << obj_number(grey) << "\n\n";
  };
  grey_material("marker_black", 0);
  grey_material("marker_white", 1);
  // The box is split on one grid of x lines (the bands' ends, each marker block's cells) and z
  // lines (the bands' edges, the markers' rows): every face a rectangle of the grid, so no edge
  // ends inside another's.
  const double length = kWidth + 2 * kMarkerBlock, y0 = -kDepth / 2, y1 = kDepth / 2;
  const double marker_z0 = (kBands * kBandHeight - kMarkerCells * kCell) / 2;
  std::vector<double> xs, zs;
  for (int c = 0; c <= kMarkerCells + 2; ++c) xs.push_back(-length / 2 + c * kCell), xs.push_back(kWidth / 2 + c * kCell);
  for (int k = 0; k <= kBands; ++k) zs.push_back(k * kBandHeight);
  for (int r = 0; r <= kMarkerCells; ++r) zs.push_back(marker_z0 + r * kCell);
  const auto sorted = [](std::vector<double>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }), v.end());
  };
  sorted(xs);
  sorted(zs);
  std::vector<MarkerCells> cells = {marker_cells(0), marker_cells(1)};
  // The material of the front at (x, z): a band's grey between the marker blocks, else white
  // with the marker's black cells.
  const auto front_material = [&](double x, double z) -> std::string {
    if (std::abs(x) < kWidth / 2) {
      char name[32];
      std::snprintf(name, sizeof name, "band_%02d", std::min(kBands - 1, static_cast<int>(std::floor(z / kBandHeight))));
      return name;
    }
    const int m = x < 0 ? 0 : 1;
    const double left = (m == 0 ? -length / 2 : kWidth / 2) + kCell;
    const int c = static_cast<int>(std::floor((x - left) / kCell)), r = static_cast<int>(std::floor((marker_z0 + kMarkerCells * kCell - z) / kCell));
    if (c < 0 || c >= kMarkerCells || r < 0 || r >= kMarkerCells) return "marker_white";
    return cells[static_cast<std::size_t>(m)].cells[static_cast<std::size_t>(r * kMarkerCells + c)] ? "marker_white" : "marker_black";
  };
  for (int k = 0; k < kBands; ++k) {
    const double amplitude = k * kStep, share = 0.5 + amplitude / (2 * kLargest);
    char name[16];
    std::snprintf(name, sizeof name, "band_%02d", k);
    grey_material(name, share);
    char id[16];
    std::snprintf(id, sizeof id, "a%02d", k);
    Patch p{id, 90, true, share, true, {0, y0, (k + 0.5) * kBandHeight}, {0, -1, 0}};
    p.amplitude_mm = amplitude;
    p.face = "front";
    p.corners = {{{-kWidth / 2, y0, (k + 1) * kBandHeight}, {kWidth / 2, y0, (k + 1) * kBandHeight}, {kWidth / 2, y0, k * kBandHeight},
                  {-kWidth / 2, y0, k * kBandHeight}}};
    out.layout.patches.push_back(p);
  }
  // The front (y = y0, seen from -y: x right, z up) and the back (the bands' greys, white at
  // the ends), quads wound outward.
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    for (std::size_t j = 0; j + 1 < zs.size(); ++j) {
      const double xa = xs[i], xb = xs[i + 1], za = zs[j], zb = zs[j + 1];
      const double xm = (xa + xb) / 2, zm = (za + zb) / 2;
      obj.face(front_material(xm, zm), {obj.vertex({xa, y0, za}), obj.vertex({xb, y0, za}), obj.vertex({xb, y0, zb}), obj.vertex({xa, y0, zb})});
      const std::string back = std::abs(xm) < kWidth / 2 ? front_material(xm, zm) : "marker_white";
      obj.face(back, {obj.vertex({xa, y1, za}), obj.vertex({xa, y1, zb}), obj.vertex({xb, y1, zb}), obj.vertex({xb, y1, za})});
    }
    // Bottom and top.
    obj.face("marker_white", {obj.vertex({xs[i], y0, 0}), obj.vertex({xs[i], y1, 0}), obj.vertex({xs[i + 1], y1, 0}), obj.vertex({xs[i + 1], y0, 0})});
    const double top = zs.back();
    obj.face("marker_white", {obj.vertex({xs[i], y0, top}), obj.vertex({xs[i + 1], y0, top}), obj.vertex({xs[i + 1], y1, top}), obj.vertex({xs[i], y1, top})});
  }
  // The ends.
  for (std::size_t j = 0; j + 1 < zs.size(); ++j) {
    const double xl = xs.front(), xr = xs.back(), za = zs[j], zb = zs[j + 1];
    obj.face("marker_white", {obj.vertex({xl, y0, za}), obj.vertex({xl, y0, zb}), obj.vertex({xl, y1, zb}), obj.vertex({xl, y1, za})});
    obj.face("marker_white", {obj.vertex({xr, y0, za}), obj.vertex({xr, y1, za}), obj.vertex({xr, y1, zb}), obj.vertex({xr, y0, zb})});
  }
  // The markers, drawn as seen from the front: x to the right, z downward from the top row.
  for (int m = 0; m < 2; ++m) {
    const double left = (m == 0 ? -length / 2 : kWidth / 2) + kCell, right = left + kMarkerCells * kCell;
    const double top = marker_z0 + kMarkerCells * kCell;
    out.layout.markers.push_back({m, "front", {{{left, y0, top}, {right, y0, top}, {right, y0, marker_z0}, {left, y0, marker_z0}}}});
  }
  std::ostringstream head;
  head << "# hatch3d sag sweep: " << kBands << " bands of " << obj_number(kBandHeight)
       << " mm, amplitude 0.01 mm more each, between two ArUco markers (4 x 4 dictionary, ids 0 and 1)\n";
  head << "mtllib " << mtl_name << "\n";
  out.obj = obj.text_of(head.str());
  out.mtl = mtl.str();
  out.size_mm = {length, kDepth, kBands * kBandHeight};
  return out;
}

}  // namespace hatch3d::calibrate
