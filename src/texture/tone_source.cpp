// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.h"
#include "texture/texture.h"

namespace hatch3d::texture {

ToneSource parse_tone_source(const std::string& text) {
  if (text == "lightness") return ToneSource::lightness;
  if (text == "luminance") return ToneSource::luminance;
  if (text == "red") return ToneSource::red;
  if (text == "green") return ToneSource::green;
  if (text == "blue") return ToneSource::blue;
  if (text == "alpha") return ToneSource::alpha;
  throw InputError("--tone-source", "unknown tone source '" + text +
                                        "' (expected lightness, luminance, red, green, blue or alpha)");
}

const char* to_string(ToneSource source) {
  switch (source) {
    case ToneSource::lightness: return "lightness";
    case ToneSource::luminance: return "luminance";
    case ToneSource::red: return "red";
    case ToneSource::green: return "green";
    case ToneSource::blue: return "blue";
    case ToneSource::alpha: return "alpha";
  }
  return "lightness";
}

}  // namespace hatch3d::texture
