// SPDX-License-Identifier: GPL-3.0-or-later
// Eq. 1 and 2 of DESIGN.md and their combination; layer colours; settings checks.
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "hatch/hatch.h"

namespace hatch3d::hatch {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The sag model f: the overhang (mm) that makes a bead sag by z (mm).
double overhang_for_sag(double z, double layer_height, const HatchSettings& s) {
  (void)layer_height;
  if (s.sag_table.empty()) return s.sag_ratio * z;  // f(z) = A z: a = A h / 2 follows from each layer's h
  const auto& t = s.sag_table;
  if (z <= t.front()[0]) return t.front()[0] > 0 ? t.front()[1] * z / t.front()[0] : t.front()[1];
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (z <= t[i][0]) {
      const double w = (z - t[i - 1][0]) / (t[i][0] - t[i - 1][0]);
      return t[i - 1][1] + w * (t[i][1] - t[i - 1][1]);
    }
  }
  return t.back()[1];
}

}  // namespace

void validate(const HatchSettings& s) {
  auto require = [](bool ok, const char* name, const char* reason) {
    if (!ok) throw InputError(name, reason);
  };
  require(std::isfinite(s.sampling_mm) && s.sampling_mm >= 0.001 && s.sampling_mm <= 10, "sampling_mm", "must lie in [0.001, 10] mm");
  require(std::isfinite(s.static_offset_mm) && std::abs(s.static_offset_mm) <= 5, "static_offset_mm", "must lie in [-5, 5] mm");
  require(std::isfinite(s.sag_ratio) && s.sag_ratio >= 0 && s.sag_ratio <= 20, "sag_ratio",
          "must lie in [0, 20] (mm of overhang per mm of sag)");
  require(std::isfinite(s.diagonal_weight) && s.diagonal_weight >= 0 && s.diagonal_weight <= 2, "diagonal_weight",
          "must lie in [0, 2]");
  require(s.max_slope_deg > 0 && s.max_slope_deg < 90, "max_slope_deg", "must lie in (0, 90) degrees");
  require(std::isfinite(s.bevel_ratio) && s.bevel_ratio > 1, "bevel_ratio", "must be greater than 1");
  for (std::size_t i = 0; i < s.sag_table.size(); ++i) {
    require(std::isfinite(s.sag_table[i][0]) && std::isfinite(s.sag_table[i][1]) && s.sag_table[i][0] >= 0 &&
                (i == 0 || s.sag_table[i][0] > s.sag_table[i - 1][0]),
            "sag_table", "must list (sag, overhang) pairs with increasing sag >= 0");
  }
}

Colour layer_colour(std::size_t layer_index, const HatchSettings& s) {
  const bool even = layer_index % 2 == 0;
  return even == s.even_layers_black ? Colour::black : Colour::white;
}

double vertical_offset(double L, double h, Colour colour, const HatchSettings& s) {
  const double x = 2 * L - 1;
  const double sign = x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0);
  return s.static_offset_mm + 0.5 * sign * overhang_for_sag(h * std::abs(x), h, s) * colour_sign(colour);
}

// Why |nz|. Layer i and i + 1 of a sloped surface have outlines a horizontal distance
// h |nz| / |n_xy| apart. Facing up, layer i shows its top band beyond the outline of layer i + 1
// above it; facing down, it shows its bottom band beyond the outline of layer i - 1 below it
// (seen from below). Moving a white layer out by dW and the black layers beside it in by dB widens
// the white bands by dW + dB on either side: the band a layer shows grows with its own offset,
// whichever way the surface faces. So the white share of the bands, (band_white) / (band_white +
// band_black) = 1/2 + (dW + dB) / (2 h |nz| / |n_xy|), is L for dW = dB = 1/2 (2L - 1) h |nz| / |n_xy|
// on both hemispheres; the signed nz of the paper's text would invert the tone facing down.
double diagonal_offset(double L, double h, const Vec3& n, Colour colour, const HatchSettings& s) {
  const double limit = std::tan(s.max_slope_deg * kPi / 180.0);
  const double horizontal = std::hypot(n[0], n[1]);
  const double rise = std::abs(n[2]);
  const double slope = horizontal > 0 ? std::min(rise / horizontal, limit) : (rise > 0 ? limit : 0.0);
  return s.static_offset_mm + 0.5 * (2 * L - 1) * h * slope * colour_sign(colour);
}

double hatch_offset(double L, double h, const Vec3& n, Colour colour, const HatchSettings& s) {
  const double c = s.static_offset_mm;
  double d = c;
  if (s.vertical) d += vertical_offset(L, h, colour, s) - c;
  if (s.diagonal) d += s.diagonal_weight * (diagonal_offset(L, h, n, colour, s) - c);
  return d;
}

CornerShift corner_shift(const Vec2& n_in, const Vec2& n_out, double d_in, double d_out) {
  const double c = n_in[0] * n_out[0] + n_in[1] * n_out[1];
  const double mean = 0.5 * (d_in + d_out), half = 0.5 * (d_in - d_out);
  CornerShift s;
  s.miter = {mean * (n_in[0] + n_out[0]) / (1 + c), mean * (n_in[1] + n_out[1]) / (1 + c)};
  if (half != 0) s.slide = {half * (n_in[0] - n_out[0]) / (1 - c), half * (n_in[1] - n_out[1]) / (1 - c)};
  return s;
}

Vec2 corner_offset(const Vec2& a, const Vec2& b, const Vec2& c, double d_ab, double d_bc) {
  const double lab = std::hypot(b[0] - a[0], b[1] - a[1]), lbc = std::hypot(c[0] - b[0], c[1] - b[1]);
  // Outward (right-hand) unit normals of A -> B and B -> C.
  const Vec2 n_in{(b[1] - a[1]) / lab, -(b[0] - a[0]) / lab}, n_out{(c[1] - b[1]) / lbc, -(c[0] - b[0]) / lbc};
  const CornerShift s = corner_shift(n_in, n_out, d_ab, d_bc);
  return {s.miter[0] + s.slide[0], s.miter[1] + s.slide[1]};
}

}  // namespace hatch3d::hatch
