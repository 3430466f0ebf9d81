// SPDX-License-Identifier: GPL-3.0-or-later
// Settings: the registry, profiles, --set overrides, their errors, the mapping into each
// stage's settings, and `hatch3d settings`.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "core/error.h"
#include "pipeline/pipeline.h"
#include "settings/settings.h"

namespace hatch3d {
namespace {

using settings::Settings;
using settings::SettingInfo;
using settings::Type;

// The error `action` throws; fails the test if it throws none.
template <typename Action>
InputError error_of(Action action) {
  try {
    action();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return InputError("", "");
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A file in the test's temporary folder with `content`.
std::string write_temp(const std::string& name, const std::string& content) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path = ::testing::TempDir() + "settings_" + info->name() + "_" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

std::string profile_file(const std::string& name) { return std::string(HATCH3D_DATA_DIR) + "/profiles/" + name + ".json"; }

// A profile and overrides, as --profile and --set give them.
struct Source {
  std::string profile;
  std::vector<std::string> overrides;
};
Source options(const std::string& profile, std::vector<std::string> overrides = {}) { return {profile, std::move(overrides)}; }
Settings read_settings(const Source& o) { return pipeline::read_settings(o.profile, o.overrides); }

// --- the registry -----------------------------------------------------------------------

TEST(SettingsRegistry, EveryKeyIsDocumentedAndItsDefaultIsValid) {
  // Settings without a unit are ratios, fractions or counts by design.
  const std::set<std::string> unitless = {"plane_position", "default_grey", "diagonal_weight", "bevel_ratio", "sag_ratio"};
  std::set<std::string> keys;
  Settings s;
  for (const SettingInfo& info : settings::all_settings()) {
    SCOPED_TRACE(info.key);
    EXPECT_TRUE(keys.insert(info.key).second) << "listed twice";
    EXPECT_FALSE(info.meaning.empty());
    EXPECT_FALSE(info.section.empty());
    EXPECT_EQ(settings::find_setting(info.key), &info);
    if (info.type == Type::number) {
      EXPECT_TRUE(!info.unit.empty() || unitless.count(info.key)) << "number without a unit";
    }
    if (info.type == Type::number || info.type == Type::integer || info.or_auto) {
      EXPECT_LT(info.min, info.max);
    }
    if (info.type == Type::number || info.type == Type::integer) {
      const double v = s.number(info.key);
      EXPECT_GE(v, info.min);
      EXPECT_LE(v, info.max);
    }
    if (info.type == Type::choice) {
      EXPECT_GE(info.choices.size(), 2u);
      EXPECT_NE(std::find(info.choices.begin(), info.choices.end(), info.default_value), info.choices.end());
    }
    // The default reads back as itself: it is what --set key=DEFAULT would store.
    Settings copy;
    EXPECT_NO_THROW(copy.set(info.key, info.default_value, "test"));
    EXPECT_EQ(copy.value_text(info.key), info.default_value);
    EXPECT_TRUE(copy.origins().empty());
  }
}

TEST(SettingsRegistry, SectionsComeInTheListedOrderAndCoverBothExtruders) {
  const std::vector<std::string> expected = {"mesh & slicing", "tone", "hatching", "walls & skin", "horizontal hatching",
                                             "infill",         "travel",     "prime tower & skirt", "machine",
                                             "extruder 0",     "extruder 1"};
  std::vector<std::string> seen;
  for (const auto& info : settings::all_settings()) {
    if (seen.empty() || seen.back() != info.section) seen.push_back(info.section);
  }
  EXPECT_EQ(seen, expected);  // each section once, in order
  for (const char* name : {"nozzle_diameter", "filament_diameter", "offset_x", "retraction_distance", "material", "colour"}) {
    EXPECT_NE(settings::find_setting(std::string("extruder0.") + name), nullptr) << name;
    EXPECT_NE(settings::find_setting(std::string("extruder1.") + name), nullptr) << name;
  }
  EXPECT_EQ(Settings().text("extruder0.material"), "black PLA");
  EXPECT_EQ(Settings().text("extruder1.material"), "white PLA");
}

TEST(SettingsRegistry, ValuesAreInRegistryOrderAndDeterministic) {
  Settings a, b;
  a.apply_override("layer_height=0.20");
  b.apply_override("layer_height=+0.2");
  const auto values = a.values();
  ASSERT_EQ(values.size(), settings::all_settings().size());
  for (std::size_t i = 0; i < values.size(); ++i) EXPECT_EQ(values[i].first, settings::all_settings()[i].key);
  EXPECT_EQ(values, b.values());  // the same setting typed two ways prints the same
  EXPECT_EQ(a.value_text("layer_height"), "0.2");
}

// --- the stages' tables: one declaration per setting -------------------------------------

// A value of `info`'s setting other than its default, inside its range, as a person types it.
std::string other_value(const SettingInfo& info) {
  if (info.pairs) return "0.05:0.07,0.1:0.17";
  if (info.direction) return "30,20";
  if (info.colour) return "#204060";
  if (info.type == Type::boolean) return info.default_value == "true" ? "false" : "true";
  if (info.type == Type::choice) return info.default_value == info.choices[0] ? info.choices[1] : info.choices[0];
  if (info.type == Type::text && !info.or_auto) return "some text";
  // A number a little inside the range, away from the default: 37 % of the way, rounded.
  const double lo = info.min, hi = info.max;
  double v = lo + 0.37 * (hi - lo);
  v = info.type == Type::integer ? std::round(v) : std::round(v * 1000) / 1000;
  if (settings::format_number(v) == info.default_value) v = info.type == Type::integer ? v + 1 : v + 0.001;
  if (info.key == "first_layer_height") v = 0.15;  // within every nozzle, whatever the range
  return settings::format_number(v);
}

// The defaults, with one number set to anything (even outside its range, as a hand-made
// stage struct may hold it).
class OneNumberSet : public settings::Values {
 public:
  OneNumberSet(std::string key, double value) : key_(std::move(key)), value_(value) {}
  double number(const std::string& key) const override { return key == key_ ? value_ : base_.number(key); }
  int integer(const std::string& key) const override { return key == key_ ? static_cast<int>(value_) : base_.integer(key); }
  bool flag(const std::string& key) const override { return base_.flag(key); }
  const std::string& text(const std::string& key) const override { return base_.text(key); }
  std::optional<double> number_or_auto(const std::string& key) const override { return base_.number_or_auto(key); }
  std::vector<std::array<double, 2>> pairs(const std::string& key) const override { return base_.pairs(key); }
  std::optional<std::array<double, 2>> direction(const std::string& key) const override { return base_.direction(key); }

 private:
  Settings base_;
  std::string key_;
  double value_;
};

// Walks one stage's table: every default lies in its range and is what the stage struct holds;
// every setting given another value (by --set and by a profile) comes back from the struct as
// that value, and the struct passes the stage's own range check; a value outside the range is
// refused by --set and, put into the struct, by the stage's check, naming the key.
template <class S>
void check_table(const settings::Table<S>& table, std::size_t& walked) {
  const S defaults = table.read(Settings());
  for (const auto& e : table.entries()) {
    const SettingInfo& info = e.info;
    SCOPED_TRACE(info.key);
    ++walked;
    const SettingInfo* registered = settings::find_setting(info.key);
    ASSERT_NE(registered, nullptr) << "a table's setting is missing from the registry";
    EXPECT_EQ(registered->default_value, info.default_value);
    if (!e.read) continue;  // derived: the pipeline reads it (tested in StageSettings below)
    ASSERT_TRUE(e.text);
    if (info.default_value != "auto") {
      EXPECT_EQ(e.text(defaults), info.default_value) << "the struct's default";
    }
    if (e.number) {
      EXPECT_GE(e.number(defaults), info.min);
      EXPECT_LE(e.number(defaults), info.max);
    }
    const std::string value = other_value(info);
    Settings by_set;
    by_set.apply_override(info.key + "=" + value);
    const std::string stored = by_set.value_text(info.key);
    ASSERT_NE(stored, info.default_value);
    const S read = table.read(by_set);
    if (e.number && info.unit == "%") {
      EXPECT_NEAR(e.number(read), by_set.number(info.key), 1e-12);  // kept as a share
    } else {
      EXPECT_EQ(e.text(read), stored) << "from --set " << value;
    }
    EXPECT_NO_THROW(table.check(read));
    // The same through a profile file.
    const std::string path = ::testing::TempDir() + "/table_" + info.key + ".json";
    {
      nlohmann::json profile = {{"name", "t"}, {"settings", nlohmann::json::object()}};
      if (info.type == Type::boolean) profile["settings"][info.key] = value == "true";
      else if (info.type == Type::number || info.type == Type::integer) profile["settings"][info.key] = std::stod(value);
      else profile["settings"][info.key] = value;
      std::ofstream(path) << profile.dump();
    }
    Settings by_profile;
    by_profile.load_profile(path);
    EXPECT_EQ(by_profile.value_text(info.key), stored) << "from a profile";
    // Outside the range: refused where it is given, and by the stage's own check.
    if (e.number && info.max > info.min) {
      const std::string above = settings::format_number(info.max + (info.type == Type::integer ? 1 : 0.01 * (info.max - info.min)));
      Settings refused;
      EXPECT_THROW(refused.apply_override(info.key + "=" + above), InputError);
      Settings at_max;
      at_max.apply_override(info.key + "=" + settings::format_number(info.max));
      S out = table.read(at_max);
      EXPECT_NO_THROW(table.check(out)) << "the range's end is inside";
      const S outside = table.read(OneNumberSet(info.key, std::stod(above)));
      const InputError error = error_of([&] { table.check(outside); });
      EXPECT_EQ(error.path(), info.key);
    }
  }
}

TEST(SettingTables, EveryStageDeclaresEachOfItsSettingsOnceAndTheRegistryIsTheirSum) {
  std::size_t walked = 0;
  check_table(slice::settings_table(), walked);
  check_table(texture::settings_table(), walked);
  check_table(tone::settings_table(), walked);
  check_table(hatch::settings_table(), walked);
  check_table(toolpath::settings_table(), walked);
  check_table(gcode::settings_table(), walked);
  check_table(gcode::extruder_settings_table(0), walked);
  check_table(gcode::extruder_settings_table(1), walked);
  EXPECT_EQ(walked, settings::all_settings().size()) << "every registered setting belongs to one stage's table";
}

TEST(SettingTables, AStageStructOutsideItsRangesIsRefusedNamingTheSetting) {
  hatch::HatchSettings h;
  h.static_offset_mm = 3;  // the registry's range is -2..2 mm: validate() says the same now
  const InputError e = error_of([&] { hatch::validate(h); });
  EXPECT_EQ(e.path(), "static_offset");
  EXPECT_NE(e.reason().find("-2..2 mm"), std::string::npos) << e.reason();
  toolpath::ToolpathSettings t;
  t.infill_density = 1.5;  // 150 %
  const InputError f = error_of([&] { toolpath::validate(t); });
  EXPECT_EQ(f.path(), "infill_density");
  EXPECT_NE(f.reason().find("150 is outside 0..100 %"), std::string::npos) << f.reason();
  gcode::Machine m;
  m.extruders[1].nozzle_diameter = 5;
  const InputError g = error_of([&] { gcode::validate(m); });
  EXPECT_EQ(g.path(), "extruder1.nozzle_diameter");
}

// --- profiles and overrides --------------------------------------------------------------

TEST(SettingsProfiles, Ultimaker3IsThePapersMachine) {
  const Settings s = read_settings(options("ultimaker3"));
  EXPECT_EQ(s.profile_name(), "Ultimaker 3");
  EXPECT_EQ(s.text("gcode_flavour"), "griffin");
  EXPECT_EQ(s.number("machine_width"), 233);
  EXPECT_EQ(s.number("machine_depth"), 215);
  EXPECT_EQ(s.number("machine_height"), 200);
  const gcode::Machine m = pipeline::machine(s);
  EXPECT_EQ(m.flavour, gcode::Flavour::griffin);
  ASSERT_EQ(m.extruders.size(), 2u);
  for (const auto& e : m.extruders) {
    EXPECT_EQ(e.filament_diameter, 2.85);
    EXPECT_EQ(e.nozzle_diameter, 0.4);
    EXPECT_EQ(e.name, "AA 0.4");
    EXPECT_EQ(e.retraction_distance, 6.5);
    EXPECT_EQ(e.retraction_speed, 25);
    EXPECT_EQ(e.tool_change_retraction, 16);
    EXPECT_EQ(e.print_temperature, 210);
    EXPECT_EQ(e.standby_temperature, 175);
  }
  EXPECT_EQ(m.extruders[0].offset_x, 0);
  EXPECT_EQ(m.extruders[1].offset_x, 18);
  EXPECT_EQ(m.bed_temperature, 60);
  EXPECT_EQ(m.acceleration, 3000);
  EXPECT_EQ(m.jerk, 20);
  // The origin is the front-left corner: the object goes to the bed's centre.
  EXPECT_EQ(m.origin_x, 233 / 2.0);
  EXPECT_EQ(m.origin_y, 215 / 2.0);
  const auto t = pipeline::toolpath_settings(s, m);
  EXPECT_EQ(t.outer_wall_speed, 15);
  EXPECT_EQ(t.line_width, 0.35);
  EXPECT_EQ(pipeline::slice_options(s).layer_height, 0.1);
}

TEST(SettingsProfiles, GenericDualMarlinIsA175mmMarlinPrinter) {
  const Settings s = read_settings(options("generic-dual-marlin"));
  const gcode::Machine m = pipeline::machine(s);
  EXPECT_EQ(m.flavour, gcode::Flavour::marlin);
  EXPECT_EQ(m.width, 220);
  EXPECT_EQ(m.depth, 220);
  EXPECT_EQ(m.height, 250);
  for (const auto& e : m.extruders) {
    EXPECT_EQ(e.filament_diameter, 1.75);
    EXPECT_EQ(e.offset_x, 0);
    EXPECT_EQ(e.offset_y, 0);
    EXPECT_EQ(e.retraction_distance, 5);
    EXPECT_EQ(e.retraction_speed, 40);
  }
  // The start G-code heats with the G-code stage's placeholders; the array became lines.
  for (const char* placeholder : {"{bed_temperature}", "{initial_temperature_0}", "{initial_temperature_1}", "{first_tool}"}) {
    EXPECT_TRUE(contains(m.start_code, placeholder)) << placeholder;
  }
  EXPECT_TRUE(contains(m.start_code, "\nG28"));
  EXPECT_FALSE(m.end_code.empty());
}

TEST(SettingsProfiles, EveryShippedProfileMapsIntoEveryStageWithTheTowerOnTheBed) {
  const auto names = pipeline::shipped_profiles();
  EXPECT_NE(std::find(names.begin(), names.end(), "ultimaker3"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "generic-dual-marlin"), names.end());
  for (const auto& name : names) {
    SCOPED_TRACE(name);
    const Settings s = read_settings(options(name));
    EXPECT_FALSE(s.profile_name().empty());
    const gcode::Machine m = pipeline::machine(s);
    const auto t = pipeline::toolpath_settings(s, m);
    EXPECT_NO_THROW(pipeline::slice_options(s));
    EXPECT_NO_THROW(pipeline::hatch_settings(s));
    // Back in bed coordinates, the whole tower lies on the plate.
    const double x = t.prime_tower_x + m.origin_x, y = t.prime_tower_y + m.origin_y, half = t.prime_tower_size / 2;
    EXPECT_GE(x - half, 0);
    EXPECT_LE(x + half, m.width);
    EXPECT_GE(y - half, 0);
    EXPECT_LE(y + half, m.depth);
    // A profile by path loads the same as by name.
    Settings by_path;
    by_path.load_profile(profile_file(name));
    EXPECT_EQ(by_path.values(), s.values());
  }
}

TEST(SettingsProfiles, OverridesWinOverTheProfileAndRecordWhereTheyCameFrom) {
  const Settings s = read_settings(
      options("ultimaker3", {"extruder1.offset_x=20", "outer_wall_speed=12", "outer_wall_speed=13"}));
  EXPECT_EQ(s.number("extruder1.offset_x"), 20);
  EXPECT_EQ(s.number("outer_wall_speed"), 13);  // the last --set wins
  EXPECT_EQ(s.origins().at("extruder1.offset_x"), "--set extruder1.offset_x=20");
  EXPECT_EQ(s.origins().at("gcode_flavour"), profile_file("ultimaker3"));
  EXPECT_EQ(s.origin("layer_height"), "layer_height");  // untouched: at its default
  // Setting a value back to its default forgets the origin.
  Settings t = s;
  t.apply_override("gcode_flavour=marlin");
  EXPECT_EQ(t.origins().count("gcode_flavour"), 0u);
}

TEST(SettingsProfiles, TextMayBeGivenAsAnArrayOfLinesAndCommentsAreAllowed) {
  const std::string path = write_temp("lines.json", R"({
    // a comment
    "name": "lines", "settings": {"start_gcode": ["G28", "G1 Z5"], "machine_name": "x"}})");
  Settings s;
  s.load_profile(path);
  EXPECT_EQ(s.text("start_gcode"), "G28\nG1 Z5");
  EXPECT_EQ(s.profile_name(), "lines");
}

// --- errors ----------------------------------------------------------------------------

TEST(SettingsErrors, BadOverrideValuesNameTheAssignmentAndSayWhy) {
  Settings s;
  InputError e = error_of([&] { s.apply_override("layer_height=-1"); });
  EXPECT_EQ(e.path(), "--set layer_height=-1");
  EXPECT_EQ(e.reason(), "layer_height: -1 is outside 0.01..2 mm");

  for (const char* bad : {"layer_height=nan", "layer_height=NaN", "layer_height=inf", "layer_height=-inf",
                          "layer_height=", "layer_height=0.1cm", "layer_height=0x1", "layer_height=1,5",
                          "layer_height=mm"}) {
    e = error_of([&] { s.apply_override(bad); });
    EXPECT_EQ(e.path(), std::string("--set ") + bad);
    EXPECT_TRUE(contains(e.reason(), "layer_height: expected a finite number")) << e.reason();
  }
  e = error_of([&] { s.apply_override("wall_count=2.5"); });
  EXPECT_TRUE(contains(e.reason(), "whole number")) << e.reason();
  e = error_of([&] { s.apply_override("wall_count=0"); });
  EXPECT_EQ(e.reason(), "wall_count: 0 is outside 1..20");

  e = error_of([&] { s.apply_override("combing=maybe"); });
  EXPECT_EQ(e.path(), "--set combing=maybe");
  EXPECT_TRUE(contains(e.reason(), "combing: expected true or false")) << e.reason();
  for (const char* yes : {"true", "1", "yes", "on", "TRUE"}) {
    s.apply_override(std::string("combing=") + yes);
    EXPECT_TRUE(s.flag("combing")) << yes;
  }
  for (const char* no : {"false", "0", "no", "off"}) {
    s.apply_override(std::string("combing=") + no);
    EXPECT_FALSE(s.flag("combing")) << no;
  }

  e = error_of([&] { s.apply_override("gcode_flavour=Griffin"); });
  EXPECT_TRUE(contains(e.reason(), "gcode_flavour: 'Griffin' is not one of marlin, griffin")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "did you mean griffin?")) << e.reason();

  e = error_of([&] { s.apply_override("layer_height"); });
  EXPECT_EQ(e.reason(), "expected key=value");

  e = error_of([&] { s.apply_override("prime_tower_x=left"); });
  EXPECT_TRUE(contains(e.reason(), "expected auto or a finite number")) << e.reason();
  s.apply_override("prime_tower_x=100");
  EXPECT_EQ(s.number_or_auto("prime_tower_x"), 100.0);
  s.apply_override("prime_tower_x=auto");
  EXPECT_EQ(s.number_or_auto("prime_tower_x"), std::nullopt);
}

TEST(SettingsErrors, UnknownKeysSuggestTheNearestKnownOne) {
  Settings s;
  InputError e = error_of([&] { s.apply_override("layer_heigth=0.2"); });
  EXPECT_EQ(e.path(), "--set layer_heigth=0.2");
  EXPECT_EQ(e.reason(), "unknown setting 'layer_heigth' (did you mean layer_height?)");
  e = error_of([&] { s.apply_override("layer-height=0.2"); });
  EXPECT_TRUE(contains(e.reason(), "did you mean layer_height?")) << e.reason();
  // A per-extruder setting without its extruder names both.
  e = error_of([&] { s.apply_override("nozzle_diameter=0.6"); });
  EXPECT_TRUE(contains(e.reason(), "extruder0.nozzle_diameter or extruder1.nozzle_diameter")) << e.reason();
  // Nothing close: no wild guess.
  e = error_of([&] { s.apply_override("colour_of_the_sky=blue"); });
  EXPECT_FALSE(contains(e.reason(), "did you mean")) << e.reason();
}

TEST(SettingsErrors, SagTableMustListIncreasingPairs) {
  Settings s;
  s.apply_override("sag_table=0:0, 0.05:0.1,0.1:0.3");
  EXPECT_EQ(s.text("sag_table"), "0:0,0.05:0.1,0.1:0.3");
  const auto table = pipeline::hatch_settings(s).sag_table;
  ASSERT_EQ(table.size(), 3u);
  EXPECT_EQ(table[2][0], 0.1);
  EXPECT_EQ(table[2][1], 0.3);
  for (const char* bad : {"sag_table=0.1:0.2,0.05:0.3", "sag_table=0.1", "sag_table=a:b", "sag_table=-1:0", "sag_table=0:nan"}) {
    const InputError e = error_of([&] { s.apply_override(bad); });
    EXPECT_EQ(e.path(), std::string("--set ") + bad);
    EXPECT_TRUE(contains(e.reason(), "sag_table: ")) << e.reason();
  }
}

TEST(SettingsErrors, BadProfilesNameTheFile) {
  const auto expect_profile_error = [](const std::string& path, const std::string& part) {
    Settings s;
    const Settings before = s;
    const InputError e = error_of([&] { s.load_profile(path); });
    EXPECT_EQ(e.path(), path);
    EXPECT_TRUE(contains(e.reason(), part)) << e.reason();
    EXPECT_FALSE(contains(e.reason(), "\n")) << "one line";
    EXPECT_EQ(s.values(), before.values()) << "a failed profile changes nothing";
  };
  expect_profile_error(::testing::TempDir() + "settings_no_such_profile.json", "no such profile file");
  const std::string corrupt = write_temp("corrupt.json", "{\n  \"settings\": {\n    \"layer_height\": 0.1,\n  }\n}\n");
  expect_profile_error(corrupt, "not valid JSON");
  expect_profile_error(corrupt, "line 4, column 3");
  expect_profile_error(write_temp("array.json", R"({"settings": [1, 2]})"), "\"settings\" must be an object");
  expect_profile_error(write_temp("none.json", R"({"name": "x"})"), "no \"settings\"");
  expect_profile_error(write_temp("top.json", R"({"setings": {}})"), "unknown top-level key 'setings'");
  expect_profile_error(write_temp("unknown.json", R"({"settings": {"layer_height": 0.2, "layer_heigth": 0.2}})"),
                       "unknown setting 'layer_heigth' (did you mean layer_height?)");
  expect_profile_error(write_temp("type.json", R"({"settings": {"layer_height": "0.2"}})"),
                       "layer_height: expected a number, got a string");
  expect_profile_error(write_temp("bool.json", R"({"settings": {"combing": 1}})"), "combing: expected true or false");
  expect_profile_error(write_temp("range.json", R"({"settings": {"layer_height": 5}})"), "layer_height: 5 is outside 0.01..2 mm");
  expect_profile_error(write_temp("choice.json", R"({"settings": {"infill_pattern": "gyroid"}})"),
                       "infill_pattern: 'gyroid' is not one of lines, grid");
  expect_profile_error(write_temp("null.json", R"({"settings": {"machine_name": null}})"), "machine_name: expected");
  expect_profile_error(::testing::TempDir(), "folder");
}

TEST(SettingsErrors, UnknownProfileNamesListTheShippedOnes) {
  const InputError e = error_of([] { read_settings(options("ultimaker4")); });
  EXPECT_EQ(e.path(), "ultimaker4");
  EXPECT_TRUE(contains(e.reason(), "ultimaker3")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "generic-dual-marlin")) << e.reason();
  // With a '/' or ".json" it is a path, taken as given.
  const InputError f = error_of([] { read_settings(options("nowhere/ultimaker3")); });
  EXPECT_EQ(f.path(), "nowhere/ultimaker3");
}

// --- the stages' settings ----------------------------------------------------------------

TEST(StageSettings, DefaultsAreThePapersValues) {
  const Settings s;
  const hatch::HatchSettings h = pipeline::hatch_settings(s);
  EXPECT_EQ(h.sampling_mm, 0.1);
  EXPECT_EQ(h.static_offset_mm, 0.1);  // C
  EXPECT_EQ(h.sag_ratio, 1.6);         // A: a = A h / 2 = 0.08 mm at 0.1 mm
  EXPECT_EQ(h.diagonal_weight, 0.95);  // k
  EXPECT_EQ(h.max_slope_deg, 80);      // theta_max
  EXPECT_EQ(h.bevel_ratio, 1.1);       // b
  EXPECT_TRUE(h.sag_table.empty());
  EXPECT_TRUE(h.vertical);
  EXPECT_TRUE(h.diagonal);
  EXPECT_TRUE(h.even_layers_black);

  const gcode::Machine m = pipeline::machine(s);
  const toolpath::ToolpathSettings t = pipeline::toolpath_settings(s, m);
  EXPECT_EQ(t.hatch_line_distance, 0.7);  // d
  EXPECT_EQ(t.hatch_sampling, 0.4);       // s_h
  EXPECT_EQ(t.hatch_flow, 0.875);         // c
  EXPECT_EQ(t.outer_wall_speed, 15);
  EXPECT_EQ(t.line_width, 0.35);
  EXPECT_DOUBLE_EQ(t.infill_density, 0.10);
  EXPECT_DOUBLE_EQ(t.prime_tower_density, 0.20);
  EXPECT_EQ(t.black_extruder, 0);
  EXPECT_EQ(t.white_extruder, 1);

  const slice::SliceOptions o = pipeline::slice_options(s);
  EXPECT_EQ(o.layer_height, 0.1);
  EXPECT_EQ(o.first_layer_height, 0.1);
  EXPECT_EQ(o.plane_position, 0.5);
  EXPECT_EQ(m.fan_speed, 1.0);
}

TEST(StageSettings, PercentagesBecomeFractions) {
  Settings s;
  s.apply_override("infill_density=25");
  s.apply_override("prime_tower_density=40");
  s.apply_override("fan_speed=50");
  const gcode::Machine m = pipeline::machine(s);
  const auto t = pipeline::toolpath_settings(s, m);
  EXPECT_DOUBLE_EQ(t.infill_density, 0.25);
  EXPECT_DOUBLE_EQ(t.prime_tower_density, 0.40);
  EXPECT_DOUBLE_EQ(m.fan_speed, 0.5);
  EXPECT_EQ(error_of([&] { s.apply_override("infill_density=0.25x"); }).path(), "--set infill_density=0.25x");
  EXPECT_EQ(error_of([&] { s.apply_override("infill_density=150"); }).reason(), "infill_density: 150 is outside 0..100 %");
}

TEST(StageSettings, WithoutHatchingTheOutlinesStayAtTheSliceOutline) {
  Settings s;
  s.set("hatching", "false", "--no-hatching");
  const hatch::HatchSettings h = pipeline::hatch_settings(s);
  EXPECT_EQ(h.static_offset_mm, 0);
  EXPECT_FALSE(h.vertical);
  EXPECT_FALSE(h.diagonal);
  EXPECT_EQ(hatch::hatch_offset(0.0, 0.1, {0.3, 0, 0.95}, hatch::Colour::white, h), 0.0);
}

TEST(StageSettings, ThePrimeTowerMovesFromBedToLayerCoordinates) {
  Settings s;  // 220 x 220 bed, origin front-left: the object's centre at (110, 110)
  gcode::Machine m = pipeline::machine(s);
  EXPECT_EQ(m.origin_x, 110);
  EXPECT_EQ(m.origin_y, 110);
  auto t = pipeline::toolpath_settings(s, m);
  EXPECT_EQ(t.prime_tower_x, 220 - 25 - 110.0);  // auto: 25 mm inside the back-right corner
  EXPECT_EQ(t.prime_tower_y, 220 - 25 - 110.0);

  s.apply_override("object_x=-20");
  s.apply_override("object_y=5");
  s.apply_override("prime_tower_x=30");
  s.apply_override("prime_tower_y=40");
  m = pipeline::machine(s);
  EXPECT_EQ(m.origin_x, 90);
  EXPECT_EQ(m.origin_y, 115);
  t = pipeline::toolpath_settings(s, m);
  EXPECT_EQ(t.prime_tower_x, 30 - 90.0);
  EXPECT_EQ(t.prime_tower_y, 40 - 115.0);

  Settings centred;  // a bed whose (0, 0) is its centre
  centred.apply_override("machine_origin_at_center=true");
  m = pipeline::machine(centred);
  EXPECT_EQ(m.origin_x, 0);
  t = pipeline::toolpath_settings(centred, m);
  EXPECT_EQ(t.prime_tower_x, 110 - 25.0);
  EXPECT_EQ(t.prime_tower_y, 110 - 25.0);
}

TEST(StageSettings, SettingsThatDoNotFitTogetherAreRefused) {
  const auto refused = [](std::vector<std::string> overrides, const std::string& path, const std::string& part) {
    const Settings s = read_settings(options("", overrides));
    const InputError e = error_of([&] {
      pipeline::slice_options(s);
      pipeline::toolpath_settings(s, pipeline::machine(s));
    });
    EXPECT_EQ(e.path(), path);
    EXPECT_TRUE(contains(e.reason(), part)) << e.reason();
  };
  refused({"extruder1.colour=#333333"}, "--set extruder1.colour=#333333", "are equally light");
  refused({"line_width=1"}, "--set line_width=1", "line_width 1 mm does not suit extruder0.nozzle_diameter 0.4 mm");
  refused({"extruder1.nozzle_diameter=0.1"}, "--set extruder1.nozzle_diameter=0.1", "does not suit extruder1");
  refused({"min_speed=200"}, "--set min_speed=200", "min_speed 200 mm/s must be below max_speed 150 mm/s");
  refused({"prime_tower_x=215"}, "--set prime_tower_x=215", "leaves the bed");
  refused({"layer_height=0.5"}, "--set layer_height=0.5", "thicker than extruder0.nozzle_diameter");
  refused({"object_x=120"}, "--set object_x=120", "off the 220 mm wide bed");
  // The same tower position is fine without a tower.
  EXPECT_NO_THROW(pipeline::toolpath_settings(read_settings(options("", {"prime_tower_x=215", "prime_tower=false"})),
                                         pipeline::machine(Settings())));
}

// --- hatch3d settings ------------------------------------------------------------------

// The line of `text` that lists `key`.
std::string line_of(const std::string& text, const std::string& key) {
  const auto at = text.find(" " + key + " ");
  if (at == std::string::npos) return "";
  const auto begin = text.rfind('\n', at) + 1;
  return text.substr(begin, text.find('\n', at) - begin);
}

TEST(SettingsCli, ListsEveryKeyUnderItsSection) {
  const auto r = test::run_cli("settings");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const auto& info : settings::all_settings()) {
    EXPECT_FALSE(line_of(r.out, info.key).empty()) << info.key;
    EXPECT_TRUE(contains(r.out, "\n" + info.section + "\n")) << info.section;
  }
  const std::string line = line_of(r.out, "outer_wall_speed");
  EXPECT_TRUE(contains(line, "15 mm/s")) << line;
  EXPECT_TRUE(contains(line, "outer wall")) << line;
}

