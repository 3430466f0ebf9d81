// SPDX-License-Identifier: GPL-3.0-or-later
#include "settings/settings.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <unordered_map>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace hatch3d::settings {
namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The whole text as one finite number, or nullopt. from_chars: locale-independent, and it
// never reads hex or a trailing unit ("0.1mm") as a number.
std::optional<double> parse_number(const std::string& text) {
  std::string s = trimmed(text);
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  if (s.empty()) return std::nullopt;
  double value = 0;
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (error != std::errc() || end != s.data() + s.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

// Optimal string alignment distance: edits plus swaps of neighbours ("heigth" is one from "height").
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

const char* type_name(Type type) {
  switch (type) {
    case Type::number: return "number";
    case Type::integer: return "whole number";
    case Type::boolean: return "boolean";
    case Type::text: return "text";
    case Type::choice: return "choice";
  }
  return "value";
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

// "a:b,c:d": pairs of numbers >= 0 with a strictly increasing. Throws std::invalid_argument.
std::vector<std::array<double, 2>> parse_pairs(const std::string& text) {
  std::vector<std::array<double, 2>> out;
  if (trimmed(text).empty()) return out;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    const auto colon = item.find(':');
    const auto a = colon == std::string::npos ? std::nullopt : parse_number(item.substr(0, colon));
    const auto b = colon == std::string::npos ? std::nullopt : parse_number(item.substr(colon + 1));
    if (!a || !b) throw std::invalid_argument("expected z:overhang pairs separated by commas, got '" + trimmed(item) + "'");
    if (*a < 0 || *b < 0) throw std::invalid_argument("'" + trimmed(item) + "' is negative");
    if (!out.empty() && *a <= out.back()[0]) throw std::invalid_argument("z must increase from pair to pair ('" + trimmed(item) + "')");
    out.push_back({*a, *b});
  }
  if (!text.empty() && text.back() == ',') throw std::invalid_argument("trailing comma");
  return out;
}

// "normal", "EL" or "AZ,EL" (EL in [-90, 90], AZ any finite angle, taken modulo 360 into
// [0, 360)): {AZ or NaN, EL}; nullopt for normal. Throws std::invalid_argument.
std::optional<std::array<double, 2>> parse_direction(const std::string& text) {
  const std::string s = trimmed(text);
  if (s == "normal") return std::nullopt;
  // preview --view's names, as their numbers
  static const std::pair<const char*, std::array<double, 2>> named[] = {
      {"front", {0, 0}}, {"right", {90, 0}}, {"back", {180, 0}}, {"left", {270, 0}}, {"top", {0, 90}},
      {"iso", {45, 35.264}}};
  for (const auto& [name, direction] : named)
    if (s == name) return direction;
  const auto comma = s.find(',');
  const auto el = parse_number(comma == std::string::npos ? s : s.substr(comma + 1));
  const auto az = comma == std::string::npos ? std::optional<double>(std::nan("")) : parse_number(s.substr(0, comma));
  if (!el || !az) {
    throw std::invalid_argument("expected normal, an elevation EL, AZ,EL in degrees or a view name (front, right, back, "
                                "left, top, iso), got '" + text + "'");
  }
  if (*el < -90 || *el > 90) throw std::invalid_argument("the elevation " + format_number(*el) + " is outside -90..90 deg");
  double a = *az;
  if (!std::isnan(a)) {
    a = std::fmod(a, 360.0);
    if (a < 0) a += 360.0;
  }
  return std::array<double, 2>{a, *el};
}

// A number as a person writes it for this setting: bare, or followed by the setting's own unit
// ("20%", "0.2 mm", "45deg"), as `hatch3d settings` prints values. A bare fraction for a
// percentage is refused: 0.2 would silently be 0.2 %.
std::optional<double> parse_quantity(const SettingInfo& info, const std::string& value) {
  std::string s = trimmed(value);
  bool with_unit = false;
  if (!info.unit.empty() && s.size() > info.unit.size() &&
      s.compare(s.size() - info.unit.size(), info.unit.size(), info.unit) == 0) {
    s = trimmed(s.substr(0, s.size() - info.unit.size()));
    with_unit = true;
  }
  const auto v = parse_number(s);
  if (v && info.unit == "%" && !with_unit && *v > 0 && *v < 1) {
    throw std::invalid_argument(trimmed(value) + " would be " + trimmed(value) + " %: write " + format_number(*v * 100) +
                                "% for that share (or " + trimmed(value) + "% if that is meant)");
  }
  return v;
}

std::string expected_number(const SettingInfo& info, const char* what, const std::string& value) {
  return std::string("expected ") + what + (info.unit.empty() ? "" : " (in " + info.unit + ")") + ", got '" + value + "'";
}

// The canonical text of `value` for `info`, or throws std::invalid_argument with the reason
// (without the key; the caller adds it).
std::string canonical(const SettingInfo& info, const std::string& value) {
  const auto out_of_range = [&](const std::string& shown) {
    return std::invalid_argument(shown + " is outside " + range_text(info));
  };
  switch (info.type) {
    case Type::number: {
      const auto v = parse_quantity(info, value);
      if (!v) throw std::invalid_argument(expected_number(info, "a finite number", value));
      if (*v < info.min || *v > info.max) throw out_of_range(trimmed(value));
      return format_number(*v);
    }
    case Type::integer: {
      const auto v = parse_quantity(info, value);
      if (!v || *v != std::floor(*v)) throw std::invalid_argument(expected_number(info, "a whole number", value));
      if (*v < info.min || *v > info.max) throw out_of_range(trimmed(value));
      return format_number(*v);
    }
    case Type::boolean: {
      const std::string s = lower(trimmed(value));
      if (s == "true" || s == "1" || s == "yes" || s == "on") return "true";
      if (s == "false" || s == "0" || s == "no" || s == "off") return "false";
      throw std::invalid_argument("expected true or false (or 1/0, yes/no, on/off), got '" + value + "'");
    }
    case Type::choice: {
      if (std::find(info.choices.begin(), info.choices.end(), value) != info.choices.end()) return value;
      std::string hint;
      for (const auto& c : info.choices) {
        if (lower(c) == lower(trimmed(value))) hint = " (did you mean " + c + "?)";
      }
      throw std::invalid_argument("'" + value + "' is not one of " + join(info.choices, ", ") + hint);
    }
    case Type::text:
      if (info.or_auto) {
        if (trimmed(value) == info.auto_word) return info.auto_word;
        const auto v = parse_quantity(info, value);
        if (!v) throw std::invalid_argument("expected " + info.auto_word + " or a finite number, got '" + value + "'");
        if (*v < info.min || *v > info.max) throw out_of_range(trimmed(value));
        return format_number(*v);
      }
      if (info.direction) {
        const auto d = parse_direction(value);
        if (!d) return "normal";
        return std::isnan((*d)[0]) ? format_number((*d)[1]) : format_number((*d)[0]) + "," + format_number((*d)[1]);
      }
      if (info.colour) {
        const auto c = colour::parse_hex(trimmed(value));
        if (!c) throw std::invalid_argument("'" + value + "' is not an sRGB colour #rrggbb (hexadecimal, e.g. #f0f0eb)");
        return colour::to_hex(*c);
      }
      if (info.pairs) {
        std::string out;
        for (const auto& [a, b] : parse_pairs(value)) out += (out.empty() ? "" : ",") + format_number(a) + ":" + format_number(b);
        return out;
      }
      return value;
  }
  return value;
}

const SettingInfo& info_of(const std::string& key) {
  const SettingInfo* info = find_setting(key);
  // Stages ask for keys by name in code: an unknown one is a programming error, not input.
  if (!info) throw std::logic_error("no setting named '" + key + "'");
  return *info;
}

const SettingInfo& info_of(const std::string& key, std::initializer_list<Type> types) {
  const SettingInfo& info = info_of(key);
  if (std::find(types.begin(), types.end(), info.type) == types.end()) {
    throw std::logic_error("setting '" + key + "' is a " + type_name(info.type));
  }
  return info;
}

std::string json_type(const nlohmann::json& j) {
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

// A profile value as the text set() reads; throws std::invalid_argument for the wrong JSON type.
std::string profile_value_text(const SettingInfo& info, const nlohmann::json& j) {
  const auto wrong = [&](const std::string& expected) {
    return std::invalid_argument("expected " + expected + ", got " + json_type(j));
  };
  if (j.is_number_integer()) {
    if (info.type == Type::number || info.type == Type::integer || info.or_auto) {
      return j.is_number_unsigned() ? std::to_string(j.get<std::uint64_t>()) : std::to_string(j.get<std::int64_t>());
    }
  } else if (j.is_number_float()) {
    if (info.type == Type::number || info.type == Type::integer || info.or_auto) return format_number(j.get<double>());
  }
  switch (info.type) {
    case Type::number: throw wrong("a number");
    case Type::integer: throw wrong("a whole number");
    case Type::boolean:
      if (!j.is_boolean()) throw wrong("true or false");
      return j.get<bool>() ? "true" : "false";
    case Type::choice:
      if (!j.is_string()) throw wrong("a string, one of " + join(info.choices, ", "));
      return j.get<std::string>();
    case Type::text:
      if (j.is_string()) return j.get<std::string>();
      // Long G-code reads better in a profile as an array of lines.
      if (j.is_array() && !info.or_auto && !info.pairs && !info.colour && !info.direction) {
        std::string lines;
        for (std::size_t i = 0; i < j.size(); ++i) {
          if (!j[i].is_string()) throw std::invalid_argument("line " + std::to_string(i + 1) + " of the array is not a string");
          lines += (i ? "\n" : "") + j[i].get<std::string>();
        }
        return lines;
      }
      throw wrong(info.or_auto ? info.auto_word + " or a number"
                               : (info.pairs || info.colour || info.direction ? "a string" : "a string or an array of lines"));
  }
  throw wrong("a value");
}

std::string read_file_text(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such profile file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder, not a profile file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened for reading");
  std::stringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path, "cannot be read");
  return s.str();
}

// nlohmann's message without its "[json.exception.parse_error.101] " tag, on one line.
std::string parse_error_text(const std::string& what) {
  std::string s = what;
  if (!s.empty() && s[0] == '[') {
    const auto close = s.find("] ");
    if (close != std::string::npos) s.erase(0, close + 2);
  }
  // It quotes what it last read: keep control characters and stray bytes off the terminal.
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x80) c = c == '\n' ? ' ' : '?';
  }
  return s;
}

}  // namespace

