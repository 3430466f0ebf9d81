// SPDX-License-Identifier: GPL-3.0-or-later
// Appearance previews: what a print looks like, what its texture asks for, and how far apart
// the two are when seen from a viewing distance.
//
// Input: beads (read from G-code, or made from toolpath::LayerPlans without writing any), the
// filaments' colours, a textured mesh with its tones and tone map, a camera. Output: renders
// (shaded sRGB picture, unshaded albedo luminance and white share, coverage, normals, depth) on
// one pixel grid, a comparison of two renders after an eye model's blur, PNG files. Plain values;
// deterministic: the same input gives the same bytes.
//
// Physics: a pixel holds the mean linear luminance Y of the albedo its samples see, and the eye
// model blurs Y (light mixes, as in Murray-Davies: a pattern of the two filaments with a share f of
// the light one looks like (1 - f) Y_dark + f Y_light); only the blurred Y becomes L*.
//
// Coordinates are model millimetres (the mesh's frame after loading; G-code is moved back into
// it through the machine transform its ;SETTING lines describe), z up.
//
// Camera convention. A view is an azimuth AZ and an elevation EL in degrees. The eye looks at
// the model from the direction e = (sin AZ cos EL, -cos AZ cos EL, sin EL) (from the model
// towards the eye) with an orthographic projection; the picture's right is r = (cos AZ, sin AZ, 0)
// and its up is e x r. So AZ = 0, EL = 0 ("front") looks along +y at the model's -y face with
// +x to the right and +z up; "right" is AZ = 90 (the +x face, +y to the right), "back" 180,
// "left" 270, "top" EL = 90 (looking down, +x right, +y up), "iso" AZ = 45, EL = 35.264 (the
// front, right and top faces at once). Positive EL looks from above.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/colour.h"
#include "core/progress.h"
#include "mesh/mesh.h"
#include "texture/texture.h"
#include "tone/tone.h"
#include "toolpath/toolpath.h"

