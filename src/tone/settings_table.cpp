// SPDX-License-Identifier: GPL-3.0-or-later
// The tone model's settings, declared once (core/setting_table.h). The filaments' colours are
// the extruders' (gcode's table); the pipeline gives them to ToneSettings.
#include "tone/tone.h"

namespace hatch3d::tone {

const settings::Table<ToneSettings>& settings_table() {
  static const settings::Table<ToneSettings> table = [] {
    settings::Table<ToneSettings> t;
    t.section("tone");
    t.choice("tone_model", &ToneSettings::model, {{"luminance", ToneModel::luminance}, {"paper", ToneModel::paper}},
             "luminance: the white share that shows the target when the eye mixes the filaments' light (Murray-Davies); "
             "paper: the tone itself is the white share, as in the paper");
    t.choice("tone_range", &ToneSettings::range, {{"filaments", ToneRange::filaments}, {"clip", ToneRange::clip}},
             "how the texture's L* 0..100 maps into what the filaments show: filaments scales it linearly between their "
             "L*, clip keeps it and clips");
    t.text("calibration", &ToneSettings::calibration_file,
           "a tone calibration (tone.json from hatch3d calibrate fit): each surface gets the share its measured curve says "
           "shows the target (share 0 or 1 where it cannot); empty: the tone model alone");
    return t;
  }();
  return table;
}

}  // namespace hatch3d::tone
