// SPDX-License-Identifier: GPL-3.0-or-later
// Colour science every stage shares, written once: sRGB encoding (IEC 61966-2-1), relative
// luminance Y (Rec. 709 primaries, D65 white) and CIE 1976 lightness L*, here as L*/100 in
// [0, 1]; "#rrggbb" colours as settings and options write them.
//
// Input: sRGB-encoded components in [0, 1] (out-of-range and NaN components are clamped), or
// luminance / lightness values. Output: the converted value. Plain functions, no state.
#pragma once
#include <optional>
#include <string>

namespace hatch3d::colour {

// An sRGB-encoded colour, components in [0, 1].
struct Srgb {
  double r = 0, g = 0, b = 0;
  friend bool operator==(const Srgb& a, const Srgb& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
};

// x clamped to [0, 1]; NaN (an HDR image's, an odd material value) becomes 0, so what follows
// never sees a negative base and every result is finite.
inline double clamp_unit(double x) {
  if (!(x > 0.0)) return 0.0;
  return x < 1.0 ? x : 1.0;
}

// Component decoding and encoding (the curve with its linear segment near black).
double srgb_to_linear(double encoded);
double linear_to_srgb(double linear);

// Relative luminance Y in [0, 1] of an sRGB colour: 0.2126 R + 0.7152 G + 0.0722 B, linearised.
double relative_luminance(const Srgb& colour);

// CIE L*/100 of luminance Y (Yn = 1), and back; both with the linear segment below
// Y = (6/29)^3, so they are exact inverses on [0, 1].
double lightness_of_luminance(double y);
double luminance_of_lightness(double lightness);

// "#rrggbb" (the '#' may be left out; either case). nullopt for anything else.
std::optional<Srgb> parse_hex(const std::string& text);
// "#rrggbb", lower case; components are rounded to bytes.
std::string to_hex(const Srgb& colour);

}  // namespace hatch3d::colour
