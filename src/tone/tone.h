// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 2b, the tone model: what share of the light filament a point of the surface needs so
// that, seen from a normal distance, the print shows the texture's tone.
//
// Input: the two filaments' colours, the tone model and range, and what the texture stage's
// tones mean (texture::ToneSource). Output: a ToneMap that turns a tone in [0, 1] into the
// lightness the print should show (the target, within what the filaments can show) and into
// the white share f that eq. 1, 2, 4 and 5 print (DESIGN.md, "Tone").
//
// Physics. The eye (and any camera) averages light, not lightness: a pattern of the two
// filaments with a share f of the light one looks like the luminance
//   Y = (1 - f) Y_dark + f Y_light                                  (Murray-Davies),
// so the share that shows a target lightness L*_t is
//   f = (Y(L*_t) - Y_dark) / (Y_light - Y_dark).
// With #333333 and #f0f0eb (L* 21 and 95), half white shows L* 73, and L* 58, halfway between
// the filaments, needs f = 0.27. The paper used the lightness itself as f ("paper" model).
// Printed halftones also show optical dot gain (Yule-Nielsen), which this model leaves to a
// calibration print.
#pragma once
#include <optional>
#include <string>

#include "core/colour.h"
#include "core/setting_table.h"
#include "texture/texture.h"

namespace hatch3d::tone {

// luminance: f from the filaments' luminance (Murray-Davies), the default; paper: f = tone.
enum class ToneModel { luminance, paper };
// filaments: the texture's L* 0..100 scaled linearly onto [L*_dark, L*_light]; clip: L* kept
// and clipped to that range.
enum class ToneRange { filaments, clip };

// Throw InputError(what, reason) for unknown names.
ToneModel parse_tone_model(const std::string& text, const std::string& what = "tone_model");
ToneRange parse_tone_range(const std::string& text, const std::string& what = "tone_range");
const char* to_string(ToneModel model);
const char* to_string(ToneRange range);

constexpr colour::Srgb kDefaultDark{0x33 / 255.0, 0x33 / 255.0, 0x33 / 255.0};   // #333333
constexpr colour::Srgb kDefaultLight{0xf0 / 255.0, 0xf0 / 255.0, 0xeb / 255.0};  // #f0f0eb

struct ToneSettings {
  ToneModel model = ToneModel::luminance;
  ToneRange range = ToneRange::filaments;
  colour::Srgb dark = kDefaultDark, light = kDefaultLight;
  texture::ToneSource source = texture::ToneSource::lightness;  // what the tones are
};

// Which of two filament colours is the lighter: 0 or 1; nullopt when their luminances are equal
// (no tone can be made of them).
std::optional<int> lighter_of(const colour::Srgb& first, const colour::Srgb& second);

// The lightness (L*/100) of a tone as the target shows it: a lightness itself; L* of a
// luminance; L* of the sRGB grey of that value for a single channel.
double lightness_of_tone(double tone, texture::ToneSource source);

class ToneMap {
 public:
  // Throws std::invalid_argument unless `light` is lighter than `dark` (check with lighter_of).
  explicit ToneMap(const ToneSettings& settings = {});

  // L*/100 the print should show for a tone: mapped into [L*_dark, L*_light] by the range.
  double target_lightness(double tone) const;
  // Y of that lightness.
  double target_luminance(double tone) const { return colour::luminance_of_lightness(target_lightness(tone)); }
  // The share of the light filament in [0, 1] that eq. 1, 2, 4 and 5 print.
  double white_share(double tone) const;
  // Y the eye sees of a pattern with white share f: Murray-Davies.
  double luminance_of_share(double f) const { return y_dark_ + f * (y_light_ - y_dark_); }

  const ToneSettings& settings() const { return settings_; }
  double dark_lightness() const { return l_dark_; }
  double light_lightness() const { return l_light_; }

 private:
  ToneSettings settings_;
  double y_dark_ = 0, y_light_ = 1, l_dark_ = 0, l_light_ = 1;
};

// The tone model's settings, declared once (settings_table.cpp).
const settings::Table<ToneSettings>& settings_table();

}  // namespace hatch3d::tone