TEST(SettingsCli, JsonWithAProfileHasEveryKeyWithItsValue) {
  const auto r = test::run_cli("settings --json --profile ultimaker3 --set extruder1.offset_x=19");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), settings::all_settings().size());
  std::map<std::string, nlohmann::json> by_key;
  for (const auto& item : j) {
    for (const char* field : {"key", "section", "type", "value", "unit", "default", "meaning"}) {
      EXPECT_TRUE(item.contains(field)) << field;
    }
    by_key[item.at("key").get<std::string>()] = item;
  }
  EXPECT_EQ(by_key.at("gcode_flavour").at("value"), "griffin");
  EXPECT_EQ(by_key.at("gcode_flavour").at("default"), "marlin");
  EXPECT_EQ(by_key.at("extruder0.filament_diameter").at("value"), 2.85);
  EXPECT_EQ(by_key.at("extruder1.offset_x").at("value"), 19);
  EXPECT_EQ(by_key.at("extruder1.offset_x").at("set_by"), "--set extruder1.offset_x=19");
  EXPECT_EQ(by_key.at("layer_height").at("min"), 0.01);
  EXPECT_EQ(by_key.at("hatching").at("value"), true);
}

TEST(SettingsCli, OneKeyShowsItsValueRangeAndOrigin) {
  const auto r = test::run_cli("settings --set layer_height=0.2 layer_height");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "layer_height = 0.2 mm")) << r.out;
  EXPECT_TRUE(contains(r.out, "0.01..2 mm")) << r.out;
  EXPECT_TRUE(contains(r.out, "--set layer_height=0.2")) << r.out;
  const auto j = test::run_cli("settings --json gcode_flavour --profile generic-dual-marlin");
  ASSERT_EQ(j.code, 0) << j.err;
  EXPECT_EQ(nlohmann::json::parse(j.out).at("value"), "marlin");
}

