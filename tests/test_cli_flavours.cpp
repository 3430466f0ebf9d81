// SPDX-License-Identifier: GPL-3.0-or-later
// Firmware flavours and the shipped printer profiles: each profile's G-code, read back by
// printrun's gcoder with each tool's heater followed as that firmware sets it
// (tests/gcode_tools.py), changes tools in the flavour's form, has every tool at its print
// temperature whenever it extrudes and the tool it leaves at standby, stays inside the bed, and
// fills every placeholder; an unknown placeholder is one line, exit 2, no file.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "gcoder.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

nlohmann::json read_profile(const std::string& name) {
  std::ifstream in(test::project_data("profiles/" + name + ".json"));
  return nlohmann::json::parse(in);
}

nlohmann::json heaters(const std::string& gcode, const std::string& flavour) {
  const std::string out = gcode + ".tools.json";
  const std::string command = "python3 '" + std::string(HATCH3D_GCODE_TOOLS) + "' '" + gcode + "' " + flavour + " '" +
                              std::string(HATCH3D_PRINTRUN_PATH) + "' > '" + out + "'";
  if (std::system(command.c_str()) != 0) {
    ADD_FAILURE() << "gcode_tools.py failed on " << gcode;
    return nlohmann::json::object();
  }
  return nlohmann::json::parse(test::slurp(out));
}

// The non-comment lines of `text` that start with `word` (a command).
std::vector<std::string> commands(const std::string& text, const std::string& word) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.compare(0, word.size() + 1, word + " ") == 0 || line == word) out.push_back(line);
  return out;
}

class Profiles : public ::testing::TestWithParam<std::string> {};

