// SPDX-License-Identifier: GPL-3.0-or-later
// The --profile / --set options every printing command shares, and the print's settings read
// from them with the mesh's and the slicing's own options on top.
#pragma once
#include <optional>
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
  std::optional<int> black_extruder;   // --black-extruder N: N holds the darker filament
  std::optional<std::string> calibration;  // --calibration tone.json: the setting calibration
};

// --profile FILE|NAME, --set key=value (repeatable) and --black-extruder N.
void add_settings_options(CLI::App& command, SettingsOptions& options);

// Command-line options that are settings are declared by the setting's key alone: the option's
// name is the key with '-' for '_' (layer_height: --layer-height) and its help is the setting's
// meaning, accepted values and default from its stage's table, so the help cannot disagree with
// `hatch3d settings`, a profile or the check of the value.
std::string option_name(const std::string& key);
std::string setting_help(const std::string& key);        // throws std::logic_error for an unknown key
std::string setting_value_name(const std::string& key);  // NUMBER, NUMBER|auto, WORD, ...: the help's placeholder
template <class T>
CLI::Option* add_setting_option(CLI::App& command, const std::string& key, T& storage) {
  return command.add_option(option_name(key), storage, setting_help(key))->type_name(setting_value_name(key));
}
// A given option's value into `settings` as --set would put it (over the profile and --set), an
// error naming the option as typed.
void apply_setting_option(settings::Settings& settings, const std::string& key, const std::optional<std::string>& value);
// The defaults, then the profile, then the overrides, then --black-extruder. Throws InputError.
settings::Settings read_settings(const SettingsOptions& options);

// The settings from the options (the profile, --set, then the mesh's tone options, the slicing
// flags and --no-hatching, each recorded where it was given), read into each stage's settings.
// Throws InputError naming the setting.
pipeline::PrintSetup print_setup(const SettingsOptions& options, const MeshOptions& mesh_options,
                                 const SliceCliOptions& slicing, bool no_hatching);

}  // namespace hatch3d::cli
