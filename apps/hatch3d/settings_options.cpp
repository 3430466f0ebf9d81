// SPDX-License-Identifier: GPL-3.0-or-later
#include "apps/hatch3d/settings_options.h"

#include <stdexcept>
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
  command.add_option("--black-extruder", o.black_extruder,
                     "The extruder (0 or 1) that holds the black (darker) filament: the other holds the white; when the "
                     "profile has them the other way round, the two extruders' colour, material and temperatures change places")
      ->type_name("N");
  add_setting_option(command, "calibration", o.calibration)->type_name("TONE.JSON");
}

std::string option_name(const std::string& key) {
  std::string name = "--" + key;
  for (char& c : name) c = c == '_' ? '-' : c;
  return name;
}

namespace {

const settings::SettingInfo& info_of(const std::string& key) {
  const settings::SettingInfo* info = settings::find_setting(key);
  if (info == nullptr) throw std::logic_error("no setting " + key + " for an option");
  return *info;
}

}  // namespace

std::string setting_help(const std::string& key) {
  const settings::SettingInfo* info = &info_of(key);
  std::string meaning = info->meaning;
  // A sentence starts with a capital, unless it starts with a key (hatch_blend ...).
  const std::string first_word = meaning.substr(0, meaning.find(' '));
  if (!meaning.empty() && meaning[0] >= 'a' && meaning[0] <= 'z' && first_word.find('_') == std::string::npos) {
    meaning[0] = static_cast<char>(meaning[0] - 'a' + 'A');
  }
  const bool with_unit = !info->unit.empty() && !(info->or_auto && info->default_value == info->auto_word) &&
                         (info->type == settings::Type::number || info->type == settings::Type::integer || info->or_auto);
  return meaning + " (setting " + key + ": " + settings::accepted_values(*info) + "; default " + info->default_value +
         (with_unit ? " " + info->unit : "") + ")";
}

std::string setting_value_name(const std::string& key) {
  const settings::SettingInfo* info = &info_of(key);
  if (info->or_auto) return "NUMBER|" + info->auto_word;
  switch (info->type) {
    case settings::Type::number: return "NUMBER";
    case settings::Type::integer: return "INT";
    case settings::Type::boolean: return "true|false";
    case settings::Type::choice: return "WORD";
    case settings::Type::text: return "TEXT";
  }
  return "TEXT";
}

void apply_setting_option(settings::Settings& s, const std::string& key, const std::optional<std::string>& value) {
  if (value) s.set(key, *value, option_name(key));
}

settings::Settings read_settings(const SettingsOptions& o) {
  settings::Settings s = pipeline::read_settings(o.profile, o.overrides);
  if (o.black_extruder) pipeline::put_black_on(s, *o.black_extruder, "--black-extruder");
  apply_setting_option(s, "calibration", o.calibration);
  return s;
}

pipeline::PrintSetup print_setup(const SettingsOptions& options, const MeshOptions& mesh_options,
                                 const SliceCliOptions& slicing, bool no_hatching) {
  settings::Settings s = read_settings(options);
  apply_tone_options(mesh_options, s);
  apply_slice_options(slicing, s);
  if (no_hatching) s.set("hatching", "false", "--no-hatching");
  return pipeline::print_setup(std::move(s));
}

}  // namespace hatch3d::cli