TEST(SettingsCli, ErrorsAreOneLineWithExitCode2) {
  for (const std::string args : {"settings --profile ultimaker4", "settings --set layer_heigth=0.2", "settings layer_heigth",
                                 "settings --set layer_height=nan", "settings --profile /nonexistent/x.json",
                                 "settings --set extruder1.colour=#333333", "settings --set white_extruder=0",
                                 "settings --set extruder0.colour=black"}) {
    SCOPED_TRACE(args);
    const auto r = test::run_cli(args);
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_EQ(test::count(r.err, "\n"), 1u) << r.err;
  }
  EXPECT_TRUE(contains(test::run_cli("settings --profile ultimaker4").err, "error: ultimaker4: "));
  EXPECT_TRUE(contains(test::run_cli("settings layer_heigth").err, "did you mean layer_height?"));
  // The listing makes the checks a print makes: settings that cannot print are named.
  EXPECT_TRUE(contains(test::run_cli("settings --set extruder1.colour=#333333").err,
                       "error: --set extruder1.colour=#333333: "));
  // Settings of earlier versions say what replaced them.
  EXPECT_TRUE(contains(test::run_cli("settings --set white_extruder=0").err, "replaced by extruder0.colour and extruder1.colour"));
  EXPECT_TRUE(contains(test::run_cli("settings --set amplitude=0.1").err, "replaced by sag_ratio"));
  EXPECT_TRUE(contains(test::run_cli("settings --set extruder0.colour=black").err, "is not an sRGB colour #rrggbb"));
}

