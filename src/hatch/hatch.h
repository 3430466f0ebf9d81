// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 4, hatching: each layer's outlines displaced per point from the texture's lightness
// and the surface slope (the paper's eq. 1-3, as checked in DESIGN.md), then resolved to the
// region of positive winding number.
//
// Input: a slice::LayerStack and a lightness function (usually texture::tone_at_uv through the
// segment's triangle and UV). Output: per layer, displaced outlines (before resolution, for
// pictures and statistics) and the resolved polygons with holes. Positive offset = outward
// (right of the travel of counter-clockwise outers and of clockwise holes alike).
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/arithmetic.h"
#include "core/setting_table.h"
#include "polygon/polygon.h"
#include "slice/slice.h"

namespace hatch3d::hatch {

using Vec2 = std::array<double, 2>;
using Vec3 = std::array<double, 3>;

enum class Colour { black, white };

// How the outline offsets of vertical and sloped surfaces are combined.
//  sum:  the paper's figure-1 prints: C + (eq. 1 - C) + k (eq. 2 - C), each for its own view
//        (eq. 1 from the side, eq. 2 from above), added.
//  seen: one offset from what the eye sees of the layers' steps from the viewing direction: each
//        layer shows its top band (the tread, widened by the offsets) and its side (the riser,
//        partly hidden by the sag of an overhanging layer above or hanging over the one below);
//        the offset is the one whose seen white share is L (seen_offset below).
enum class Blend { seen, sum };

struct HatchSettings {
  double sampling_mm = 0.1;      // distance between samples along outlines
  double static_offset_mm = 0.1;  // C
  // The material's sag model f (overhang that makes a bead sag by z): linear, f(z) = A z with
  // A = sag_ratio (1.6: 0.16 mm of overhang sags 0.1 mm), so eq. 1's largest offset is
  // a = A h / 2 for a layer of height h (the paper's 0.08 mm at 0.1 mm); or a measured table.
  double sag_ratio = 1.6;
  std::vector<std::array<double, 2>> sag_table;  // optional f: (sag z mm, overhang mm), increasing
  double diagonal_weight = 0.95;  // k
  double max_slope_deg = 80.0;    // theta_max: |nz / n_xy| is clamped at tan(theta_max)
  double bevel_ratio = 1.1;       // b > 1
  bool even_layers_black = true;  // layer parity decides the colour
  bool vertical = true;           // use eq. 1 (vertical hatching); seen: rely on the sag
  bool diagonal = true;           // use eq. 2 (diagonal hatching), weighted by k; seen: rely on the top bands
  Blend blend = Blend::seen;
  // seen: the elevation (degrees, -90..90, positive from above) the print is made to be seen
  // from, NaN: each surface from along its normal ("normal"); and the azimuth (degrees, the
  // preview's camera convention: 0 looks along +y at the -y face), NaN: every surface faced.
  double view_elevation_deg = std::numeric_limits<double>::quiet_NaN();
  double view_azimuth_deg = std::numeric_limits<double>::quiet_NaN();
  // How corners' collinearity and the resolution's decisions are made: exact, or the
  // floating-point baseline of robustness studies (core/arithmetic.h).
  Arithmetic arithmetic = Arithmetic::exact;
};

// Throws InputError(setting, reason) for absurd settings.
void validate(const HatchSettings& settings);

// The same settings without hatching: the outlines stay where the slicer put them (no static,
// vertical or diagonal offset of any kind). What "no hatching" means, written once.
HatchSettings without_hatching(HatchSettings settings);

Colour layer_colour(std::size_t layer_index, const HatchSettings& settings);
inline double colour_sign(Colour c) { return c == Colour::white ? 1.0 : -1.0; }

// Here, as in DESIGN.md's equations, L is the white share wanted at the point (tone::ToneMap's
// white_share of the texture's tone): what shows of the light filament.
// Eq. 1: C + 1/2 sgn(2L - 1) f(h |2L - 1|) s; with the linear model f(z) = A z this is
// C + a (2L - 1) s, a = A h / 2.
double vertical_offset(double white_share, double layer_height, Colour colour, const HatchSettings& settings);
// Eq. 2: C + 1/2 (2L - 1) h |nz| / |n_xy| s, with |nz / n_xy| clamped at tan(theta_max). The
// magnitude of nz, on surfaces facing down as up: see offsets.cpp.
double diagonal_offset(double white_share, double layer_height, const Vec3& normal, Colour colour,
                       const HatchSettings& settings);
// Blend::seen. A surface whose unit normal rises at phi (|nz| = sin phi; clamped at theta_max)
// has layer outlines s = h tan phi apart. Offsets +D/2 on white and -D/2 on black layers (about
// C) widen the white top bands to s + D and narrow the black ones to s - D; where a layer
// overhangs the one below by o, its outer side sags z(o) = min(o / A, h) (or the sag table's
// inverse). Seen from elevation E above the surface's horizon in the plane of its profile (E =
// phi for "normal"; surfaces facing down are mirrored), band widths project by sin E and side
// heights by cos E, so the white share seen is
//   1/2 + (D sin E + Z(D) cos E) / (2 (s sin E + h cos E))
// (seen from across its horizon or from behind, the part that is hidden is taken off: see
// offsets.cpp),
// Z(D) = sgn(D) z(|D| - s) facing up (only a layer pushed out beyond the step overhangs),
// Z(D) = z(s + D) - z(s - D) facing down (every layer overhangs the one below by s). This is
// linear in D between the sag's kinks, so the D that shows L is found exactly. It is eq. 1 for a
// vertical wall seen from the side (D = (2L - 1) A h) and eq. 2 with k = 1 seen from above
// (D = (2L - 1) s).
double seen_offset(double white_share, double layer_height, const Vec3& normal, Colour colour,
                   const HatchSettings& settings);
// The same in two steps, for the many samples of one outline segment: what depends only on the
// surface and the layer (the seen function at its kinks), then the offset for each white share.
// seen_offset(L, h, n, c, s) is seen_profile(h, n, s, p) then seen_offset(p, L, c, s), bit for
// bit. seen_profile fills `profile` in place (its vectors' memory is reused).
struct SeenProfile {
  bool seen = false;          // false: not seen from the view (or no hatching): the static offset
  double seen_per_layer = 0;  // P, what shows of one layer projected
  std::vector<double> at, g;  // offsets D at the kinks, increasing, and seen(D) there
};
void seen_profile(double layer_height, const Vec3& normal, const HatchSettings& settings, SeenProfile& profile);
double seen_offset(const SeenProfile& profile, double white_share, Colour colour, const HatchSettings& settings);
// The offset of the settings' blend: seen_offset, or the paper's sum C + (dv - C) w_v + (dd - C) k.
double hatch_offset(double white_share, double layer_height, const Vec3& normal, Colour colour,
                    const HatchSettings& settings);

// Eq. 3: the displacement of corner B between segments BA and BC offset by d_ab and d_bc:
// (d_ab |BA| BC + d_bc |BC| BA) / det[BA BC]. Undefined for collinear BA, BC (det = 0).
Vec2 corner_offset(const Vec2& a, const Vec2& b, const Vec2& c, double d_ab, double d_bc);

// Eq. 3 in a form without cancellation. With the unit outward normals n_in, n_out of the two
// segments and c = n_in . n_out, the displacement is the miter of the mean offset m,
// m (n_in + n_out) / (1 + c), plus a slide along the outline by the half difference h,
// h (n_in - n_out) / (1 - c): near a straight corner the slide grows like 2 h / angle, the miter
// stays near m. Equal offsets never slide (slide = 0).
struct CornerShift {
  Vec2 miter{}, slide{};
};
CornerShift corner_shift(const Vec2& n_in, const Vec2& n_out, double d_in, double d_out);

struct DisplaceStats {
  std::size_t samples = 0;
  std::size_t shortcut_corners = 0;  // inward corners whose nearby samples were dropped
  std::size_t bevelled_corners = 0;  // sharp outward corners cut at the bevel ratio
  std::size_t mean_offset_corners = 0;  // eq. 3 would slide them off their segments: mean offset
  std::size_t dropped_samples = 0;
  std::size_t collapsed_loops = 0;   // insets deeper than the outline is wide: dropped
  double min_offset = 0, max_offset = 0;  // over samples and corners
  std::size_t offsets_seen = 0;
};

// Adds b's counts to a and widens a's offset range by b's.
void accumulate(DisplaceStats& a, const DisplaceStats& b);

// One displaced outline: points in order, each with the slice segment it came from.
struct DisplacedLoop {
  std::vector<Vec2> points;
  std::vector<std::uint32_t> segment;  // per point: index into the slice loop's segments
};

// Offset of the outline at a point: segment index and parameter t in [0, 1] along it.
using OffsetAt = std::function<double(std::size_t segment, double t)>;

// Samples the loop every settings.sampling_mm (leftover distance carried across vertices),
// displaces each sample by offset(segment, t) along the segment's outward normal, and each
// vertex by eq. 3 from both neighbouring segments' offsets at it (collinear: their average;
// inward: shortcut; outward beyond the bevel ratio: bevelled). Stats are added to `stats`.
DisplacedLoop displace_loop(const slice::Loop& loop, const OffsetAt& offset, const HatchSettings& settings,
                            DisplaceStats& stats);

// A polygon with holes after resolution: outer counter-clockwise, holes clockwise. The
// geometry kernel's region type (src/polygon), under the name the hatched layers use.
using Region = polygon::Region;

struct HatchedLayer {
  std::size_t index = 0;
  double z = 0, z_bottom = 0, z_top = 0;
  Colour colour = Colour::black;
  std::vector<DisplacedLoop> displaced;
  std::vector<Region> regions;
  DisplaceStats stats;
  std::size_t resolved_rings = 0;  // rings after the positive-winding resolution
  std::size_t crossings = 0;       // pairs of displaced edges that met and were resolved
};

// The white share L in [0, 1] wanted at parameter t of a slice segment.
using LightnessAt = std::function<double(const slice::OutlineSegment& segment, double t)>;

// Hatches every layer (in parallel). Constant offsets (walls, skins, skirts) are the polygon
// stage's polygon::offset.
std::vector<HatchedLayer> hatch_layers(const slice::LayerStack& stack, const LightnessAt& lightness,
                                       const HatchSettings& settings);
// Only layers [begin, end) of the stack (each layer is hatched on its own).
std::vector<HatchedLayer> hatch_layers(const slice::LayerStack& stack, const LightnessAt& lightness,
                                       const HatchSettings& settings, std::size_t begin, std::size_t end);

// The hatching settings, declared once (settings_table.cpp): keys, ranges, meanings.
const settings::Table<HatchSettings>& settings_table();

}  // namespace hatch3d::hatch
