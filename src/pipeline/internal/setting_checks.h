// SPDX-License-Identifier: GPL-3.0-or-later
// What the pipeline's checks of several settings together share: numbers as settings write them,
// which setting to blame, and the bed's extent.
#pragma once
#include <initializer_list>
#include <string>

#include "settings/settings.h"

namespace hatch3d::pipeline::detail {

// Numbers in messages as settings write them ("0.4", not "0.400000").
inline std::string num(double v) { return settings::format_number(v); }

// The origin to name for a problem between several settings: the first one that was changed
// from its default (that is what the user did), else the first key.
inline std::string blame(const settings::Settings& s, std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    if (s.origins().count(key)) return s.origin(key);
  }
  return *keys.begin();
}

inline std::string extruder_key(int index, const std::string& name) {
  return "extruder" + std::to_string(index) + "." + name;
}

// The bed in bed coordinates (the machine's own: from 0, or centred on 0).
struct BedRange {
  double min_x, max_x, min_y, max_y;
};

inline BedRange bed_range(const settings::Settings& s) {
  const double w = s.number("machine_width"), d = s.number("machine_depth");
  if (s.flag("machine_origin_at_center")) return {-w / 2, w / 2, -d / 2, d / 2};
  return {0, w, 0, d};
}

}  // namespace hatch3d::pipeline::detail