// --- values as people write them ---------------------------------------------------------

TEST(SettingValues, MayCarryTheirUnitAndABareFractionIsNoPercentage) {
  Settings s;
  s.set("infill_density", "20%", "test");
  EXPECT_EQ(s.number("infill_density"), 20);
  s.set("infill_density", " 15 % ", "test");
  EXPECT_EQ(s.number("infill_density"), 15);
  s.set("layer_height", "0.2mm", "test");
  EXPECT_EQ(s.number("layer_height"), 0.2);
  s.set("skin_angle", "30 deg", "test");
  EXPECT_EQ(s.number("skin_angle"), 30);
  s.set("prime_tower_x", "150 mm", "test");
  EXPECT_EQ(s.number_or_auto("prime_tower_x"), 150.0);
  s.set("infill_density", "0.5%", "test");  // said so: half a percent
  EXPECT_EQ(s.number("infill_density"), 0.5);
  // Each value prints as `hatch3d settings` shows it, and reads back.
  EXPECT_EQ(s.value_text("infill_density"), "0.5");
  const InputError bare = error_of([&] { s.set("infill_density", "0.2", "--set infill_density=0.2"); });
  EXPECT_EQ(bare.path(), "--set infill_density=0.2");
  EXPECT_TRUE(contains(bare.reason(), "write 20% for that share")) << bare.reason();
  const InputError other = error_of([&] { s.set("layer_height", "0.02cm", "--set layer_height=0.02cm"); });
  EXPECT_TRUE(contains(other.reason(), "expected a finite number (in mm)")) << other.reason();
  // Only the setting's own unit.
  EXPECT_THROW(s.set("layer_height", "0.2%", "test"), InputError);
  // And the same from a profile: 0.2 as a JSON number for a percentage is refused there too.
  const std::string path = testing::TempDir() + "fraction_profile.json";
  std::ofstream(path) << R"({"name": "x", "settings": {"infill_density": 0.2}})";
  const InputError p = error_of([&] { Settings t; t.load_profile(path); });
  EXPECT_EQ(p.path(), path);
  EXPECT_TRUE(contains(p.reason(), "infill_density: 0.2 would be 0.2 %")) << p.reason();
}

