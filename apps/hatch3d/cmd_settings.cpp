// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d settings [KEY] [--profile FILE] [--set key=value ...] [--json]: every setting (or
// one) with its value after the profile and overrides, unit, default and meaning.
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/hatch3d/commands.h"
#include "apps/hatch3d/settings_options.h"
#include "core/error.h"
#include "settings/settings.h"

namespace hatch3d::cli {
namespace {

using nlohmann::ordered_json;
using settings::SettingInfo;
using settings::Type;

const char* type_word(Type type) {
  switch (type) {
    case Type::number: return "number";
    case Type::integer: return "integer";
    case Type::boolean: return "boolean";
    case Type::text: return "text";
    case Type::choice: return "choice";
  }
  return "text";
}

// A value in its JSON type: numbers as numbers, so scripts need not parse them again. The
// canonical text of a number is a valid JSON number (fixed notation, no '+').
ordered_json typed(const SettingInfo& info, const std::string& value) {
  switch (info.type) {
    case Type::number:
    case Type::integer: return ordered_json::parse(value);
    case Type::boolean: return value == "true";
    case Type::choice: return value;
    case Type::text:
      if (info.or_auto && value != info.auto_word) return ordered_json::parse(value);
      return value;
  }
  return value;
}

ordered_json setting_json(const SettingInfo& info, const settings::Settings& s) {
  ordered_json j;
  j["key"] = info.key;
  j["section"] = info.section;
  j["type"] = type_word(info.type);
  j["value"] = typed(info, s.value_text(info.key));
  j["unit"] = info.unit;
  j["default"] = typed(info, info.default_value);
  j["meaning"] = info.meaning;
  j["accepts"] = settings::accepted_values(info);
  if (info.type == Type::number || info.type == Type::integer || info.or_auto) {
    j["min"] = info.min;
    j["max"] = info.max;
  }
  if (info.type == Type::choice) j["choices"] = info.choices;
  const auto origin = s.origins().find(info.key);
  j["set_by"] = origin == s.origins().end() ? ordered_json(nullptr) : ordered_json(origin->second);
  return j;
}

// A value with its unit for people: text quoted, line breaks shown as \n, at most
// `max_length` characters.
std::string shown(const SettingInfo& info, const std::string& value, std::size_t max_length = std::string::npos) {
  if (info.type == Type::text && !info.or_auto) {
    std::string escaped;
    for (char c : value) escaped += c == '\n' ? std::string("\\n") : std::string(1, c);
    escaped = "\"" + escaped + "\"";
    if (escaped.size() > max_length) escaped = escaped.substr(0, max_length - 4) + "...\"";
    return escaped;
  }
  if (info.unit.empty() || (info.or_auto && value == info.auto_word)) return value;
  return value + " " + info.unit;
}

void print_list(const settings::Settings& s) {
  const auto& origins = s.origins();
  if (!s.profile_name().empty()) std::cout << "profile: " << s.profile_name() << "\n";
  std::cout << std::left << "  " << std::setw(34) << "setting" << std::setw(22) << "value" << std::setw(20) << "default"
            << "meaning\n";
  std::string section;
  for (const auto& info : settings::all_settings()) {
    if (info.section != section) {
      section = info.section;
      std::cout << "\n" << section << "\n";
    }
    // '*' marks values the profile or --set changed.
    const bool changed = origins.count(info.key) != 0;
    std::cout << (changed ? "* " : "  ") << std::setw(34) << info.key << std::setw(22)
              << shown(info, s.value_text(info.key), 21) << std::setw(20) << shown(info, info.default_value, 19)
              << info.meaning << "\n";
  }
  if (!origins.empty()) std::cout << "\n* set by the profile or --set (hatch3d settings KEY says which)\n";
}

void print_one(const SettingInfo& info, const settings::Settings& s) {
  const std::string value = s.value_text(info.key);
  if (info.type == Type::text && value.find('\n') != std::string::npos) {
    // Several lines of G-code read best as they are.
    std::cout << info.key << " =\n";
    std::istringstream lines(value);
    for (std::string line; std::getline(lines, line);) std::cout << "    " << line << "\n";
  } else {
    std::cout << info.key << " = " << shown(info, value) << "\n";
  }
  std::cout << "  meaning: " << info.meaning << "\n";
  std::cout << "  section: " << info.section << "\n";
  std::cout << "  accepts: " << settings::accepted_values(info) << "\n";
  std::cout << "  default: " << shown(info, info.default_value) << "\n";
  const auto origin = s.origins().find(info.key);
  std::cout << "  set by:  " << (origin == s.origins().end() ? std::string("(default)") : origin->second) << "\n";
}

struct SettingsCommandOptions {
  SettingsOptions settings;
  std::string key;
  bool json = false;
};

int run_settings(const SettingsCommandOptions& o) {
  const settings::Settings s = read_settings(o.settings);
  // The checks a print makes, so `hatch3d settings` tells whether these settings would print.
  pipeline::slice_options(s);
  pipeline::hatch_settings(s);
  pipeline::toolpath_settings(s, pipeline::machine(s));
  if (!o.key.empty()) {
    const SettingInfo* info = settings::find_setting(o.key);
    if (!info) throw InputError(o.key, settings::unknown_setting_message(o.key));
    if (o.json) std::cout << setting_json(*info, s).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
    else print_one(*info, s);
    return 0;
  }
  if (o.json) {
    ordered_json list = ordered_json::array();
    for (const auto& info : settings::all_settings()) list.push_back(setting_json(info, s));
    std::cout << list.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
  } else {
    print_list(s);
  }
  return 0;
}

}  // namespace

Command add_settings_command(CLI::App& app) {
  auto options = std::make_shared<SettingsCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "settings", "List every setting (or one) with its value after --profile and --set, unit, default and meaning");
  sub->add_option("KEY", options->key, "Show only this setting, with its accepted values");
  add_settings_options(*sub, options->settings);
  sub->add_flag("--json", options->json, "Print JSON: an array of objects (one object with KEY)");
  return {sub, [options]() -> int { return run_reporting_errors_for("settings", [&]() { return run_settings(*options); }); }};
}

}  // namespace hatch3d::cli