std::string key_of(const std::string& key) {
  if (find_setting(key)) return key;
  // One spelling, colour (as PrusaSlicer's keys have it); color is taken for it.
  std::string british = key;
  for (std::size_t at = british.find("color"); at != std::string::npos; at = british.find("color", at + 6))
    british.replace(at, 5, "colour");
  return find_setting(british) ? british : key;
}

const SettingInfo* find_setting(const std::string& key) {
  static const std::unordered_map<std::string, const SettingInfo*> index = [] {
    std::unordered_map<std::string, const SettingInfo*> m;
    for (const auto& info : all_settings()) m.emplace(info.key, &info);
    return m;
  }();
  const auto it = index.find(key);
  return it == index.end() ? nullptr : it->second;
}

std::string unknown_setting_message(const std::string& key) {
  std::string message = "unknown setting '" + key + "'";
  const std::string wanted = lower(key);
  // Settings of earlier versions, and what took their place.
  static const std::pair<const char*, const char*> retired[] = {
      {"amplitude", "sag_ratio: the sag model is the material's, a = sag_ratio x layer height / 2 (the paper's "
                    "0.08 mm at 0.1 mm layers is sag_ratio 1.6)"},
      {"black_extruder", "extruder0.colour and extruder1.colour: the darker filament prints the black layers"},
      {"white_extruder", "extruder0.colour and extruder1.colour: the lighter filament prints the white layers"},
  };
  for (const auto& [old_key, replacement] : retired) {
    if (wanted == old_key) return message + " (replaced by " + replacement + ")";
  }
  // A per-extruder setting given without its extruder: name both.
  std::vector<std::string> per_extruder;
  for (const auto& info : all_settings()) {
    const auto dot = info.key.find('.');
    if (dot != std::string::npos && info.key.substr(dot + 1) == wanted) per_extruder.push_back(info.key);
  }
  if (!per_extruder.empty()) return message + " (did you mean " + join(per_extruder, " or ") + "?)";
  const SettingInfo* best = nullptr;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& info : all_settings()) {
    const std::size_t d = edit_distance(wanted, info.key);
    if (d < best_distance) best_distance = d, best = &info;
  }
  // Close means a typo, not a different word: up to a third of the letters, at most 3.
  const std::size_t limit = std::clamp<std::size_t>(key.size() / 3, 1, 3);
  if (best && best_distance <= limit) message += " (did you mean " + best->key + "?)";
  else message += " (hatch3d settings lists them all)";
  return message;
}