TEST(SettingValues, ColorIsTakenForColour) {
  Settings s;
  s.set("extruder1.color", "#ffffff", "--set extruder1.color=#ffffff");
  EXPECT_EQ(s.text("extruder1.colour"), "#ffffff");
  EXPECT_EQ(s.origin("extruder1.colour"), "--set extruder1.color=#ffffff");
  s.apply_override("first_layer_color=white");
  EXPECT_EQ(s.text("first_layer_colour"), "white");
  EXPECT_EQ(settings::key_of("extruder0.color"), "extruder0.colour");
  EXPECT_EQ(settings::key_of("no_such_color"), "no_such_color");
  const std::string path = testing::TempDir() + "color_profile.json";
  std::ofstream(path) << R"({"name": "x", "settings": {"extruder0.color": "#202020"}})";
  Settings t;
  t.load_profile(path);
  EXPECT_EQ(t.text("extruder0.colour"), "#202020");
}

// --- filament colours and the tone model --------------------------------------------------

TEST(FilamentColours, AreCanonicalAndMalformedOnesAreRefusedWhereTheyWereSet) {
  Settings s;
  s.set("extruder1.colour", "#F0F0EB", "test");
  EXPECT_EQ(s.text("extruder1.colour"), "#f0f0eb");
  EXPECT_TRUE(s.origins().empty());  // the default, written in capitals
  s.set("extruder0.colour", "1a2b3c", "test");  // the '#' may be left out
  EXPECT_EQ(s.text("extruder0.colour"), "#1a2b3c");
  EXPECT_DOUBLE_EQ(s.colour("extruder0.colour").g, 0x2b / 255.0);
  for (const std::string bad : {"#12345", "#1234567", "#ggggff", "white", "", "#ff ff ff"}) {
    SCOPED_TRACE(bad);
    const InputError e = error_of([&] { s.set("extruder0.colour", bad, "--set extruder0.colour=" + bad); });
    EXPECT_EQ(e.path(), "--set extruder0.colour=" + bad);
    EXPECT_TRUE(contains(e.reason(), "not an sRGB colour")) << e.reason();
  }
  // In a profile: a string, not a number or a list of lines.
  const std::string path = testing::TempDir() + "colour_profile.json";
  std::ofstream(path) << R"({"name": "x", "settings": {"extruder0.colour": ["#000000"]}})";
  const InputError p = error_of([&] { Settings t; t.load_profile(path); });
  EXPECT_EQ(p.path(), path);
  EXPECT_TRUE(contains(p.reason(), "extruder0.colour: expected a string")) << p.reason();
}

