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
#include <array>
#include <optional>
#include <string>
#include <vector>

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

// ---- Calibration: what one printer and filament pair really show -------------------------
// The model above is physics without the printer: optical dot gain, the beads' real sag, how a
// slope's bands are seen. A calibration print measures it: patches of requested white shares on
// walls, slopes and tops, photographed or measured; the fit (src/calibrate) gives one curve per
// surface, and slicing with it asks each surface for the share that shows the target there.

// A surface as the calibration sees it: its slope from horizontal (0 a top or a bottom, 90 a
// wall) and whether it faces up (its outside looks up) or down.
struct Surface {
  double slope_deg = 90;
  bool facing_up = true;
};
// The surface of a face with (not necessarily unit) normal n; a zero normal is a wall.
Surface surface_of_normal(const std::array<double, 3>& n);

// The L*/100 printed for each requested white share, on surfaces of one slope and facing:
// shares increasing in [0, 1], lightness non-decreasing (the fit makes it so).
struct CalibrationCurve {
  double slope_deg = 90;
  bool facing_up = true;
  std::vector<double> share, lightness;
};

struct Calibration {
  std::string source;  // the file it was read from, for messages
  std::vector<CalibrationCurve> curves;
  // The measured sag of eq. 1 (hatch::HatchSettings::sag_table): (sag z mm, overhang mm) rows, z
  // increasing, from the sag sweep; empty: not measured.
  std::vector<std::array<double, 2>> sag_table;
  bool has_curves() const { return !curves.empty(); }
};

// L*/100 printed with share f on `surface`: each curve linear between its points (its end values
// beyond them); between the two curves of the same facing whose slopes enclose the surface's
// (a wall at 90 and a top at 0 count for both facings), linear in the slope; beyond the flattest
// or steepest, that curve. Requires a non-empty calibration.
double calibrated_lightness(const Calibration& calibration, double share, const Surface& surface);
// The share in [0, 1] that shows L*/100 `lightness` on `surface` (the least such share where a
// curve is flat; 0 or 1 beyond what it shows).
double calibrated_share(const Calibration& calibration, double lightness, const Surface& surface);

// Reads a calibration (tone.json, as `hatch3d calibrate fit` writes it). Throws InputError(path,
// reason) for a missing file, bad JSON, or curves that are not increasing in share and
// non-decreasing in lightness within [0, 1].
Calibration read_calibration(const std::string& path);
// The JSON text of a calibration, with `extra` members (already JSON values) after the curves.
std::string calibration_json(const Calibration& calibration,
                             const std::vector<std::pair<std::string, std::string>>& extra = {});

struct ToneSettings {
  ToneModel model = ToneModel::luminance;
  ToneRange range = ToneRange::filaments;
  colour::Srgb dark = kDefaultDark, light = kDefaultLight;
  texture::ToneSource source = texture::ToneSource::lightness;  // what the tones are
  std::string calibration_file;  // the setting `calibration`: a tone.json, or empty
  Calibration calibration;       // read from it (the pipeline reads it); empty: the model alone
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
  // The share of the light filament in [0, 1] that eq. 1, 2, 4 and 5 print. With a calibration:
  // the share its curves say shows the target on a wall.
  double white_share(double tone) const;
  // The same on `surface`: with a calibration, from the curves of that slope and facing; without,
  // the model's share (the same on every surface).
  double white_share(double tone, const Surface& surface) const;
  bool calibrated() const { return settings_.calibration.has_curves(); }
  // Y the eye sees of a pattern with white share f: Murray-Davies.
  double luminance_of_share(double f) const { return y_dark_ + f * (y_light_ - y_dark_); }

  const ToneSettings& settings() const { return settings_; }
  // The range targets are mapped into: the filaments' L*/100, with a calibration too (the target
  // is what the texture should look like in these filaments; a surface whose curve cannot reach
  // it gets share 0 or 1, as near as it can).
  double dark_lightness() const { return l_dark_; }
  double light_lightness() const { return l_light_; }

 private:
  ToneSettings settings_;
  double y_dark_ = 0, y_light_ = 1, l_dark_ = 0, l_light_ = 1;
};

// The tone model's settings, declared once (settings_table.cpp).
const settings::Table<ToneSettings>& settings_table();

}  // namespace hatch3d::tone
