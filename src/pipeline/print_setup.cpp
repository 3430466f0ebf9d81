// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <string>
#include <utility>

#include "core/error.h"
#include "pipeline/pipeline.h"

namespace hatch3d::pipeline {

PrintSetup print_setup(settings::Settings s) {
  PrintSetup p;
  p.settings = std::move(s);
  p.slicing = slice_options(p.settings);
  p.hatching = hatch_settings(p.settings);
  p.printer = machine(p.settings);
  p.planning = toolpath_settings(p.settings, p.printer);
  p.hatched = p.settings.flag("hatching");
  if (!p.hatched) p.planning.horizontal_hatching = false;
  return p;
}

void check_model_fits(const mesh::TexturedMesh& m, const gcode::Machine& printer, const std::string& path) {
  const auto& [lo, hi] = m.report.bbox_mm;
  const double size[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  if (size[0] > printer.width || size[1] > printer.depth || size[2] > printer.height) {
    auto mm = [](double v) { return std::to_string(static_cast<long>(std::lround(v))); };
    throw InputError(path, "the model (" + mm(size[0]) + " x " + mm(size[1]) + " x " + mm(size[2]) +
                               " mm) is larger than the build volume (" + mm(printer.width) + " x " + mm(printer.depth) +
                               " x " + mm(printer.height) + " mm); try --scale or --unit");
  }
}

}  // namespace hatch3d::pipeline