TEST(FilamentColours, TheDarkerOnePrintsTheBlackLayers) {
  const Settings defaults;
  const pipeline::Filaments d = pipeline::filaments(defaults);
  EXPECT_EQ(d.dark_extruder, 0);
  EXPECT_EQ(d.light_extruder, 1);
  const toolpath::ToolpathSettings t0 = pipeline::toolpath_settings(defaults, pipeline::machine(defaults));
  EXPECT_EQ(t0.black_extruder, 0);
  EXPECT_EQ(t0.white_extruder, 1);
  // White loaded in extruder 0: the tools swap roles, and the tone model gets the colours.
  const Settings swapped = read_settings(options("", {"extruder0.colour=#ffffff", "extruder1.colour=#102030"}));
  const pipeline::Filaments f = pipeline::filaments(swapped);
  EXPECT_EQ(f.dark_extruder, 1);
  EXPECT_EQ(f.light_extruder, 0);
  const toolpath::ToolpathSettings t1 = pipeline::toolpath_settings(swapped, pipeline::machine(swapped));
  EXPECT_EQ(t1.black_extruder, 1);
  EXPECT_EQ(t1.white_extruder, 0);
  const tone::ToneSettings tone = pipeline::tone_settings(swapped, texture::ToneSource::lightness);
  EXPECT_EQ(tone.light, (colour::Srgb{1, 1, 1}));
  EXPECT_EQ(colour::to_hex(tone.dark), "#102030");
  EXPECT_EQ(tone.model, tone::ToneModel::luminance);  // the default
  EXPECT_EQ(tone.range, tone::ToneRange::filaments);
  const tone::ToneSettings paper =
      pipeline::tone_settings(read_settings(options("", {"tone_model=paper", "tone_range=clip"})), texture::ToneSource::red);
  EXPECT_EQ(paper.model, tone::ToneModel::paper);
  EXPECT_EQ(paper.range, tone::ToneRange::clip);
  EXPECT_EQ(paper.source, texture::ToneSource::red);
}

}  // namespace
}  // namespace hatch3d