Settings::Settings() {
  for (const auto& info : all_settings()) values_[info.key] = info.default_value;
}

void Settings::set(const std::string& given_key, const std::string& value, const std::string& origin) {
  const std::string key = key_of(given_key);
  const SettingInfo* info = find_setting(key);
  if (!info) throw InputError(origin, unknown_setting_message(key));
  std::string text;
  try {
    text = canonical(*info, value);
  } catch (const std::invalid_argument& e) {
    throw InputError(origin, key + ": " + e.what());
  }
  values_[key] = text;
  if (text == info->default_value) origins_.erase(key);
  else origins_[key] = origin;
}

void Settings::apply_override(const std::string& assignment) {
  const std::string origin = "--set " + assignment;
  const auto equals = assignment.find('=');
  if (equals == std::string::npos) throw InputError(origin, "expected key=value");
  const std::string key = trimmed(assignment.substr(0, equals));
  if (key.empty()) throw InputError(origin, "expected key=value, the key is missing");
  set(key, assignment.substr(equals + 1), origin);
}

void Settings::load_profile(const std::string& path) {
  const std::string content = read_file_text(path);
  nlohmann::json profile;
  try {
    // Comments allowed: profiles are written by hand and explained in place.
    profile = nlohmann::json::parse(content, nullptr, true, true);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "not valid JSON: " + parse_error_text(e.what()));
  }
  if (!profile.is_object()) throw InputError(path, "a profile is a JSON object with \"name\", \"description\" and \"settings\"");
  for (const auto& [name, value] : profile.items()) {
    // A misspelt top-level key would silently drop its settings: refuse it.
    if (name != "name" && name != "description" && name != "settings") {
      throw InputError(path, "unknown top-level key '" + name + "' (a profile has name, description and settings)");
    }
    if ((name == "name" || name == "description") && !value.is_string()) {
      throw InputError(path, "\"" + name + "\" must be a string, not " + json_type(value));
    }
  }
  const auto settings = profile.find("settings");
  if (settings == profile.end()) throw InputError(path, "has no \"settings\" object");
  if (!settings->is_object()) throw InputError(path, "\"settings\" must be an object, not " + json_type(*settings));
  // Into a copy: a profile with an error leaves these settings as they were.
  Settings loaded = *this;
  for (const auto& [given_key, value] : settings->items()) {
    const std::string key = key_of(given_key);
    const SettingInfo* info = find_setting(key);
    if (!info) throw InputError(path, unknown_setting_message(key));
    std::string text;
    try {
      text = profile_value_text(*info, value);
    } catch (const std::invalid_argument& e) {
      throw InputError(path, key + ": " + e.what());
    }
    loaded.set(key, text, path);
  }
  *this = std::move(loaded);
  const auto name = profile.find("name");
  profile_name_ = name != profile.end() ? name->get<std::string>() : std::filesystem::path(path).stem().string();
}

