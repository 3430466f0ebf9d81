// SPDX-License-Identifier: GPL-3.0-or-later
// The texture stage's settings, declared once (core/setting_table.h).
#include "texture/texture.h"

namespace hatch3d::texture {

const settings::Table<ToneOptions>& settings_table() {
  static const settings::Table<ToneOptions> table = [] {
    settings::Table<ToneOptions> t;
    t.section("mesh & slicing");
    std::vector<std::pair<std::string, ToneSource>> sources;
    for (ToneSource s : {ToneSource::lightness, ToneSource::luminance, ToneSource::red, ToneSource::green,
                         ToneSource::blue, ToneSource::alpha})
      sources.emplace_back(to_string(s), s);
    t.choice("tone_source", &ToneOptions::source, sources, "what of the texture's colour becomes the grey tone");
    t.number("default_grey", &ToneOptions::default_grey, "", 0, 1,
             "tone of faces with neither texture, vertex colour nor material colour");
    return t;
  }();
  return table;
}

}  // namespace hatch3d::texture