TEST_P(Profiles, ToolChangesTemperaturesAndBedAsTheFirmwareNeeds) {
  HATCH3D_REQUIRE_PRINTRUN();
  const std::string name = GetParam();
  const nlohmann::json profile = read_profile(name);
  const nlohmann::json& s = profile.at("settings");
  const std::string flavour = s.at("gcode_flavour");
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string gcode = dir + "/cube.gcode";
  const test::CliRun run = test::run_cli("slice " + test::quoted(test::project_data("samples/cube/cube.obj")) + " --profile " + name +
                                         " --set layer_height=0.2 --set first_layer_height=0.2 -o " + test::quoted(gcode) + " -q");
  ASSERT_EQ(run.code, 0) << run.err;
  const std::string text = test::slurp(gcode);
  const nlohmann::json h = heaters(gcode, flavour);
  ASSERT_TRUE(h.contains("lowest_target_extruding"));
  // Both tools print, each at its print temperature (its first layer at the initial one, which
  // is at least that here) whenever it extrudes.
  for (const std::string tool : {"0", "1"}) {
    ASSERT_TRUE(h["lowest_target_extruding"].contains(tool)) << name << ": T" << tool << " never extrudes";
    const std::string key = "extruder" + tool + ".";
    const double print = s.value(key + "print_temperature", 210.0), initial = s.value(key + "initial_temperature", print);
    EXPECT_GE(h["lowest_target_extruding"][tool].get<double>(), std::min(print, initial)) << name << ": T" << tool << " extrudes cold";
  }
  // Every change leaves the old tool at its standby temperature.
  const auto& changes = h.at("old_tool_target_at_change");
  ASSERT_GE(changes.size(), 90u) << name;
  for (const auto& c : changes) {
    const std::string key = "extruder" + std::to_string(c[0].get<int>()) + ".standby_temperature";
    EXPECT_DOUBLE_EQ(c[1].get<double>(), s.value(key, 175.0)) << name << ": T" << c[0] << " not at standby after a change";
  }
  // Tool changes in the flavour's form: T<n> (Klipper's own macros), one per change and one to start.
  EXPECT_EQ(h["t_commands"].get<std::size_t>(), changes.size() + 1) << name;
  const auto& seen = h.at("commands");
  if (flavour == "reprapfirmware") {
    EXPECT_FALSE(seen.contains("M104") || seen.contains("M109")) << name << ": Marlin's heater commands in RepRapFirmware's file";
    EXPECT_GE(seen.value("M568", 0), 2 + static_cast<int>(changes.size()));
    EXPECT_GE(seen.value("M116", 0), static_cast<int>(changes.size()));
    EXPECT_NE(text.find("M568 P1 S"), std::string::npos);
  } else {
    EXPECT_FALSE(seen.contains("M568") || seen.contains("M116")) << name;
    // At a change Klipper's M109 names its tool (T<n> there is the printer's macro, which need not
    // leave the heater commands pointed at the new tool); Marlin's waits for the tool just selected.
    const std::vector<std::string> waits = commands(text.substr(text.find(";LAYER:0\n")), "M109");
    ASSERT_GE(waits.size(), changes.size());
    for (const std::string& w : waits) EXPECT_EQ(w.find(" T") != std::string::npos, flavour == "klipper") << name << ": " << w;
  }
  // The header says which firmware the file is for.
  const std::string header = flavour == "griffin" ? ";FLAVOR:Griffin" : flavour == "klipper" ? ";FLAVOR:Klipper"
                             : flavour == "reprapfirmware"                                    ? ";FLAVOR:RepRapFirmware"
                                                                                              : ";FLAVOR:Marlin";
  EXPECT_NE(text.find(header + "\n"), std::string::npos) << name;
  // Klipper's print_stats learns the layers (SET_PRINT_STATS_INFO, its G-Codes document): the
  // total before the first layer, then each layer from 1, as Mainsail and Fluidd show them.
  const std::vector<std::string> stats = commands(text, "SET_PRINT_STATS_INFO");
  if (flavour == "klipper") {
    const std::size_t layers = std::count_if(stats.begin(), stats.end(), [](const std::string& l) { return l.find("CURRENT_LAYER=") != std::string::npos; });
    const std::size_t count_at = text.find(";LAYER_COUNT:");
    ASSERT_NE(count_at, std::string::npos);
    const int total = std::atoi(text.c_str() + count_at + 13);
    ASSERT_FALSE(stats.empty());
    EXPECT_EQ(stats.front(), "SET_PRINT_STATS_INFO TOTAL_LAYER=" + std::to_string(total));
    EXPECT_LT(text.find("SET_PRINT_STATS_INFO TOTAL_LAYER="), text.find(";LAYER:0\n"));
    EXPECT_EQ(layers, static_cast<std::size_t>(total));
    EXPECT_EQ(stats.back(), "SET_PRINT_STATS_INFO CURRENT_LAYER=" + std::to_string(total));
  } else {
    EXPECT_TRUE(stats.empty()) << name << ": Klipper's command in another firmware's file";
  }
  // Placeholders filled; every move on the bed.
  EXPECT_EQ(h["unfilled_braces"].get<int>(), 0) << name;
  const auto& b = h.at("bbox");
  const bool centred = s.value("machine_origin_at_center", false);
  const double w = s.at("machine_width"), d = s.at("machine_depth"), z = s.at("machine_height");
  EXPECT_GE(b[0].get<double>(), centred ? -w / 2 : 0.0) << name;
  EXPECT_LE(b[1].get<double>(), centred ? w / 2 : w) << name;
  EXPECT_GE(b[2].get<double>(), centred ? -d / 2 : 0.0) << name;
  EXPECT_LE(b[3].get<double>(), centred ? d / 2 : d) << name;
  EXPECT_LE(b[5].get<double>(), z) << name;
}

INSTANTIATE_TEST_SUITE_P(Shipped, Profiles,
                         ::testing::Values("generic-dual-marlin", "ultimaker3", "ultimaker-s5", "idex-marlin", "klipper-toolchanger",
                                           "rrf-toolchanger"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(Flavours, ProfilesListsEveryShippedProfileWithItsFlavourAndBed) {
  const test::CliRun run = test::run_cli("profiles --json");
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::project_data("profiles"))) files += e.path().extension() == ".json";
  ASSERT_EQ(j.size(), files);
  for (const auto& p : j) {
    const nlohmann::json profile = read_profile(p.at("profile"));
    EXPECT_EQ(p.at("printer"), profile.at("name"));
    EXPECT_EQ(p.at("gcode_flavour"), profile.at("settings").value("gcode_flavour", "marlin"));
    EXPECT_FALSE(p.at("description").get<std::string>().empty());
  }
  const test::CliRun text = test::run_cli("profiles");
  EXPECT_NE(text.out.find("klipper-toolchanger: Tool changer (Klipper) (klipper, 300 x 300 x 300 mm"), std::string::npos) << text.out;
}

