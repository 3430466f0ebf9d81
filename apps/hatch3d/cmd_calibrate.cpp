// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d calibrate fit --layout L.json --measurements M.csv -o tone.json: the measured patches
// of a calibration print into the tone curves `slice --calibration tone.json` inverts.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "apps/hatch3d/commands.h"
#include "calibrate/calibrate.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/setting_table.h"

namespace hatch3d::cli {
namespace {

struct FitOptions {
  std::string layout, measurements, output;
  bool quiet = false;
};

int run_fit(const FitOptions& o) {
  check_can_write(o.output);
  const calibrate::Layout layout = calibrate::read_layout(o.layout);
  const std::vector<calibrate::Measurement> measured = calibrate::read_measurements(o.measurements);
  const calibrate::Fit fit = calibrate::fit_calibration(layout, measured, o.measurements);
  write_file_atomically(o.output, [&](std::ostream& out) { out << calibrate::fit_json(fit); });
  if (!o.quiet) {
    for (const std::string& w : fit.warnings) std::cerr << "warning: " << o.measurements << ": " << w << "\n";
    double sum2 = 0;
    for (const calibrate::Residual& r : fit.residuals) sum2 += (r.measured - r.fitted) * (r.measured - r.fitted);
    const double rms = fit.residuals.empty() ? 0 : std::sqrt(sum2 / static_cast<double>(fit.residuals.size()));
    std::cerr << o.output << ": " << fit.calibration.curves.size() << " curves from " << fit.residuals.size()
              << " measurements, residual " << settings::format_number(std::round(1000 * rms) / 10) << " L* (RMS)\n";
  }
  return 0;
}

}  // namespace

Command add_calibrate_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("calibrate", "Tone calibration: fit the curves of what a printer really shows");
  sub->require_subcommand(1);
  auto o = std::make_shared<FitOptions>();
  CLI::App* fit = sub->add_subcommand("fit", "Fit tone curves from a calibration print's measured patches");
  fit->add_option("--layout", o->layout, "The print's layout (JSON): each patch's id, surface and requested white share")
      ->required();
  fit->add_option("--measurements", o->measurements, "CSV of id,L* per patch (L* 0..100, e.g. from a colorimeter)")->required();
  fit->add_option("-o,--output", o->output, "The calibration to write (tone.json): give it to slice with --calibration")
      ->required();
  fit->add_flag("-q,--quiet", o->quiet, "Print no warnings or summary");
  fit->footer(
      "Each surface of the layout (walls, tops, each slope facing up or down) gets one curve of L* against the requested "
      "share, made non-decreasing (least squares) and smoothed; the file also holds each patch's residual. `hatch3d slice "
      "--calibration tone.json` then asks each surface for the share its curve says shows the target.");
  return {sub, [o, fit]() -> int {
            if (!fit->parsed()) return 0;
            return run_reporting_errors_for(o->measurements, [&]() { return run_fit(*o); });
          }};
}

}  // namespace hatch3d::cli
