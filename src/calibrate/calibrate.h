// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 9, calibration: from what a calibration print's patches measured to the tone curves
// slicing inverts (tone::Calibration).
//
// Input: a layout (each patch's id, the surface it lies on and the white share it asked for) and
// measurements (each patch's L*, from a colorimeter as CSV). Output: one curve per surface (slope
// and facing) of L*/100 against the share, monotone and smoothed, and each patch's residual.
// It knows the tone stage and none after it.
#pragma once
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "hatch/hatch.h"
#include "render/render.h"
#include "tone/tone.h"

namespace hatch3d::calibrate {

struct Patch {
  std::string id;
  double slope_deg = 90;  // 90 a wall, 0 a top
  bool facing_up = true;
  double share = 0;       // the white share asked for, [0, 1]
  // Where it is, when the layout says: its centre (mm) in the frame slice places the object in
  // (centred on x = y = 0, standing on z = 0) and its outward unit normal.
  bool placed = false;
  std::array<double, 3> centre{}, normal{};
  // In a sag sweep's layout (Layout::layer_height_mm > 0), a band: white layers pushed out and
  // black ones in by this much (mm, eq. 1's a, 0 for the first band).
  double amplitude_mm = 0;
};

struct Layout {
  std::vector<Patch> patches;
  // What the sag sweep was printed with, for its fit: the layer height and the filaments' L*/100;
  // 0: the layout of tone patches.
  double layer_height_mm = 0, dark_lightness = 0, light_lightness = 0;
};

// The calibration object: a row of blocks, one per requested share (0, 0.1, .. 1), each of the
// same profile: a front wall, 60, 45 and 30 degree slopes facing up, a top, and at the back 60, 45
// and 30 degree slopes facing down (overhangs), each face band 4 or 5.3 mm tall. Each block's
// faces have one grey (material "share_NN") whose tone, through `model` (the print's tone model
// without calibration), asks for the block's share. As OBJ and MTL text (`mtl_name` the OBJ's
// mtllib) and the layout of its patches, placed.
struct CalibrationObject {
  std::string obj, mtl;
  Layout layout;
  std::array<double, 3> size_mm{};
};
CalibrationObject calibration_object(const tone::ToneMap& model, const std::string& mtl_name);

// The sag sweep of the paper's experiment: a wall 30 x 3 mm, 17 bands of 1 mm from the bed up,
// band k with white layers pushed out and black ones in by k x 0.01 mm (0 .. 0.16), printed with
// the settings sag_sweep_settings gives (eq. 1 alone, with a sag ratio that makes share 1 the
// largest amplitude). Each band's grey is the share that asks for its amplitude; the layout's
// patches are the bands' fronts (amplitude_mm set), with the layer height and the filaments'
// lightness. Measured (L* per band, seen square on from the front), calibrate fit turns it into
// a sag table.
CalibrationObject calibration_sweep(const tone::ToneMap& model, const std::string& mtl_name, double layer_height_mm);
// The "key=value" overrides the sweep is sliced with at `layer_height_mm`: eq. 1 alone
// (hatch_blend=sum, tone_model=paper, no diagonal weight), sag_ratio = 2 x 0.16 mm / h, no sag table.
std::vector<std::string> sag_sweep_settings(double layer_height_mm);

// {"format": "hatch3d-calibration-layout", "version": 1, "patches": [{"id": "...", "slope_deg":
// 90, "facing": "up", "share": 0.5}, ...]} (further members, such as a patch's position, are
// kept for other readers). Throws InputError(path, reason): missing file, bad JSON, duplicate ids,
// values out of range.
Layout read_layout(const std::string& path);
// Placed patches also get "centre_mm" and "normal".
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
  tone::Calibration calibration;  // its sag_table from the sweep's bands, when measured
  std::vector<Residual> residuals;   // per measured patch, in the layout's order
  std::vector<std::string> warnings;  // patches without a measurement, ...
};

// The patches a picture of the print sees: each placed patch seen square on (its normal within
// 14 degrees of the eye's direction: a slope's tone depends on where it is seen from) and not hidden (the print's nearest surface at its
// centre lies within 0.5 mm of it), measured as the mean of `lightness` (L*/100 per pixel: the
// print as seen, Comparison::print_seen) over the pixels within `radius_mm` of its centre, every
// one of them covered by the print. A synthetic measurement of a rendered print, or of a photo
// rectified into such a camera.
std::vector<Measurement> measure_patches(const Layout& layout, const render::Camera& camera, const render::Render& print,
                                         const std::vector<float>& lightness, double radius_mm = 1.0);

// One curve per (slope, facing) of the layout: the patches' lightness against their share,
// duplicates averaged, made non-decreasing by pool-adjacent-violators (least squares), each pooled
// block then one point at its mean share with the curve linear between them. A surface with no
// measurement gets no curve (a warning: it follows the measured ones). Throws InputError(where,
// reason): a measurement of a patch the layout does not have, a surface with one measured share,
// a curve whose lightest is not lighter than its darkest, nothing measured.
Fit fit_calibration(const Layout& layout, const std::vector<Measurement>& measurements, const std::string& where);

// The root mean square of the fit's residuals (L*/100), 0 without any.
double residual_rms(const Fit& fit);

// The text of the setting sag_table for `table` ("z:overhang,..."), as the hatch stage writes it.
std::string sag_table_setting(const std::vector<std::array<double, 2>>& table);

// The fit's JSON: the calibration (tone::calibration_json) with each residual and the RMS per curve.
std::string fit_json(const Fit& fit);

}  // namespace hatch3d::calibrate
