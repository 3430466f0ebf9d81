// SPDX-License-Identifier: GPL-3.0-or-later
// The list of every setting: the stages' own tables (each stage's settings_table.cpp declares
// its settings once: key, field, unit, range, meaning; the default is its struct's), put
// together section by section. Defaults are the paper's (DESIGN.md, "Paper's experimental
// settings"); ranges refuse values no FDM printer uses (mostly unit mix-ups) but allow every
// real one.
#include <string>
#include <vector>

#include "gcode/gcode.h"
#include "hatch/hatch.h"
#include "settings/settings.h"
#include "slice/slice.h"
#include "texture/texture.h"
#include "tone/tone.h"
#include "toolpath/toolpath.h"

namespace hatch3d::settings {
namespace {

template <class S>
void append(std::vector<SettingInfo>& out, const Table<S>& table) {
  for (const auto& e : table.entries()) out.push_back(e.info);
}

// In the stages' order; a section gathers its settings wherever they are declared (travel has
// the toolpaths' combing and the machine's speeds), listed where the section first appears.
std::vector<SettingInfo> make_list() {
  std::vector<SettingInfo> declared;
  append(declared, slice::settings_table());
  append(declared, texture::settings_table());
  append(declared, tone::settings_table());
  append(declared, hatch::settings_table());
  append(declared, toolpath::settings_table());
  append(declared, gcode::settings_table());
  for (int i = 0; i < 2; ++i) append(declared, gcode::extruder_settings_table(i));
  std::vector<std::string> sections;
  for (const auto& info : declared) {
    bool known = false;
    for (const auto& s : sections) known = known || s == info.section;
    if (!known) sections.push_back(info.section);
  }
  std::vector<SettingInfo> list;
  for (const auto& section : sections) {
    for (const auto& info : declared) {
      if (info.section == section) list.push_back(info);
    }
  }
  return list;
}

}  // namespace

const std::vector<SettingInfo>& all_settings() {
  static const std::vector<SettingInfo> list = make_list();
  return list;
}

}  // namespace hatch3d::settings
