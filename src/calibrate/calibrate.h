// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 9, calibration: from what a calibration print's patches measured to the tone curves
// slicing inverts (tone::Calibration).
//
// Input: a layout (each patch's id, the surface it lies on and the white share it asked for, and
// where the print's markers are) and measurements (each patch's L*: from a photo or scan through
// its markers, from a render, or from a colorimeter as CSV). Output: one curve per surface (slope
// and facing) of L*/100 against the share, monotone and smoothed, and each patch's residual.
// It knows the tone, texture (images) and render (pictures) stages and none after them.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hatch/hatch.h"
#include "render/render.h"
#include "texture/texture.h"
#include "tone/tone.h"

namespace hatch3d::calibrate {

using Point3 = std::array<double, 3>;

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
  // The flat face of the print it lies on ("wall", "up45", ...: markers on the same face give
  // its plane in a photo) and its four corners on it (mm, slice's frame, in order around it);
  // empty face: not given.
  std::string face{};
  std::array<Point3, 4> corners{};
};

// An ArUco marker (4 x 4 dictionary) printed on a face of the calibration print: its four
// corners (mm, slice's frame) in the detector's order (the marker's top left, top right, bottom
// right and bottom left as drawn, seen from outside the print).
struct Marker {
  int id = 0;
  std::string face;
  std::array<Point3, 4> corners{};
};

struct Layout {
  std::vector<Patch> patches;
  std::vector<Marker> markers;  // none in a layout without markers (the sag sweep)
  // What the sag sweep was printed with, for its fit: the layer height and the filaments' L*/100;
  // 0: the layout of tone patches.
  double layer_height_mm = 0, dark_lightness = 0, light_lightness = 0;
};

// The calibration object: a row of blocks of 4 mm, one per requested share (0, 0.1, .. 1), each of
// the same profile: a front wall, 60, 45 and 30 degree slopes facing up, a top, and at the back 60,
// 45 and 30 degree slopes facing down (overhangs), every face band at least 5.2 mm tall; at each
// end a marker block with an ArUco marker (ids 0 .. 15, 4 x 4 dictionary, cells of 0.7 mm) on
// each face. Each share block's faces have one grey (material "share_NN") whose tone, through
// `model` (the print's tone model without calibration), asks for the block's share. As OBJ and
// MTL text (`mtl_name` the OBJ's mtllib) and the layout of its patches and markers, placed.
// Needs the OpenCV plugin (marker_cells); throws InputError without it.
struct CalibrationObject {
  std::string obj, mtl;
  Layout layout;
  std::array<double, 3> size_mm{};
};
CalibrationObject calibration_object(const tone::ToneMap& model, const std::string& mtl_name);

// The sag sweep of the paper's experiment: a wall 30 x 3 mm (with a marker block at each end of its
// front: 41.2 mm in all), 17 bands of 1 mm from the bed up,
// band k with white layers pushed out and black ones in by k x 0.01 mm (0 .. 0.16), printed with
// the settings sag_sweep_settings gives (eq. 1 alone, with a sag ratio that makes share 1 the
// largest amplitude). Each band's grey is the share that asks for its amplitude; the layout's
// patches are the bands' fronts (amplitude_mm set), with the layer height and the filaments'
// lightness, and the two markers (ids 0 and 1). Measured (L* per band, seen square on from the
// front: a photo, preview --measure or a colorimeter), calibrate fit turns it into a sag table.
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

// ArUco markers (4 x 4 dictionary) through the OpenCV plugin, loaded on first use.
struct DetectedMarker {
  int id = 0;
  std::array<std::array<double, 2>, 4> corners{};  // pixels (x right, y down), in Marker's order
};
// The markers in an 8-bit grey picture (width x height, row-major from the top). Throws
// InputError(where, reason) when the plugin cannot be loaded or fails.
std::vector<DetectedMarker> find_markers(const std::vector<std::uint8_t>& grey, int width, int height,
                                         const std::string& where);
// Marker `id` as cells with its black border, side x side (6), row-major from the top, 1 white.
struct MarkerCells {
  int side = 0;
  std::vector<std::uint8_t> cells;
};
MarkerCells marker_cells(int id);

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

// A photo (or scan) of the calibration print, measured: its markers found, each face that has a
// marker rectified by the homography from the face's plane (mm) to the photo (pixels) that its
// markers give (or, with four markers or more on two faces, the camera their corners place), and
// the patches of the one face seen most square on (within 10 degrees, the next at least 7.5
// farther; a scan's face within 20, judged by how unequally its homography stretches the face's
// two directions) averaged over their middle half in each direction (away from the edges, where
// the next block's grey bleeds in).
struct PhotoFace {
  std::string face;
  std::vector<int> markers_found;
  double angle_deg = 90;  // how far from square on
  double px_per_mm = 0;   // at its centre
  bool measured = false;
};
struct PhotoPatch {
  std::string id, face;
  std::array<std::array<double, 2>, 4> region{};  // the pixels averaged, as a quadrilateral
  double lightness = 0;                           // L*/100
};
struct PhotoMeasurement {
  std::vector<DetectedMarker> markers;  // found
  std::vector<PhotoFace> faces;         // with a marker found
  std::vector<PhotoPatch> patches;      // measured
  std::vector<Measurement> measurements;
};
// Throws InputError(where, reason) for what a user must fix: a layout without markers, no marker
// found (or the photo too small or overexposed to find them), a marker that this layout's print
// does not have, markers of a face that do not lie as the layout puts them, a face seen square on
// with one of its markers not found, a face too few pixels across (under 5 per mm), a patch with
// clipped (overexposed) pixels, no face seen square on.
PhotoMeasurement measure_photo(const Layout& layout, const texture::Photo& photo, const std::string& where);

// The photo in grey with what was measured drawn over it: each marker found (green), each face
// measured (its name) and each patch's averaged region (orange), at most 1600 pixels wide.
render::Image measured_photo_picture(const texture::Photo& photo, const PhotoMeasurement& measured);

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
