// SPDX-License-Identifier: GPL-3.0-or-later
// The slicing stage's settings, declared once (core/setting_table.h).
#include "slice/slice.h"

namespace hatch3d::slice {

const settings::Table<SliceOptions>& settings_table() {
  static const settings::Table<SliceOptions> table = [] {
    settings::Table<SliceOptions> t;
    t.section("mesh & slicing");
    t.number("layer_height", &SliceOptions::layer_height, "mm", 0.01, 2, "thickness of every layer after the first (h)");
    settings::SettingInfo first;
    first.key = "first_layer_height";
    first.type = settings::Type::text;
    first.unit = "mm";
    first.default_value = "auto";
    first.min = 0.01;
    first.max = 2;
    first.or_auto = true;
    first.meaning = "thickness of the first layer (auto: the layer height)";
    // After layer_height in the table: auto is the layer height just read.
    t.custom(
        first,
        [](const settings::Values& v, SliceOptions& o) {
          o.first_layer_height = v.number_or_auto("first_layer_height").value_or(o.layer_height);
        },
        [](const SliceOptions& o) { return settings::format_number(o.first_layer_height); });
    t.number("plane_position", &SliceOptions::plane_position, "", 0, 1, "where each layer is sliced: 0 its bottom, 1 its top");
    t.number("max_gap", &SliceOptions::max_gap_mm, "mm", 0, 10, "open outlines whose ends lie closer than this are closed");
    return t;
  }();
  return table;
}

}  // namespace hatch3d::slice