namespace hatch3d::render {

using Vec3 = std::array<double, 3>;

// ---------------------------------------------------------------------------------------------
// Beads

enum class BeadRole : std::uint8_t { part, prime_tower, skirt };

// One extruded segment. `from` and `to` are the nozzle's path, at the top of the bead: the
// cross-section (eq. 5: a stadium of width `width` and height `height` for width >= height, a
// circle of diameter `width` resting on the layer below for narrower beads) spans
// z - height .. z. mm, model coordinates; `tool` the extruder that printed it.
struct Bead {
  Vec3 from{}, to{};
  double width = 0, height = 0;
  int tool = 0;
  BeadRole role = BeadRole::part;
};

// Eq. 5 inverted: the width of a bead of cross-section `area` mm^2 and height `height` mm
// (area >= pi h^2 / 4: w = (area - pi h^2 / 4) / h + h; below: w = 2 sqrt(area / pi)).
double bead_width(double area, double height);

struct GcodeOptions {
  // For G-code without hatch3d's ;SETTING lines (another slicer's): these, and no transform.
  double filament_diameter = 1.75;  // mm, every tool
  ProgressCallback progress;
};

// What a G-code file holds, as a G-code reader sees it.
struct GcodeRead {
  std::vector<Bead> beads;  // in file order
  std::string source;       // the first ";Source: MESH" line's mesh, empty if none
  // Every ";Source:" line's mesh, each with the ";Placement:" line after it (empty if none): the
  // models of the plate, in order.
  std::vector<std::pair<std::string, std::string>> sources;
  std::vector<std::pair<std::string, std::string>> settings;  // ";SETTING key = value" lines, in order
  bool transformed = false;        // the machine transform was undone (hatch3d's settings were found)
  std::array<double, 2> origin{};  // bed position of the model's (0, 0) that was subtracted
  std::vector<std::array<double, 2>> nozzle_offset;  // per tool: added back (apply_nozzle_offsets)
  std::vector<double> filament_diameter;  // per tool seen (index = tool), mm
  // ;SETTING extruder0.colour and extruder1.colour (empty when not said or not a colour).
  std::array<std::optional<colour::Srgb>, 2> tool_colour;
  // Older hatch3d files say black_extruder and white_extruder instead; -1 when not said.
  int black_tool = -1, white_tool = -1;
  std::size_t layers = 0;                 // extrusion heights
  std::vector<double> volume_mm3;         // per tool: extruded, the sum over its beads
  std::vector<std::string> warnings;
};

// Reads G0/G1 (X Y Z E F), G2/G3 arcs (I J or R, as short chords), G20/G21, G28, G90/G91, G92,
// M82/M83 and T<n> tool changes; ";TYPE:" comments name the role (PRIME-TOWER / ...TOWER, SKIRT).
// A bead is a move with XY motion that pushes filament: cross-section = filament area x dE /
// length, width by eq. 5 inverted with height = the Z step of its layer (the first layer: its
// own Z); E is rounded in the file, so consecutive moves of one run shorter than 0.1 mm share
// the width of their group (volume kept). Retractions, primes and travels are no beads. Throws InputError(where or path, reason)
// for unreadable files, malformed or non-finite numbers and files without any extrusion.
GcodeRead parse_gcode(const std::string& text, const std::string& where, const GcodeOptions& options = {});
GcodeRead read_gcode(const std::string& path, const GcodeOptions& options = {});

// The colours of T0 and T1 as a G-code file says: its extruderN.colour settings; for an older
// hatch3d file, the default dark colour for its black_extruder and the light one for its
// white_extruder; otherwise (another slicer's file) the defaults, T0 dark and T1 light.
std::array<colour::Srgb, 2> tool_colours(const GcodeRead& read);

// The beads of one layer plan (width > 0 segments; z = the layer's z, height its height, tool
// its extruder; prime tower and skirt paths get their roles). Appended to `beads`; with `keep`,
// only the paths whose feature it accepts.
void append_plan_beads(const toolpath::LayerPlan& plan, std::vector<Bead>& beads,
                       bool (*keep)(toolpath::Feature) = nullptr);

// The features a thumbnail is drawn from: what shows from outside (outer walls and skins).
bool seen_in_thumbnail(toolpath::Feature feature);

// ---------------------------------------------------------------------------------------------
// Camera

struct View {
  double azimuth_deg = 0;
  double elevation_deg = 0;
};

// "front", "back", "left", "right", "top", "iso" or "AZ,EL" in degrees (EL in [-90, 90]).
// Throws InputError("--view", reason).
View parse_view(const std::string& text);

struct Box {
  Vec3 min{}, max{};
};

// Where the surface of the beads can be: their paths grown by half a width sideways and down by
// their heights. Prime tower and skirt only with `with_support`. Empty beads: an empty box
// (min > max).
Box bead_box(const std::vector<Bead>& beads, bool with_support);
Box mesh_box(const mesh::TexturedMesh& mesh);
Box unite(const Box& a, const Box& b);
Box grow(const Box& box, double margin_mm);

constexpr double kDefaultPxPerMm = 300 / 25.4;  // 300 dpi
constexpr double kMaxMegapixels = 100;

struct Camera {
  View view;
  double px_per_mm = kDefaultPxPerMm;
  Vec3 right{}, up{}, toward_eye{};  // unit vectors (see the convention above)
  double left = 0, top = 0;          // picture coordinates (mm along right / up) of the top-left corner
  int width = 0, height = 0;         // pixels; pixel (i, j) is column i, row j from the top
};

// The camera whose picture just covers `frame` (its 8 corners projected). Throws
// InputError("--px-per-mm", ...) for a resolution that is not positive and finite,
// InputError("--frame", ...) for an empty or non-finite box, and for a picture of more than
// kMaxMegapixels.
Camera make_camera(const View& view, double px_per_mm, const Box& frame);

// ---------------------------------------------------------------------------------------------
// Renders

// sRGB-encoded, 0..1: the one colour type of the project.
using Rgb = colour::Srgb;

// "#rrggbb" (or "rrggbb"); throws InputError(option, reason).
Rgb parse_rgb(const std::string& text, const std::string& option);

struct Shading {
  Rgb background{0.56, 0.62, 0.70};  // a blue grey, so that neither filament nor any tone hides in it
  double ambient = 0.3;              // the rest is diffuse from a light at the eye, 20 degrees above
  int supersampling = 3;             // samples per pixel along each axis (jittered): layers of
                                     // about a pixel would otherwise alias into moire bands
  ProgressCallback progress;
};

struct BeadStyle {
  // The two filaments (the darker prints the black layers: white share 0; the lighter 1), each
  // drawn in its colour, whose luminance is its albedo.
  int dark_tool = 0, light_tool = 1;
  Rgb dark = tone::kDefaultDark, light = tone::kDefaultLight;
  Rgb other{0.75, 0.45, 0.20};  // a tool that is neither: white share 0.5
  bool show_support = false;    // prime tower and skirt
  // Sag: a bead overhanging the layer below (one bead height lower) by o at its edge hangs that
  // side of its cross-section down by min(o / sag_ratio, height) (DESIGN.md eq. 1's linear model
  // f(z) = A z; A = 1.6: 0.16 mm of overhang sags 0.1 mm). Off: rigid eq. 5 beads.
  bool sag = true;
  double sag_ratio = 1.6;
};

// The style whose filaments are T0 and T1 in these colours: the darker (lower luminance) is the
// dark one. Throws InputError(where, reason) when both are equally light.
BeadStyle filament_style(const std::array<Rgb, 2>& tool_colours, const std::string& where);

// Every buffer has width * height entries, row-major from the top row.
struct Render {
  int width = 0, height = 0;
  std::vector<float> coverage;     // 0..1: share of the pixel's samples that see a surface
  // Mean over the covered samples, 0 where nothing is seen:
  std::vector<float> luminance;    // linear luminance Y of the albedo (a filament's colour; the
                                   // target's: Y of the lightness the tone map asks for)
  std::vector<float> white_share;  // 1 light filament, 0 dark, 0.5 another tool; the target's:
                                   // the share its tone map prints
  std::vector<std::array<float, 3>> normal;  // mean unit normal seen (model frame), 0 where none
  std::vector<float> depth;      // nearest surface, mm along toward_eye; -infinity where none
  std::vector<std::uint8_t> rgb; // shaded picture, 8-bit sRGB, 3 bytes per pixel
  bool covered(std::size_t i) const { return coverage[i] >= 0.5f; }
};

// Beads drawn as swept eq. 5 cross-sections with round joints, diffuse shading; with style.sag
// the side of a bead that overhangs the layer below hangs down over it. Prime tower and skirt
// beads only with style.show_support.
Render render_beads(const std::vector<Bead>& beads, const Camera& camera, const BeadStyle& style,
                    const Shading& shading = {});

// The textured mesh as the print should look: each sample's tone (texture::tone_at, as the
// hatching reads it) shown as the grey of tone_map.target_lightness (the texture mapped into what
// the two filaments can show), white share tone_map.white_share; normals are face normals.
Render render_mesh(const mesh::TexturedMesh& mesh, const texture::MeshTones& tones, const tone::ToneMap& tone_map,
                   const Camera& camera, const Shading& shading = {});

// The sRGB grey whose tone (under `source`) is `tone`, unmapped: a texture that shows that tone.
double grey_of_tone(double tone, texture::ToneSource source);

// ---------------------------------------------------------------------------------------------
// Comparison

// Surface classes by the target's normal: vertical within 10 degrees of horizontal, horizontal
// where the normal rises more than max_slope above horizontal (where eq. 2 hands over to
// horizontal hatching), diagonal between.
enum class SurfaceClass : std::uint8_t { none, vertical, diagonal, horizontal };
SurfaceClass surface_class(const std::array<float, 3>& normal, double max_slope_deg);

// Naesaenen's contrast sensitivity H(f) = exp(-f / (c ln L + d)), f in cycles per degree, as a
// low-pass filter of the picture seen from `viewing_distance_mm`.
struct EyeModel {
  double viewing_distance_mm = 300;
  double luminance_cd_m2 = 11;
  double c = 0.525, d = 3.91;
};

// The point spread of H: radially symmetric, a / (2 pi (a^2 + r^2)^(3/2)) with
// 2 pi a = (mm per degree at the distance) / (c ln L + d), sampled on the pixel grid (pixels near
// the centre integrated), truncated where the weight left outside is below 1 %, normalised to 1.
struct BlurKernel {
  double a_mm = 0;
  int radius_px = 0;
  std::vector<double> weights;  // (2 radius + 1)^2, row-major, sums to 1
};
// At most `max_radius_px` (a picture needs no more than its diagonal). Throws InputError for
// absurd values (a distance beyond 10 m, a non-positive resolution).
BlurKernel eye_kernel(const EyeModel& eye, double px_per_mm, int max_radius_px = 1024);

// Normalised convolution: sum k w v / sum k w, so that what is not covered (weight 0) does not
// darken or lighten the edges. Where sum k w is 0 the result is 0.
std::vector<float> blur(const std::vector<float>& values, const std::vector<float>& weights, int width, int height,
                        const BlurKernel& kernel);

struct ToneStats {
  std::size_t pixels = 0;
  std::optional<double> mae;          // mean |print - target|, both blurred
  std::optional<double> correlation;  // Pearson; empty when either side does not vary
  std::optional<double> target_mean, print_mean;
};

// Over the pixels both renders cover, and per surface class.
struct ToneMetrics {
  ToneStats all, vertical, diagonal, horizontal;
};

struct Comparison {
  int width = 0, height = 0;
  // L*/100 of the blurred luminance: what the eye sees (the physical tone).
  std::vector<float> target_seen, print_seen;
  // The blurred white share: the coverage the hatching makes (blind to how light mixes).
  std::vector<float> target_share_seen, print_share_seen;
  std::vector<std::uint8_t> compared;          // 1 where both renders cover the pixel
  std::vector<SurfaceClass> surface;           // per pixel, from the target's normals
  std::size_t target_pixels = 0, print_pixels = 0;  // covered by each
  ToneMetrics lightness;  // of target_seen and print_seen, L*/100: the headline
  ToneMetrics coverage;   // of the white shares
};

// Both renders' luminance and white share blurred (each with its own coverage as weight), the
// blurred luminance turned into L*/100, then compared where both cover. The renders must have
// the same size (the same camera). Throws std::invalid_argument.
// With a calibration, the print's seen lightness is instead its curve at the blurred white share,
// for the surface (slope, facing) of the mesh there: what the calibrated printer shows.
Comparison compare_renders(const Render& target, const Render& print, const BlurKernel& kernel, double max_slope_deg,
                           const tone::Calibration* calibration = nullptr);

// The metrics as a JSON object (text); `extra` entries (already JSON values) are added first.
// The top level is the lightness (L*/100) metric, "coverage" the white share's.
std::string comparison_json(const Comparison& comparison,
                            const std::vector<std::pair<std::string, std::string>>& extra = {});

// ---------------------------------------------------------------------------------------------
// Pictures

struct Image {
  int width = 0, height = 0;
  int channels = 3;  // 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA; 8 bits each, sRGB
  std::vector<std::uint8_t> pixels;
};

Image shaded_image(const Render& render);
// L*/100 of the albedo luminance as grey (x 255), alpha = coverage.
Image lightness_image(const Render& render);
// Labels on pictures: a 3 x 5 pixel font of our own (capitals, digits and - / . , ( ) : + * = %;
// lower case is drawn as capitals, other characters as spaces), each font pixel scale x scale
// picture pixels, 4 font pixels per character. RGB images only; drawn clipped to the image.
int text_width(const std::string& text, int scale);
void draw_text(Image& image, int x, int y, const std::string& text, int scale, const std::array<std::uint8_t, 3>& rgb);
// Fills [x0, x1) x [y0, y1), clipped to the image.
void fill_rect(Image& image, int x0, int y0, int x1, int y1, const std::array<std::uint8_t, 3>& rgb);

// Where comparison_image puts things, for panels of `width` x `height` pixels: the picture's
// size, each panel's top-left corner (target, print, tone error), and the font scale of its labels.
struct ComparisonLayout {
  int width = 0, height = 0;
  std::array<std::array<int, 2>, 3> panel{};
  int text_scale = 2;
  int scale_bar_top = 0;  // the error colours' scale bar, under the error panel
};
ComparisonLayout comparison_layout(int width, int height);

// target | print | tone error, side by side with gaps of the background colour, each labelled
// above; under the error panel a scale of its colours (-25 to +25 L*), under the others
// `caption` (what the view is, say). The error map is the L*/100 print seen minus target seen:
// white where they agree, red where the print is lighter, blue where darker, full colour at 0.25
// (25 L*); grey where only one covers, background where neither.
Image comparison_image(const Render& target, const Render& print, const Comparison& comparison, const Rgb& background,
                       const std::string& caption = "");

// The print as the comparison sees it (print_seen), alone: each covered pixel the sRGB grey of
// its seen lightness, the rest `background_lightness` (L*/100). 8-bit grey.
Image seen_image(const Comparison& comparison, const Render& print, double background_lightness = 0.3);

// The print's thumbnail: exactly width x height RGBA pixels, the part (no tower or skirt) from
// the iso view in the style's filament colours, centred and as large as fits, transparent around
// it (and all of it for beads that show no part).
Image thumbnail_image(const std::vector<Bead>& beads, const BeadStyle& style, int width, int height);
// Thumbnails of several sizes: a smaller one of the same shape as a larger one is that one's
// picture averaged down (in linear light), the rest drawn each.
std::vector<Image> thumbnail_images(const std::vector<Bead>& beads, const BeadStyle& style,
                                    const std::vector<std::array<int, 2>>& sizes);

// The bytes of an 8-bit sRGB PNG (with an sRGB chunk) of `image`; the same image, the same bytes.
// Throws InputError(where, reason).
std::string encode_png(const Image& image, const std::string& where);

// Writes an 8-bit sRGB PNG (with an sRGB chunk) through a temporary renamed over `path`.
// Throws InputError(path, reason).
void write_png(const std::string& path, const Image& image);

}  // namespace hatch3d::render
