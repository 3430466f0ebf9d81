// SPDX-License-Identifier: GPL-3.0-or-later
#include "apps/hatch3d/settings_options.h"

#include <utility>

namespace hatch3d::cli {

void add_settings_options(CLI::App& command, SettingsOptions& o) {
  command.add_option("--profile", o.profile,
                     "Printer profile: a JSON file, or the name of a shipped one (" +
                         [] {
                           std::string names;
                           for (const auto& n : pipeline::shipped_profiles()) names += (names.empty() ? "" : ", ") + n;
                           return names;
                         }() +
                         ")");
  // One value per --set, so a positional argument after it is not taken as a second value.
  command.add_option("--set", o.overrides, "Set one setting, key=value (repeatable; after the profile)")
      ->allow_extra_args(false);
}

settings::Settings read_settings(const SettingsOptions& o) { return pipeline::read_settings(o.profile, o.overrides); }

pipeline::PrintSetup print_setup(const SettingsOptions& options, const MeshOptions& mesh_options,
                                 const SliceCliOptions& slicing, bool no_hatching) {
  settings::Settings s = read_settings(options);
  apply_tone_options(mesh_options, s);
  apply_slice_options(slicing, s);
  if (no_hatching) s.set("hatching", "false", "--no-hatching");
  return pipeline::print_setup(std::move(s));
}

}  // namespace hatch3d::cli