TEST(Flavours, AToolChangeMacroGetsItsPlaceholdersAndAnUnknownOneIsRefused) {
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string cube = test::quoted(test::project_data("samples/cube/cube.obj"));
  const std::string gcode = dir + "/macro.gcode";
  // A profile of the user's own: the Klipper tool changer with a macro of its own.
  nlohmann::json profile = read_profile("klipper-toolchanger");
  profile["settings"]["tool_change_gcode"] =
      "SELECT_TOOL T={next} PREVIOUS={previous} ; layer {layer} at z {z}\nM109 T{next} S{next_temperature}\nM104 T{previous} "
      "S{previous_standby_temperature}";
  std::ofstream(dir + "/mine.json") << profile.dump(2);
  const test::CliRun run = test::run_cli("slice " + cube + " --profile " + test::quoted(dir + "/mine.json") +
                                         " --set layer_height=0.2 --set first_layer_height=0.2 -o " + test::quoted(gcode) + " -q");
  ASSERT_EQ(run.code, 0) << run.err;
  const std::string text = test::slurp(gcode);
  // The new tool's first layer at its initial temperature (215 in this profile); the E reset after.
  EXPECT_NE(text.find("SELECT_TOOL T=1 PREVIOUS=0 ; layer 1 at z 0.4\nM109 T1 S215\nM104 T0 S175\nG92 E0\n"), std::string::npos);
  EXPECT_EQ(commands(text, "SELECT_TOOL").size(), commands(text, "M109").size() - 1);  // one per change; the start's own
  // An unknown placeholder: one line naming the setting and the known ones, nothing written.
  const std::string bad = dir + "/bad.gcode";
  const test::CliRun refused =
      test::run_cli("slice " + cube + " --set gcode_flavour=klipper --set 'tool_change_gcode=T{next} {nozzle}' -o " + test::quoted(bad));
  EXPECT_EQ(refused.code, 2);
  EXPECT_EQ(refused.err.rfind("error: tool_change_gcode: unknown placeholder {nozzle} (known: {previous}, {next}", 0), 0u) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(bad));
}

// The ;TYPE: of each layer's skin lines, in file order, with the layer they are on.
std::vector<std::pair<int, std::string>> skin_types(const std::string& text) {
  std::vector<std::pair<int, std::string>> out;
  std::istringstream in(text);
  int layer = -1;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(";LAYER:", 0) == 0) layer = std::atoi(line.c_str() + 7);
    if (line == ";TYPE:Top solid infill" || line == ";TYPE:Solid infill" || line == ";TYPE:SKIN") out.emplace_back(layer, line.substr(6));
  }
  return out;
}

// PrusaSlicer's and OrcaSlicer's viewers colour the top solid infill apart: the hatched top skin
// (the last layer of the cube, horizontally hatched) is it, every other skin solid infill; in
// Cura's style, which has no such type, all are SKIN; the report times the top skin on its own.
TEST(Viewers, TheHatchedTopSkinIsTopSolidInfillTheOtherSkinsSolidInfill) {
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string cube = test::quoted(test::project_data("samples/cube/cube.obj"));
  std::string texts[2];
  int k = 0;
  for (const char* style : {"prusa", "cura"}) {
    const std::string gcode = dir + "/" + style + ".gcode";
    const test::CliRun run = test::run_cli("slice " + cube + " --set layer_height=0.2 --set gcode_comments=" + style + " -o " +
                                           test::quoted(gcode) + " --report " + test::quoted(gcode + ".json") + " -q");
    ASSERT_EQ(run.code, 0) << run.err;
    texts[k++] = test::slurp(gcode);
    const nlohmann::json report = nlohmann::json::parse(test::slurp(gcode + ".json"));
    EXPECT_GT(report.at("time_per_feature_s").at("TOP-SKIN").get<double>(), 0) << style;
    EXPECT_GT(report.at("time_per_feature_s").at("SKIN").get<double>(), 0) << style;
  }
  const auto prusa = skin_types(texts[0]), cura = skin_types(texts[1]);
  ASSERT_FALSE(prusa.empty());
  int last = 0;
  for (const auto& [layer, type] : prusa) last = std::max(last, layer);
  for (const auto& [layer, type] : prusa) EXPECT_EQ(type, layer == last ? "Top solid infill" : "Solid infill") << "layer " << layer;
  ASSERT_EQ(cura.size(), prusa.size());
  for (const auto& [layer, type] : cura) EXPECT_EQ(type, "SKIN") << "layer " << layer;
}

}  // namespace
}  // namespace hatch3d
