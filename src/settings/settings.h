// SPDX-License-Identifier: GPL-3.0-or-later
// Settings: every setting of a print with its type, unit, default and meaning; profiles (JSON
// files) and command-line overrides on top of the defaults.
//
// Input: a profile file (optional) and "key=value" overrides. Output: a Settings value of
// plain text-keyed values, read into each stage's own settings struct through that stage's
// table (core/setting_table.h). The registry is the stages' tables put together: a setting is
// declared once, by the stage that uses it.
//
// Values are kept in one canonical text form (numbers in their shortest round-trip form,
// booleans as true/false), so equal settings always print the same.
#pragma once
#include <array>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/colour.h"
#include "core/setting_table.h"

namespace hatch3d::settings {

// Every setting, in the order `hatch3d settings` lists them.
const std::vector<SettingInfo>& all_settings();
// nullptr if there is no such key.
const SettingInfo* find_setting(const std::string& key);
// The key a person may have meant by `key`: itself, or its "colour" spelling of a "color" key
// (extruder0.color is extruder0.colour); unknown keys come back as they are.
std::string key_of(const std::string& key);
// "unknown setting 'KEY'" with the nearest known key suggested when one is close, or what
// replaced a setting of earlier versions.
std::string unknown_setting_message(const std::string& key);
class Settings : public Values {
 public:
  Settings();  // every setting at its default

  // A profile: {"name": ..., "description": ..., "settings": {key: value, ...}}; values as JSON
  // numbers, booleans or strings (text may also be an array of lines). Throws
  // InputError(path, reason) for a missing or corrupt file, unknown keys or bad values.
  void load_profile(const std::string& path);
  // "key=value". Throws InputError("--set " + assignment, reason).
  void apply_override(const std::string& assignment);
  // Sets one value from its text form; `origin` names where it came from, for errors.
  void set(const std::string& key, const std::string& value, const std::string& origin);

  double number(const std::string& key) const override;  // number or integer
  int integer(const std::string& key) const override;
  bool flag(const std::string& key) const override;
  const std::string& text(const std::string& key) const override;  // text or choice
  std::optional<double> number_or_auto(const std::string& key) const override;  // nullopt: its auto_word
  std::vector<std::array<double, 2>> pairs(const std::string& key) const override;  // empty text: none
  colour::Srgb colour(const std::string& key) const;
  // A direction setting: nullopt for "normal"; else {azimuth, elevation} in degrees, the
  // azimuth NaN when only an elevation was given.
  std::optional<std::array<double, 2>> direction(const std::string& key) const override;
  const std::string& value_text(const std::string& key) const;  // any type, in its canonical text

  // Every key with its value, in all_settings() order (for the report and G-code comments).
  std::vector<std::pair<std::string, std::string>> values() const;
  // Keys changed from their defaults, with where they were set (profile path or --set).
  const std::map<std::string, std::string>& origins() const { return origins_; }
  // Where `key` was set (its origins() entry), or the key itself while it is at its default:
  // the path to name in an error about that setting.
  std::string origin(const std::string& key) const;
  const std::string& profile_name() const { return profile_name_; }

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, std::string> origins_;
  std::string profile_name_;
};

}  // namespace hatch3d::settings