double Settings::number(const std::string& key) const {
  info_of(key, {Type::number, Type::integer});
  return *parse_number(values_.at(key));  // canonical text: always parses
}

int Settings::integer(const std::string& key) const {
  info_of(key, {Type::integer});
  return static_cast<int>(*parse_number(values_.at(key)));
}

bool Settings::flag(const std::string& key) const {
  info_of(key, {Type::boolean});
  return values_.at(key) == "true";
}

const std::string& Settings::text(const std::string& key) const {
  info_of(key, {Type::text, Type::choice});
  return values_.at(key);
}

std::optional<double> Settings::number_or_auto(const std::string& key) const {
  const SettingInfo& info = info_of(key, {Type::text});
  if (!info.or_auto) throw std::logic_error("setting '" + key + "' is not a number or auto");
  const std::string& value = values_.at(key);
  if (value == info.auto_word) return std::nullopt;
  return parse_number(value);
}

std::vector<std::array<double, 2>> Settings::pairs(const std::string& key) const {
  const SettingInfo& info = info_of(key, {Type::text});
  if (!info.pairs) throw std::logic_error("setting '" + key + "' is not a list of pairs");
  return parse_pairs(values_.at(key));
}

std::optional<std::array<double, 2>> Settings::direction(const std::string& key) const {
  const SettingInfo& info = info_of(key, {Type::text});
  if (!info.direction) throw std::logic_error("setting '" + key + "' is not a direction");
  return parse_direction(values_.at(key));  // canonical text: always parses
}

colour::Srgb Settings::colour(const std::string& key) const {
  const SettingInfo& info = info_of(key, {Type::text});
  if (!info.colour) throw std::logic_error("setting '" + key + "' is not a colour");
  return *colour::parse_hex(values_.at(key));  // canonical text: always parses
}

const std::string& Settings::value_text(const std::string& key) const {
  info_of(key);
  return values_.at(key);
}

std::vector<std::pair<std::string, std::string>> Settings::values() const {
  std::vector<std::pair<std::string, std::string>> out;
  out.reserve(all_settings().size());
  for (const auto& info : all_settings()) out.emplace_back(info.key, values_.at(info.key));
  return out;
}

std::string Settings::origin(const std::string& key) const {
  const auto it = origins_.find(key);
  return it == origins_.end() ? key : it->second;
}

}  // namespace hatch3d::settings
