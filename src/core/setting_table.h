// SPDX-License-Identifier: GPL-3.0-or-later
// One stage's settings, declared once. Each entry of a Table<S> is a setting's key, unit, range
// and meaning together with the field of the stage's struct S it fills; its default is that
// field's default in S (or in the defaults the table is given), so nothing is written twice.
// From the tables come the registry of every setting (src/settings: `hatch3d settings`,
// profiles, --set), the stage's validate() (the ranges) and the reading of settings into S.
//
// Input: the declarations, and settings through the Values interface. Output: SettingInfo
// rows, S values, InputError(key, reason) for a field outside its range. Header-only.
#pragma once
#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"

namespace hatch3d::settings {

enum class Type { number, integer, boolean, text, choice };

struct SettingInfo {
  std::string key;        // e.g. "layer_height", "extruder1.offset_x"
  Type type = Type::number;
  std::string unit;       // "mm", "mm/s", "C", "%", "" ...
  std::string default_value;  // as it would be written after --set key=
  std::string meaning;    // one line
  double min = 0, max = 0;    // valid range for number/integer (inclusive); for or_auto text too
  std::vector<std::string> choices;  // for Type::choice
  std::string section;    // the heading it is listed under, e.g. "mesh & slicing"
  bool or_auto = false;   // text: auto_word or a number in [min, max] (read with number_or_auto)
  std::string auto_word = "auto";  // the word or_auto settings take instead of a number
  bool pairs = false;     // text: "a:b,c:d,..." pairs of numbers >= 0, a increasing (read with pairs)
  bool colour = false;    // text: an sRGB colour "#rrggbb", kept in lower case (read with colour)
  bool direction = false; // text: "normal", an elevation EL or "AZ,EL" in degrees (read with direction)
};

// The shortest text that reads back as exactly `value` ("0.1", "2", "100000", "0.00001").
std::string format_number(double value);
// "min..max unit" as error messages and listings show a range.
std::string range_text(const SettingInfo& info);
// What the setting accepts, for people: "number, 0.001..10 mm", "one of black | white", ...
// (`hatch3d settings` and the help of the command-line options that are settings).
std::string accepted_values(const SettingInfo& info);

// Settings as a table reads them (settings::Settings is one). Each throws for an unknown key.
class Values {
 public:
  virtual ~Values() = default;
  virtual double number(const std::string& key) const = 0;  // number or integer
  virtual int integer(const std::string& key) const = 0;
  virtual bool flag(const std::string& key) const = 0;
  virtual const std::string& text(const std::string& key) const = 0;  // text or choice
  virtual std::optional<double> number_or_auto(const std::string& key) const = 0;  // nullopt: its auto_word
  virtual std::vector<std::array<double, 2>> pairs(const std::string& key) const = 0;
  // nullopt for "normal"; else {azimuth (NaN when only an elevation was given), elevation}.
  virtual std::optional<std::array<double, 2>> direction(const std::string& key) const = 0;
};

template <class S>
class Table {
 public:
  struct Entry {
    SettingInfo info;
    std::function<void(const Values&, S&)> read;  // empty: derived (the pipeline reads it with other settings)
    std::function<std::string(const S&)> text;    // the field as the setting's canonical text; empty when derived
    std::function<double(const S&)> number;       // number and integer entries: the field in the setting's unit
  };

  // `prefix` goes before every key (extruder0.); `defaults` gives the defaults (S{} if not).
  explicit Table(S defaults = S{}, std::string prefix = "") : defaults_(std::move(defaults)), prefix_(std::move(prefix)) {}

  Table& section(std::string name) {
    section_ = std::move(name);
    return *this;
  }

