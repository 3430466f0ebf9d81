// SPDX-License-Identifier: GPL-3.0-or-later
// The --profile / --set options every printing command shares, and the print's settings read
// from them with the mesh's and the slicing's own options on top.
#pragma once
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/hatch3d/mesh_options.h"
#include "apps/hatch3d/slice_options.h"
#include "pipeline/pipeline.h"
#include "settings/settings.h"

namespace hatch3d::cli {

struct SettingsOptions {
  std::string profile;                 // a file, or the name of a shipped profile
  std::vector<std::string> overrides;  // "key=value", applied in order after the profile
};

// --profile FILE|NAME and --set key=value (repeatable).
void add_settings_options(CLI::App& command, SettingsOptions& options);
// The defaults, then the profile, then the overrides. Throws InputError.
settings::Settings read_settings(const SettingsOptions& options);

// The settings from the options (the profile, --set, then the mesh's tone options, the slicing
// flags and --no-hatching, each recorded where it was given), read into each stage's settings.
// Throws InputError naming the setting.
pipeline::PrintSetup print_setup(const SettingsOptions& options, const MeshOptions& mesh_options,
                                 const SliceCliOptions& slicing, bool no_hatching);

}  // namespace hatch3d::cli
