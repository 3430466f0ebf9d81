// SPDX-License-Identifier: GPL-3.0-or-later
// Eq. 1 and 2 of DESIGN.md and their combination; layer colours; settings checks.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "hatch/hatch.h"

namespace hatch3d::hatch {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The sag model f: the overhang (mm) that makes a bead sag by z (mm).
double overhang_for_sag(double z, const HatchSettings& s) {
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

// The sag model inverted: how far (mm) the outer side of a bead that overhangs the layer below
// by o (mm) hangs down, at most the layer's height.
double sag_of_overhang(double o, double h, const HatchSettings& s) {
  if (!(o > 0)) return 0;
  double z = h;
  if (s.sag_table.empty()) {
    if (s.sag_ratio > 0) z = o / s.sag_ratio;
  } else {
    const auto& t = s.sag_table;  // (z, overhang) rows, z increasing
    if (o <= t.front()[1]) {
      z = t.front()[1] > 0 ? t.front()[0] * o / t.front()[1] : t.front()[0];
    } else {
      z = t.back()[0];
      for (std::size_t i = 1; i < t.size(); ++i) {
        if (o <= t[i][1]) {  // then t[i][1] > t[i - 1][1]: o lies beyond the previous row
          z = t[i - 1][0] + (o - t[i - 1][1]) / (t[i][1] - t[i - 1][1]) * (t[i][0] - t[i - 1][0]);
          break;
        }
      }
    }
  }
  return std::min(z, h);
}

}  // namespace

void validate(const HatchSettings& s) {
  settings_table().check(s);  // every number within its setting's range
  auto require = [](bool ok, const char* name, const char* reason) {
    if (!ok) throw InputError(name, reason);
  };
  require(std::isnan(s.view_elevation_deg) || (s.view_elevation_deg >= -90 && s.view_elevation_deg <= 90),
          "view_direction", "the elevation must lie in -90..90 deg (or be normal)");
  for (std::size_t i = 0; i < s.sag_table.size(); ++i) {
    require(std::isfinite(s.sag_table[i][0]) && std::isfinite(s.sag_table[i][1]) && s.sag_table[i][0] >= 0 &&
                s.sag_table[i][1] >= 0 && (i == 0 || s.sag_table[i][0] > s.sag_table[i - 1][0]),
            "sag_table", "must list (sag, overhang) pairs >= 0 with increasing sag");
  }
}

HatchSettings without_hatching(HatchSettings s) {
  s.static_offset_mm = 0;
  s.sag_ratio = 0;
  s.sag_table.clear();
  s.vertical = false;
  s.diagonal = false;
  return s;
}

Colour layer_colour(std::size_t layer_index, const HatchSettings& s) {
  const bool even = layer_index % 2 == 0;
  return even == s.even_layers_black ? Colour::black : Colour::white;
}

double vertical_offset(double L, double h, Colour colour, const HatchSettings& s) {
  const double x = 2 * L - 1;
  const double sign = x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0);
  return s.static_offset_mm + 0.5 * sign * overhang_for_sag(h * std::abs(x), s) * colour_sign(colour);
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

void seen_profile(double h, const Vec3& n, const HatchSettings& s, SeenProfile& profile) {
  profile.seen = false;
  if (!s.vertical && !s.diagonal) return;  // the static offset
  const double horizontal = std::hypot(n[0], n[1]);
  const double rise = std::abs(n[2]);
  const double max_slope = s.max_slope_deg * kPi / 180.0;
  const double phi = std::min(horizontal > 0 || rise > 0 ? std::atan2(rise, horizontal) : 0.0, max_slope);
  const bool facing_down = n[2] < 0;
  const double step = h * std::tan(phi);  // s: between consecutive outlines
  // The view in the plane of the surface's profile (its horizontal facing and z), mirrored when
  // it faces down: beta = the angle from the horizontal facing out towards the eye.
  double beta = phi;  // "normal": along the normal
  if (!std::isnan(s.view_elevation_deg)) {
    const double el = s.view_elevation_deg * kPi / 180.0;
    double out = std::cos(el), up = std::sin(el);  // no azimuth: the eye faces the surface
    if (!std::isnan(s.view_azimuth_deg) && horizontal > 0) {
      const double az = s.view_azimuth_deg * kPi / 180.0;  // the preview's camera convention
      out = (std::sin(az) * std::cos(el) * n[0] - std::cos(az) * std::cos(el) * n[1]) / horizontal;
    }
    beta = std::atan2(facing_down ? -up : up, out);
  }
  // What shows of one layer, projected (P), and what the design counts of the band (tread) and
  // of the side: towards the surface (0 <= beta <= 90) the bands and the sides; from across its
  // horizon (beta < 0: facing down seen from above) the sides only, their tops hidden behind the
  // layer that overhangs them by s, P = h cos E - s sin E; from behind (beta > 90) the bands only,
  // shadowed by the sides, P = s sin E - h cos E, the sag out of sight.
  double elevation = std::abs(beta), seen_per_layer = 0;
  bool sides_seen = true;
  if (beta >= 0 && beta <= kPi / 2) {
    seen_per_layer = step * std::sin(elevation) + h * std::cos(elevation);
  } else if (beta < 0 && beta > -kPi / 2) {
    seen_per_layer = h * std::cos(elevation) - step * std::sin(elevation);
  } else if (beta > kPi / 2) {
    elevation = kPi - beta;
    seen_per_layer = step * std::sin(elevation) - h * std::cos(elevation);
    sides_seen = false;
  }
  if (!(seen_per_layer > 1e-9 * h)) return;  // not seen from there
  const double sin_e = std::sin(elevation), cos_e = std::cos(elevation);
  const double tread = s.diagonal ? sin_e : 0.0;  // what the design relies on
  const double side = s.vertical && sides_seen ? cos_e : 0.0;
  const auto sag = [&](double o) { return sag_of_overhang(o, h, s); };
  const auto seen = [&](double d) {  // 2 P (white share - 1/2) for a white-minus-black offset d
    const double z = facing_down ? sag(step + d) - sag(step - d) : (d >= 0 ? sag(d - step) : -sag(-d - step));
    return d * tread + z * side;
  };
  // Piecewise linear between the sag's kinks (overhangs 0, the table's rows, full sag), mapped to
  // D; found exactly between the two kinks that bracket the target.
  const double full_sag = std::max(overhang_for_sag(h, s), 0.0);
  const double cap = 2 * (step + h) + full_sag;
  std::vector<double>& at = profile.at;
  at.assign({-cap, 0.0, cap});
  const auto kink = [&](double o) {
    for (const double d : {step + o, -(step + o), o - step, step - o})
      if (std::abs(d) < cap) at.push_back(d);
  };
  kink(0.0);
  kink(full_sag);
  for (const auto& row : s.sag_table) kink(row[1]);
  std::sort(at.begin(), at.end());
  std::vector<double>& g = profile.g;
  g.resize(at.size());
  for (std::size_t i = 0; i < at.size(); ++i) g[i] = seen(at[i]);
  profile.seen = true;
  profile.seen_per_layer = seen_per_layer;
}

double seen_offset(const SeenProfile& profile, double L, Colour colour, const HatchSettings& s) {
  if (!profile.seen) return s.static_offset_mm;
  const std::vector<double>& at = profile.at;
  const std::vector<double>& g = profile.g;
  const double target = (2 * L - 1) * profile.seen_per_layer;
  // seen() does not decrease: the D that show the target form an interval [first, last] (more
  // than a point where the sag or the bands do not change, e.g. a vertical wall seen from the
  // side at L = 1/2); the offset nearest to none is taken.
  double first = at.back(), last = at.front();
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (g[i] >= target) {
      first = i == 0 || g[i] == g[i - 1] ? at[i] : at[i - 1] + (target - g[i - 1]) / (g[i] - g[i - 1]) * (at[i] - at[i - 1]);
      break;
    }
  }
  for (std::size_t i = at.size(); i-- > 0;) {
    if (g[i] <= target) {
      last = i + 1 == at.size() || g[i] == g[i + 1] ? at[i]
                                                     : at[i] + (target - g[i]) / (g[i + 1] - g[i]) * (at[i + 1] - at[i]);
      break;
    }
  }
  // (Roundings can leave first a hair beyond last where the interval is one point.)
  const double d = std::clamp(0.0, std::min(first, last), std::max(first, last));
  return s.static_offset_mm + 0.5 * d * colour_sign(colour);
}


double seen_offset(double L, double h, const Vec3& n, Colour colour, const HatchSettings& s) {
  thread_local SeenProfile profile;  // its vectors' memory kept from call to call
  seen_profile(h, n, s, profile);
  return seen_offset(profile, L, colour, s);
}

double hatch_offset(double L, double h, const Vec3& n, Colour colour, const HatchSettings& s) {
  if (s.blend == Blend::seen) return seen_offset(L, h, n, colour, s);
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