  // A number in `unit`; the field holds value / divisor (a percentage kept as a share: 100).
  Table& number(const std::string& key, double S::*field, std::string unit, double min, double max, std::string meaning,
                double divisor = 1) {
    Entry e;
    e.info = info(key, Type::number, std::move(unit), std::move(meaning), min, max);
    e.read = [k = e.info.key, field, divisor](const Values& v, S& s) { s.*field = v.number(k) / divisor; };
    e.number = [field, divisor](const S& s) { return s.*field * divisor; };
    e.text = [field, divisor](const S& s) { return format_number(s.*field * divisor); };
    return add(std::move(e));
  }
  Table& integer(const std::string& key, int S::*field, std::string unit, double min, double max, std::string meaning) {
    Entry e;
    e.info = info(key, Type::integer, std::move(unit), std::move(meaning), min, max);
    e.read = [k = e.info.key, field](const Values& v, S& s) { s.*field = v.integer(k); };
    e.number = [field](const S& s) { return static_cast<double>(s.*field); };
    e.text = [field](const S& s) { return format_number(s.*field); };
    return add(std::move(e));
  }
  Table& flag(const std::string& key, bool S::*field, std::string meaning) {
    Entry e;
    e.info = info(key, Type::boolean, "", std::move(meaning), 0, 0);
    e.read = [k = e.info.key, field](const Values& v, S& s) { s.*field = v.flag(k); };
    e.text = [field](const S& s) { return std::string(s.*field ? "true" : "false"); };
    return add(std::move(e));
  }
  Table& text(const std::string& key, std::string S::*field, std::string meaning) {
    Entry e;
    e.info = info(key, Type::text, "", std::move(meaning), 0, 0);
    e.read = [k = e.info.key, field](const Values& v, S& s) { s.*field = v.text(k); };
    e.text = [field](const S& s) { return s.*field; };
    return add(std::move(e));
  }
  // One of `names`, each the word for a value of the field (an enum, a bool ...).
  template <class E>
  Table& choice(const std::string& key, E S::*field, std::vector<std::pair<std::string, E>> names, std::string meaning) {
    Entry e;
    e.info = info(key, Type::choice, "", std::move(meaning), 0, 0);
    for (const auto& n : names) e.info.choices.push_back(n.first);
    e.read = [k = e.info.key, field, names](const Values& v, S& s) {
      const std::string& word = v.text(k);
      for (const auto& [name, value] : names) {
        if (name == word) s.*field = value;
      }
    };
    e.text = [field, names](const S& s) {
      for (const auto& [name, value] : names) {
        if (value == s.*field) return name;
      }
      throw std::logic_error("a choice's field holds a value without a name");
    };
    return add(std::move(e));
  }
  // A setting this stage owns whose field the pipeline fills together with other settings (a
  // position on the bed becomes the layers' frame only with the machine's origin). `info.key`
  // without the prefix; its default, type and range as given.
  Table& derived(SettingInfo i) {
    Entry e;
    e.info = finish(std::move(i));
    return add(std::move(e));
  }
  // Any other reading: `read` fills the struct from the setting, `text` gives it back.
  Table& custom(SettingInfo i, std::function<void(const Values&, S&)> read, std::function<std::string(const S&)> text) {
    Entry e;
    e.info = finish(std::move(i));
    e.read = std::move(read);
    e.text = std::move(text);
    if (e.info.default_value.empty() && e.text) e.info.default_value = e.text(defaults_);
    return add(std::move(e));
  }

  // The struct the settings describe: the defaults, then every entry that is not derived.
  S read(const Values& v) const {
    S s = defaults_;
    for (const auto& e : entries_) {
      if (e.read) e.read(v, s);
    }
    return s;
  }
  // Throws InputError(key, "V is outside MIN..MAX UNIT") for the first number outside its range.
  void check(const S& s) const {
    for (const auto& e : entries_) {
      if (!e.number) continue;
      const double v = e.number(s);
      if (!(v >= e.info.min && v <= e.info.max)) {
        throw InputError(e.info.key, (std::isnan(v) ? std::string("NaN") : format_number(v)) + " is outside " +
                                         range_text(e.info));
      }
    }
  }
  const std::vector<Entry>& entries() const { return entries_; }
  const S& defaults() const { return defaults_; }

 private:
  SettingInfo info(const std::string& key, Type type, std::string unit, std::string meaning, double min, double max) const {
    SettingInfo i;
    i.key = prefix_ + key;
    i.type = type;
    i.unit = std::move(unit);
    i.meaning = std::move(meaning);
    i.min = min;
    i.max = max;
    i.section = section_;
    return i;
  }
  SettingInfo finish(SettingInfo i) const {
    i.key = prefix_ + i.key;
    i.section = section_;
    return i;
  }
  Table& add(Entry e) {
    if (e.info.default_value.empty() && e.text) e.info.default_value = e.text(defaults_);
    entries_.push_back(std::move(e));
    return *this;
  }

  S defaults_;
  std::string prefix_, section_;
  std::vector<Entry> entries_;
};

}  // namespace hatch3d::settings
