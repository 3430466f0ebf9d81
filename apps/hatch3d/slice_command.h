// SPDX-License-Identifier: GPL-3.0-or-later
// The slice command's work, for the commands that print an object of their own (calibrate print).
#pragma once
#include <string>
#include <vector>

#include "apps/hatch3d/mesh_options.h"
#include "apps/hatch3d/settings_options.h"
#include "apps/hatch3d/slice_options.h"

namespace hatch3d::cli {

struct SliceCommandOptions {
  std::string output;
  std::string report;
  SettingsOptions settings;
  SliceCliOptions slicing;
  bool no_hatching = false;
  bool timings = false;
};

// Loads, arranges, slices, hatches, plans and writes `parts` as `hatch3d slice` does; returns 0.
// Throws InputError.
int run_slice(const std::vector<MeshOptions>& parts, const SliceCommandOptions& options);

}  // namespace hatch3d::cli
