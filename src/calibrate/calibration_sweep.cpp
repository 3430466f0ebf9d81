// SPDX-License-Identifier: GPL-3.0-or-later
// The sag sweep: one wall whose bands push the layers apart by 0.01 mm more each, as in the
// paper's experiment (its §6: amplitudes at 0.01 mm intervals), so that a measurement of each
// band says how far a bead overhanging the one below by that much sags.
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

constexpr int kBands = 17;              // amplitudes 0, 0.01 .. 0.16 mm
constexpr double kStep = 0.01;          // mm
constexpr double kLargest = kStep * (kBands - 1);
constexpr double kWidth = 30, kDepth = 3, kBandHeight = 1;  // mm

std::string text(double v) { return settings::format_number(std::round(v * 1e6) / 1e6); }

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
  std::ostringstream obj, mtl;
  obj << "# hatch3d sag sweep: " << kBands << " bands of " << text(kBandHeight) << " mm, amplitude 0.01 mm more each\n";
  obj << "mtllib " << mtl_name << "\n";
  // Corners of the wall's cross-section (x, y), counter-clockwise seen from above; each band is
  // the prism between z = k and k + 1 (the bands share their rings of vertices).
  const double x0 = -kWidth / 2, x1 = kWidth / 2, y0 = -kDepth / 2, y1 = kDepth / 2;
  const double ring[4][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  for (int k = 0; k <= kBands; ++k)
    for (const auto& c : ring) obj << "v " << text(c[0]) << " " << text(c[1]) << " " << text(k * kBandHeight) << "\n";
  const auto v = [](int k, int i) { return 4 * k + i + 1; };
  out.layout.layer_height_mm = h;
  out.layout.dark_lightness = model.dark_lightness();
  out.layout.light_lightness = model.light_lightness();
  obj << "usemtl band_00\nf " << v(0, 3) << " " << v(0, 2) << " " << v(0, 1) << " " << v(0, 0) << "\n";  // bottom
  for (int k = 0; k < kBands; ++k) {
    const double amplitude = k * kStep, share = 0.5 + amplitude / (2 * kLargest);
    char name[16];
    std::snprintf(name, sizeof name, "band_%02d", k);
    // The paper's model reads the tone as the share (tone_source lightness: the grey's L*/100).
    const double grey = colour::linear_to_srgb(colour::luminance_of_lightness(share));
    mtl << "newmtl " << name << "\nKd " << text(grey) << " " << text(grey) << " " << text(grey) << "\n\n";
    if (k > 0) obj << "usemtl " << name << "\n";
    for (int i = 0; i < 4; ++i) {
      const int j = (i + 1) % 4;
      obj << "f " << v(k, i) << " " << v(k, j) << " " << v(k + 1, j) << " " << v(k + 1, i) << "\n";
    }
    char id[16];
    std::snprintf(id, sizeof id, "a%02d", k);
    Patch p{id, 90, true, share, true, {0, y0, (k + 0.5) * kBandHeight}, {0, -1, 0}};
    p.amplitude_mm = amplitude;
    out.layout.patches.push_back(p);
  }
  obj << "f " << v(kBands, 0) << " " << v(kBands, 1) << " " << v(kBands, 2) << " " << v(kBands, 3) << "\n";  // top
  out.obj = obj.str();
  out.mtl = mtl.str();
  out.size_mm = {kWidth, kDepth, kBands * kBandHeight};
  return out;
}

}  // namespace hatch3d::calibrate