namespace hatch3d {
namespace {

// The command-line options that are settings take their name and help from the setting's table
// entry: every "(setting KEY: ...)" line of every printing command's help is the option --KEY
// with that setting's accepted values and default, so the help cannot say another range than the
// check applies or another default than a run records.
TEST(SettingTables, CommandLineOptionsThatAreSettingsTakeTheirHelpFromTheTables) {
  std::map<std::string, std::set<std::string>> seen;  // command -> keys
  for (const std::string command : {"slice", "slice-outlines", "hatch-outlines", "preview"}) {
    const auto help = test::run_cli(command + " --help");
    ASSERT_EQ(help.code, 0) << command;
    std::istringstream lines(help.out);
    std::string line, previous;
    while (std::getline(lines, line)) {
      const auto at = line.find("(setting ");
      if (at == std::string::npos) {
        previous = line;
        continue;
      }
      // A long option name and placeholder put the help on the next line.
      const std::string named = line.rfind("  --", 0) == 0 ? line : previous;
      const auto colon = line.find(": ", at);
      ASSERT_NE(colon, std::string::npos) << line;
      const std::string key = line.substr(at + 9, colon - at - 9);
      const settings::SettingInfo* info = settings::find_setting(key);
      ASSERT_NE(info, nullptr) << command << ": " << line;
      std::string option = "--" + key;
      for (char& c : option) c = c == '_' ? '-' : c;
      EXPECT_EQ(named.find("  " + option + " "), 0u) << command << ": " << named;
      EXPECT_NE(line.find(info->meaning.substr(1)), std::string::npos) << line;
      EXPECT_NE(line.find(settings::accepted_values(*info) + "; default " + info->default_value), std::string::npos) << line;
      seen[command].insert(key);
    }
  }
  // Every command that slices takes the same slicing options; hatch-outlines its hatching ones.
  for (const std::string command : {"slice", "slice-outlines", "hatch-outlines", "preview"}) {
    for (const char* key : {"layer_height", "first_layer_height", "plane_position", "max_gap", "tone_source", "default_grey"}) {
      EXPECT_EQ(seen[command].count(key), 1u) << command << " --help lacks the setting " << key;
    }
  }
  for (const char* key : {"sampling", "static_offset", "sag_ratio", "diagonal_weight", "max_slope", "bevel_ratio"}) {
    EXPECT_EQ(seen["hatch-outlines"].count(key), 1u) << key;
  }
}

}  // namespace
}  // namespace hatch3d
