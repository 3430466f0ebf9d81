// SPDX-License-Identifier: GPL-3.0-or-later
// The calibration print's patches against their targets, for the round-trip tests.
#pragma once
#include <cmath>
#include <map>
#include <string>

#include "calibrate/calibrate.h"
#include "core/colour.h"
#include "tone/tone.h"

namespace hatch3d::test {

// The mean |L* - target| (L*/100) of the patches measured in `csv`, each patch's target the
// lightness of its tone in these filaments (its grey asked the tone model for its share, so the
// target is Murray-Davies of that share); 1 unless all `expected` patches were measured.
inline double mean_patch_error(const std::string& layout_path, const std::string& csv, std::size_t expected) {
  const calibrate::Layout layout = calibrate::read_layout(layout_path);
  const tone::ToneMap model{tone::ToneSettings{}};
  std::map<std::string, double> target;
  for (const auto& p : layout.patches) target[p.id] = colour::lightness_of_luminance(model.luminance_of_share(p.share));
  double sum = 0;
  std::size_t n = 0;
  for (const auto& m : calibrate::read_measurements(csv)) sum += std::abs(m.lightness - target.at(m.id)), ++n;
  return n == expected ? sum / static_cast<double>(n) : 1.0;
}

}  // namespace hatch3d::test
