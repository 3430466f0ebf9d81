// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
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

std::vector<std::string> size_warnings(const mesh::TexturedMesh& m, const PrintSetup& setup) {
  std::vector<std::string> out;
  const auto& [lo, hi] = m.report.bbox_mm;
  const double height = hi[2] - lo[2], wide = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  const double layer = setup.slicing.layer_height, line = setup.planning.line_width;
  const auto mm = [](double v) { return settings::format_number(std::round(v * 1000) / 1000); };
  if (height < 3 * layer) {
    out.push_back("the model is only " + mm(height) + " mm tall, under three " + mm(layer) +
                  " mm layers: check --unit and --scale, or give its size with --fit or --height");
  }
  if (wide < 3 * line) {
    out.push_back("the model is only " + mm(wide) + " mm across, under three " + mm(line) +
                  " mm lines: check --unit and --scale, or give its size with --fit or --height");
  }
  return out;
}

}  // namespace hatch3d::pipeline
