// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 2, texture sampling: the lightness L in [0, 1] of any point of a TexturedMesh.
//
// Input: a TexturedMesh (its materials, textures, UVs, vertex colours) and ToneOptions.
// Output: MeshTones, which holds every image once as a tone buffer (ToneImage), and answers
// tone_at(triangle, barycentric) without touching the file system again.
// Conventions (OBJ and glTF agree once v is flipped): u right, v up, image row 0 at v = 1,
// pixel centres at ((i + 0.5) / W, 1 - (j + 0.5) / H); bilinear, repeat wrapping outside [0, 1].
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/setting_table.h"
#include "mesh/mesh.h"

namespace hatch3d::texture {

// What "lightness" means: CIE L*/100 of the sRGB colour (default), Rec. 709 relative luminance
// of the linearised colour, or one channel as stored.
enum class ToneSource { lightness, luminance, red, green, blue, alpha };

// "lightness" | "luminance" | "red" | "green" | "blue" | "alpha"; throws InputError.
ToneSource parse_tone_source(const std::string& text);
const char* to_string(ToneSource source);

// Tone of one sRGB-encoded colour with components in [0, 1].
double tone_of_color(const mesh::Rgba& srgb, ToneSource source);

// A tone image: width * height tones in [0, 1], row-major, row 0 at the top (v = 1). Held as
// one float per pixel (`tone`), or, where the image has at most 65536 distinct tones (8-bit grey
// has 256, a colour texture mostly a few thousand), as an index per pixel into `levels`: a byte
// (`code8`, up to 256 levels) or two (`code16`). A quarter or half of the memory, and the very
// same floats: pixel_tone reads a pixel whichever way it is held.
struct ToneImage {
  int width = 0;
  int height = 0;
  std::vector<float> tone;            // per pixel, when the image is not coded
  std::vector<float> levels;          // coded: the distinct tones
  std::vector<std::uint8_t> code8;    // coded, up to 256 levels: per pixel, an index into levels
  std::vector<std::uint16_t> code16;  // coded, more levels: per pixel, an index into levels
};

// Whether the image holds all its width * height pixels (one way or the other).
bool has_pixels(const ToneImage& image);
// The tone of pixel k (row-major); k < width * height of an image that has_pixels.
inline float pixel_tone(const ToneImage& image, std::size_t k) {
  if (!image.code8.empty()) return image.levels[image.code8[k]];
  if (!image.code16.empty()) return image.levels[image.code16[k]];
  return image.tone[k];
}
// Every pixel's tone, row-major (for tests and tools).
std::vector<float> pixel_tones(const ToneImage& image);

// Reads an image (file or embedded bytes) with OpenImageIO and converts it to tones, each pixel's
// colour multiplied by `tint` (a material's base colour factor) first. Throws InputError(path or
// texture name, reason) when the image cannot be read.
ToneImage load_tone_image(const mesh::TextureRef& texture, ToneSource source,
                          const mesh::Rgba& tint = {1.0, 1.0, 1.0, 1.0});

// A photo (or scan) as lightness: each pixel's CIE L*/100 of its relative luminance, from
// sRGB-encoded values unless the file says they are linear light (a PNG with gAMA 1 and no sRGB
// or ICC chunk, OpenEXR, HDR, PFM); and whether a channel is clipped (at the top of its range,
// so that the light there is not known). Row 0 at the top. Throws InputError(path, reason).
struct Photo {
  int width = 0, height = 0;
  std::vector<float> lightness;
  std::vector<std::uint8_t> clipped;  // 1 where a channel is at 254.5 / 255 or above
  bool linear = false;                // the file's values were linear light
};
Photo load_photo(const std::string& path);

// Bilinear sample at (u, v) with repeat wrapping. The image must not be empty.
double sample_bilinear(const ToneImage& image, double u, double v);

struct ToneOptions {
  ToneSource source = ToneSource::lightness;
  double default_grey = 0.5;  // tone of faces with neither texture, vertex colour nor material
};

// Where each triangle's tone comes from, in priority order.
enum class ToneOrigin : std::uint8_t { texture, vertex_color, base_color, default_grey };

struct ToneStats {
  std::size_t from_texture = 0;
  std::size_t from_vertex_color = 0;
  std::size_t from_base_color = 0;
  std::size_t from_default_grey = 0;
};

struct TextureInfo {
  std::string name;
  std::string path;  // empty for embedded images
  int width = 0;     // 0 when the image could not be read
  int height = 0;
  bool loaded = false;
};

// Tones of a whole mesh, prepared once: images decoded, origins decided per triangle.
struct MeshTones {
  ToneOptions options;
  std::vector<ToneImage> material_images;  // per material; empty image = no usable texture
  std::vector<double> material_tone;       // per material: tone of its base colour
  std::vector<double> vertex_tone;         // per vertex, empty if no vertex colours
  std::vector<ToneOrigin> origin;          // per triangle
  std::vector<TextureInfo> textures;       // per TexturedMesh::textures entry
  ToneStats stats;
  std::vector<std::string> warnings;       // e.g. a missing texture: that material uses its colour
};

// Decodes every texture the mesh uses. A missing or unreadable texture is a warning: its
// material falls back to its base colour. Never throws for image problems.
MeshTones prepare_tones(const mesh::TexturedMesh& mesh, const ToneOptions& options = {});

// Lightness at a point of triangle `t` given by barycentric coordinates (summing to 1) of its
// three corners. UVs (or vertex tones) are interpolated with the same weights.
double tone_at(const MeshTones& tones, const mesh::TexturedMesh& mesh, std::uint32_t t,
               const std::array<double, 3>& barycentric);

// Lightness of triangle `t` at an already interpolated UV (for stages that interpolate UVs
// along outline segments). Non-textured triangles return their flat tone (vertex tones averaged).
double tone_at_uv(const MeshTones& tones, const mesh::TexturedMesh& mesh, std::uint32_t t,
                  const mesh::Vec2& uv);

constexpr std::uint32_t kNoTriangle = 0xffffffffu;

// Where a vertical ray meets the surface: for skins, which see the surface straight above or
// below them (horizontal hatching reads the texture there, with tone_at at the hit).
struct SurfaceHit {
  std::uint32_t triangle = kNoTriangle;
  std::array<double, 3> barycentric{};  // of the triangle's corners, at the hit
  double z = 0;
};

// Vertical rays against a mesh: triangles bucketed by their xy bounding boxes on a uniform grid.
// Thread-safe after construction; keeps a reference to `mesh`, which must outlive it.
class VerticalProbe {
 public:
  explicit VerticalProbe(const mesh::TexturedMesh& mesh);
  // The nearest triangle met by the ray from (x, y, z) upward (or downward), at or beyond z;
  // triangles seen edge-on (vertical) are not hit. kNoTriangle triangle if nothing is met.
  SurfaceHit first_hit(double x, double y, double z, bool upward) const;

 private:
  const mesh::TexturedMesh* mesh_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_begin_, cell_triangles_;
};

// The texture stage's settings, declared once (settings_table.cpp).
const settings::Table<ToneOptions>& settings_table();

}  // namespace hatch3d::texture
