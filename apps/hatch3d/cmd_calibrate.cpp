// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d calibrate print -o calib.gcode [--sag-sweep]: the calibration object (or the sag sweep),
// its OBJ + MTL and layout; hatch3d calibrate fit --layout L.json --measurements M.csv -o
// tone.json: the measured patches into the tone curves (or the sag table) that `slice
// --calibration tone.json` uses.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "apps/hatch3d/commands.h"
#include "apps/hatch3d/mesh_options.h"
#include "apps/hatch3d/settings_options.h"
#include "apps/hatch3d/slice_command.h"
#include "calibrate/calibrate.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/setting_table.h"
#include "pipeline/pipeline.h"
#include "render/render.h"
#include "texture/texture.h"
#include "tone/tone.h"

namespace hatch3d::cli {
namespace {

struct FitOptions {
  std::string layout, output;
  std::vector<std::string> measurements;  // one CSV or several (a photo or a colorimeter session each)
  std::vector<std::string> photos;        // photos or scans of the print, each measured by its markers
  bool quiet = false;
};

// Where the picture of what a photo measured goes: beside the result, OUT.PHOTO.png (the
// photo's name without its extension; a second photo of the same name gets -2, ...).
std::vector<std::string> measured_picture_paths(const FitOptions& o) {
  std::filesystem::path base(o.output);
  base.replace_extension();
  std::vector<std::string> paths;
  for (const std::string& photo : o.photos) {
    const std::string stem = std::filesystem::path(photo).stem().string();
    std::string path = base.string() + "." + stem + ".png";
    for (int k = 2; std::find(paths.begin(), paths.end(), path) != paths.end(); ++k)
      path = base.string() + "." + stem + "-" + std::to_string(k) + ".png";
    paths.push_back(path);
  }
  return paths;
}

std::string one_decimal(double v) { return settings::format_number(std::round(10 * v) / 10); }

int run_fit(const FitOptions& o) {
  if (o.measurements.empty() && o.photos.empty())
    throw InputError(o.layout, "nothing to fit: give --photo (a photo or scan of the print) or --measurements (a CSV of id,L*)");
  check_can_write(o.output);
  const std::vector<std::string> pictures = measured_picture_paths(o);
  for (const std::string& picture : pictures) check_can_write(picture);
  const calibrate::Layout layout = calibrate::read_layout(o.layout);
  std::vector<calibrate::Measurement> measured;
  for (const std::string& csv : o.measurements) {
    const std::vector<calibrate::Measurement> more = calibrate::read_measurements(csv);
    measured.insert(measured.end(), more.begin(), more.end());
  }
  std::vector<std::string> summary;
  std::vector<render::Image> images;
  for (std::size_t k = 0; k < o.photos.size(); ++k) {
    const texture::Photo photo = texture::load_photo(o.photos[k]);
    const calibrate::PhotoMeasurement seen = calibrate::measure_photo(layout, photo, o.photos[k]);
    measured.insert(measured.end(), seen.measurements.begin(), seen.measurements.end());
    images.push_back(calibrate::measured_photo_picture(photo, seen));
    std::string faces;
    for (const calibrate::PhotoFace& f : seen.faces)
      if (f.measured) faces += (faces.empty() ? "" : ", ") + f.face + " (" + one_decimal(f.angle_deg) + " deg, " + one_decimal(f.px_per_mm) + " px/mm)";
    summary.push_back(o.photos[k] + ": " + std::to_string(seen.measurements.size()) + " patches on " + faces + " by " +
                      std::to_string(seen.markers.size()) + " markers; what was measured: " + pictures[k]);
  }
  std::string where;  // the measurements, for messages
  for (const std::string& csv : o.measurements) where += (where.empty() ? "" : ", ") + csv;
  for (const std::string& photo : o.photos) where += (where.empty() ? "" : ", ") + photo;
  const calibrate::Fit fit = calibrate::fit_calibration(layout, measured, where);
  // Everything or nothing: a picture that cannot be written takes the result with it.
  std::vector<std::string> written;
  try {
    write_file_atomically(o.output, [&](std::ostream& out) { out << calibrate::fit_json(fit); });
    written.push_back(o.output);
    for (std::size_t k = 0; k < images.size(); ++k) {
      render::write_png(pictures[k], images[k]);
      written.push_back(pictures[k]);
    }
  } catch (...) {
    for (const std::string& path : written) {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
    throw;
  }
  if (!o.quiet) {
    for (const std::string& w : fit.warnings) std::cerr << "warning: " << where << ": " << w << "\n";
    for (const std::string& line : summary) std::cerr << line << "\n";
    if (!fit.calibration.sag_table.empty()) {
      std::cerr << o.output << ": a sag table of " << fit.calibration.sag_table.size()
                << " rows (slice --calibration uses it; or set it in a profile: sag_table="
                << calibrate::sag_table_setting(fit.calibration.sag_table) << ")\n";
    } else {
      std::cerr << o.output << ": " << fit.calibration.curves.size() << " curves from " << fit.residuals.size()
                << " measurements, residual " << settings::format_number(std::round(1000 * calibrate::residual_rms(fit)) / 10)
                << " L* (RMS)\n";
    }
  }
  return 0;
}

struct PrintOptions {
  SliceCommandOptions slice;
  std::string layout;  // default: OUT with .layout.json for .gcode
  bool sag_sweep = false;
  bool quiet = false;
};

// Removes the files it names unless told the work succeeded.
struct RemoveUnlessKept {
  std::vector<std::string> paths;
  bool keep = false;
  ~RemoveUnlessKept() {
    if (keep) return;
    std::error_code ec;
    for (const std::string& p : paths) std::filesystem::remove(p, ec);
  }
};

constexpr double kMarkerLayerLimit = 0.1;  // mm

int run_print(PrintOptions o) {
  namespace fs = std::filesystem;
  const fs::path out(o.slice.output);
  if (o.slice.output.empty()) throw InputError("-o", "an output G-code file is required");
  const fs::path stem = out.parent_path() / out.stem();
  const std::string obj = stem.string() + ".obj", mtl = stem.string() + ".mtl";
  const std::string layout = o.layout.empty() ? stem.string() + ".layout.json" : o.layout;
  for (const std::string& p : {o.slice.output, obj, layout}) check_can_write(p);
  // The object asks for shares through the print's own tone model, never through a calibration's
  // curves (the print measures what the model gets wrong), with tones read as lightness; a
  // calibration's measured sag (the sag sweep's) stays, as the setting sag_table.
  {
    const settings::Settings given = read_settings(o.slice.settings);
    if (!given.origins().count("sag_table")) {
      const tone::Calibration c = pipeline::calibration(given);
      if (!c.sag_table.empty()) o.slice.settings.overrides.push_back("sag_table=" + calibrate::sag_table_setting(c.sag_table));
    }
  }
  o.slice.settings.overrides.push_back("calibration=");
  o.slice.settings.calibration.reset();  // --calibration is applied after --set
  MeshOptions mesh;
  mesh.path = obj;
  mesh.tone_source = "lightness";
  mesh.quiet = o.quiet;
  settings::Settings s = read_settings(o.slice.settings);
  apply_tone_options(mesh, s);
  const double h = s.number("layer_height");
  if (o.sag_sweep) {
    // Eq. 1 alone, its amplitude up to 0.16 mm: after the user's settings, so they cannot undo it.
    for (const std::string& setting : calibrate::sag_sweep_settings(h)) o.slice.settings.overrides.push_back(setting);
    s = read_settings(o.slice.settings);
    apply_tone_options(mesh, s);
  }
  const tone::ToneMap model(pipeline::tone_settings(s, texture::ToneSource::lightness));
  const std::string mtl_name = fs::path(mtl).filename().string();
  const calibrate::CalibrationObject object =
      o.sag_sweep ? calibrate::calibration_sweep(model, mtl_name, h) : calibrate::calibration_object(model, mtl_name);
  RemoveUnlessKept written{{obj, mtl}};
  write_file_atomically(mtl, [&](std::ostream& f) { f << object.mtl; });
  write_file_atomically(obj, [&](std::ostream& f) { f << object.obj; });
  run_slice({mesh}, o.slice);
  written.paths.push_back(o.slice.output);  // a print without its layout cannot be fitted
  if (!o.slice.report.empty()) written.paths.push_back(o.slice.report);
  write_file_atomically(layout, [&](std::ostream& f) { f << calibrate::layout_json(object.layout); });
  written.keep = true;
  if (!o.quiet) {
    std::cerr << layout << ": " << object.layout.patches.size() << " patches on a " << settings::format_number(object.size_mm[0])
              << " x " << settings::format_number(std::round(object.size_mm[1] * 10) / 10) << " x "
              << settings::format_number(std::round(object.size_mm[2] * 10) / 10) << " mm object (" << obj << ")\n";
    // A marker's 0.7 mm cells are 3.5 black-and-white layer pairs at 0.1 mm; at thicker layers
    // the synthetic round trip finds too few markers, or misreads them (scripts/calibration-demo).
    if (!o.sag_sweep && h > kMarkerLayerLimit)
      std::cerr << "warning: " << o.slice.output << ": the markers are drawn for layers of " << kMarkerLayerLimit
                << " mm or less; at " << settings::format_number(h)
                << " mm a photo may not find them (calibrate fit says so): then measure the patches with a colorimeter\n";
  }
  return 0;
}

}  // namespace

Command add_calibrate_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("calibrate", "Tone calibration: print the calibration object (calibrate print), fit what the printer really shows (calibrate fit)");
  sub->require_subcommand(1);
  auto o = std::make_shared<FitOptions>();
  CLI::App* fit = sub->add_subcommand("fit", "Fit tone curves from a calibration print's measured patches");
  fit->add_option("--layout", o->layout, "The print's layout (JSON): each patch's id, surface and requested white share")
      ->required();
  fit->add_option("--measurements", o->measurements,
                  "CSV of id,L* per patch (L* 0..100, e.g. from a colorimeter, or preview --measure); several are read "
                  "together (a patch measured twice is averaged)");
  fit->add_option("--photo", o->photos,
                  "A photo or scan of the print (PNG, JPEG, or any format OpenImageIO reads; sRGB unless the file says "
                  "linear), the face to be measured seen square on (within 10 degrees; a scan of one face, within 20, with "
                  "both its markers); several are read together. Beside the result OUT.PHOTO.png shows what was measured");
  fit->add_option("-o,--output", o->output, "The calibration to write (tone.json): give it to slice with --calibration")
      ->required();
  fit->add_flag("-q,--quiet", o->quiet, "Print no warnings or summary");
  fit->footer(
      "Give --photo, --measurements or both. "
      "Each surface of the layout (walls, tops, each slope facing up or down) gets one curve of L* against the requested "
      "share, made non-decreasing (least squares) and smoothed; the file also holds each patch's residual. `hatch3d slice "
      "--calibration tone.json` then asks each surface for the share its curve says shows the target.");
  auto p = std::make_shared<PrintOptions>();
  CLI::App* print = sub->add_subcommand("print", "Write the calibration print: G-code, its object (OBJ + MTL) and the layout of its patches");
  print->add_option("-o,--output", p->slice.output, "Output G-code file; OUT.obj, OUT.mtl and OUT.layout.json go beside it")
      ->required();
  print->add_option("--layout", p->layout, "The layout file (default: OUT.layout.json)");
  print->add_option("--report", p->slice.report, "Also write slice's JSON report");
  print->add_flag("--sag-sweep", p->sag_sweep,
                  "Print the sag sweep instead: a wall of 17 bands whose layers are pushed apart by 0, 0.01 .. 0.16 mm "
                  "(eq. 1 alone), a marker at each end of its front; photographed (or measured) from the front and fitted, it "
                  "gives the sag table slicing then uses");
  add_settings_options(*print, p->slice.settings);
  print->add_flag("-q,--quiet", p->quiet, "Print no warnings or progress");
  print->footer(
      "The object: 11 blocks of 4 mm, one per white share 0, 0.1 .. 1, each with a front wall, 60, 45 and 30 degree slopes "
      "facing up, a top, and 60, 45 and 30 degree overhangs at the back: 88 patches, between two blocks with an ArUco marker "
      "on each face. Photograph each face square on (calibrate fit --photo), or measure each patch's L* with a colorimeter "
      "into a CSV of id,L* (--measurements), and run calibrate fit with the layout.");
  return {sub, [o, fit, p, print]() -> int {
            if (print->parsed()) return run_reporting_errors_for(p->slice.output, [&]() { return run_print(*p); });
            if (!fit->parsed()) return 0;
            return run_reporting_errors_for(!o->photos.empty() ? o->photos.front() : o->measurements.empty() ? o->layout : o->measurements.front(),
                                            [&]() { return run_fit(*o); });
          }};
}

}  // namespace hatch3d::cli
