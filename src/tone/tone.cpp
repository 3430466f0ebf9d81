// SPDX-License-Identifier: GPL-3.0-or-later
#include "tone/tone.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.h"

namespace hatch3d::tone {
using colour::clamp_unit;

ToneModel parse_tone_model(const std::string& text, const std::string& what) {
  if (text == "luminance") return ToneModel::luminance;
  if (text == "paper") return ToneModel::paper;
  throw InputError(what, "unknown tone model '" + text + "' (expected luminance or paper)");
}

ToneRange parse_tone_range(const std::string& text, const std::string& what) {
  if (text == "filaments") return ToneRange::filaments;
  if (text == "clip") return ToneRange::clip;
  throw InputError(what, "unknown tone range '" + text + "' (expected filaments or clip)");
}

const char* to_string(ToneModel model) { return model == ToneModel::paper ? "paper" : "luminance"; }
const char* to_string(ToneRange range) { return range == ToneRange::clip ? "clip" : "filaments"; }

std::optional<int> lighter_of(const colour::Srgb& first, const colour::Srgb& second) {
  const double a = colour::relative_luminance(first), b = colour::relative_luminance(second);
  if (a == b) return std::nullopt;
  return a > b ? 0 : 1;
}

double lightness_of_tone(double tone, texture::ToneSource source) {
  const double t = clamp_unit(tone);
  switch (source) {
    case texture::ToneSource::lightness: return t;
    case texture::ToneSource::luminance: return colour::lightness_of_luminance(t);
    default: return colour::lightness_of_luminance(colour::srgb_to_linear(t));
  }
}

ToneMap::ToneMap(const ToneSettings& s) : settings_(s) {
  y_dark_ = colour::relative_luminance(s.dark);
  y_light_ = colour::relative_luminance(s.light);
  if (!(y_light_ > y_dark_)) throw std::invalid_argument("ToneMap: the light filament is not lighter than the dark one");
  l_dark_ = colour::lightness_of_luminance(y_dark_);
  l_light_ = colour::lightness_of_luminance(y_light_);
}

double ToneMap::target_lightness(double tone) const {
  const double l = lightness_of_tone(tone, settings_.source);
  if (settings_.range == ToneRange::clip) return std::clamp(l, l_dark_, l_light_);
  return l_dark_ + l * (l_light_ - l_dark_);
}

double ToneMap::white_share(double tone, const Surface& surface) const {
  if (!calibrated()) return white_share(tone);
  return calibrated_share(settings_.calibration, target_lightness(tone), surface);
}

double ToneMap::white_share(double tone) const {
  if (calibrated()) return white_share(tone, Surface{});
  if (settings_.model == ToneModel::paper) return clamp_unit(tone);
  // The filaments' own lightness gives exactly 0 or 1 (L* -> Y -> L* would round them).
  const double l = target_lightness(tone);
  if (l <= l_dark_) return 0.0;
  if (l >= l_light_) return 1.0;
  return clamp_unit((colour::luminance_of_lightness(l) - y_dark_) / (y_light_ - y_dark_));
}

}  // namespace hatch3d::tone
