// SPDX-License-Identifier: GPL-3.0-or-later
// From settings::Settings to each stage's own settings struct, with the checks that involve
// more than one setting; and the --profile / --set options every printing command shares.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gcode/gcode.h"
#include "hatch/hatch.h"
#include "settings/settings.h"
#include "slice/slice.h"
#include "texture/texture.h"
#include "tone/tone.h"
#include "toolpath/toolpath.h"

namespace hatch3d::cli {

struct SettingsOptions {
  std::string profile;                 // a file, or the name of a shipped profile
  std::vector<std::string> overrides;  // "key=value", applied in order after the profile
};

// --profile FILE|NAME and --set key=value (repeatable).
void add_settings_options(CLI::App& command, SettingsOptions& options);
// The defaults, then the profile, then the overrides. Throws InputError.
settings::Settings read_settings(const SettingsOptions& options);
// A profile argument as a file path: NAME (no '/', no ".json") is data/profiles/NAME.json.
// Throws InputError(name, ...) listing the shipped profiles when there is no such one.
std::string profile_path(const std::string& profile);
// The names of the shipped profiles, sorted.
std::vector<std::string> shipped_profiles();

// Each throws InputError(where the offending setting was set, reason) for settings that do
// not fit together (e.g. a layer thicker than the nozzle).
slice::SliceOptions slice_options(const settings::Settings& s);
hatch::HatchSettings hatch_settings(const settings::Settings& s);
texture::ToneOptions tone_options(const settings::Settings& s);

// Which extruder holds the darker filament (it prints the black layers) and which the lighter,
// from extruder0.colour and extruder1.colour. Throws InputError when they are equally light.
struct Filaments {
  int dark_extruder = 0, light_extruder = 1;
  colour::Srgb dark = tone::kDefaultDark, light = tone::kDefaultLight;
};
Filaments filaments(const settings::Settings& s);
// The tone model (tone_model, tone_range, the filaments' colours) for tones of `source`.
tone::ToneSettings tone_settings(const settings::Settings& s, texture::ToneSource source);
gcode::Machine machine(const settings::Settings& s);
// The prime tower's position is a bed position in the settings; here it is moved into the
// layers' frame (minus the machine's origin).
toolpath::ToolpathSettings toolpath_settings(const settings::Settings& s, const gcode::Machine& machine);

// Where the prime tower's centre goes on the bed ("auto" resolved), bed coordinates.
std::array<double, 2> prime_tower_on_bed(const settings::Settings& s);

}  // namespace hatch3d::cli
