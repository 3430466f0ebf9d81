// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 9, calibration: from what a calibration print's patches measured to the tone curves
// slicing inverts (tone::Calibration).
//
// Input: a layout (each patch's id, the surface it lies on and the white share it asked for) and
// measurements (each patch's L*, from a colorimeter as CSV). Output: one curve per surface (slope
// and facing) of L*/100 against the share, monotone and smoothed, and each patch's residual.
// It knows the tone stage and none after it.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "tone/tone.h"

namespace hatch3d::calibrate {

struct Patch {
  std::string id;
  double slope_deg = 90;  // 90 a wall, 0 a top
  bool facing_up = true;
  double share = 0;       // the white share asked for, [0, 1]
};

struct Layout {
  std::vector<Patch> patches;
};

// {"format": "hatch3d-calibration-layout", "version": 1, "patches": [{"id": "...", "slope_deg":
// 90, "facing": "up", "share": 0.5}, ...]} (further members, such as a patch's position, are
// kept for other readers). Throws InputError(path, reason): missing file, bad JSON, duplicate ids,
// values out of range.
Layout read_layout(const std::string& path);
std::string layout_json(const Layout& layout);

struct Measurement {
  std::string id;
  double lightness = 0;  // L*/100
};

// CSV lines "id,L*" (L* 0..100), a header line allowed, '#' comments and blank lines skipped.
// Throws InputError(path, "line N: reason").
std::vector<Measurement> read_measurements(const std::string& path);

struct Residual {
  std::string id;
  double measured = 0, fitted = 0;  // L*/100
};

struct Fit {
  tone::Calibration calibration;
  std::vector<Residual> residuals;   // per measured patch, in the layout's order
  std::vector<std::string> warnings;  // patches without a measurement, ...
};

// One curve per (slope, facing) of the layout: the patches' lightness against their share,
// duplicates averaged, made non-decreasing by pool-adjacent-violators (least squares), each pooled
// block then one point at its mean share with the curve linear between them. Throws InputError(where, reason): a
// measurement of a patch the layout does not have, a surface with fewer than two measured shares,
// a curve whose lightest is not lighter than its darkest.
Fit fit_calibration(const Layout& layout, const std::vector<Measurement>& measurements, const std::string& where);

// The fit's JSON: the calibration (tone::calibration_json) with each residual and the RMS per curve.
std::string fit_json(const Fit& fit);

}  // namespace hatch3d::calibrate
