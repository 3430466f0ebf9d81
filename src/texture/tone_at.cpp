// SPDX-License-Identifier: GPL-3.0-or-later
#include <stdexcept>
#include <string>

#include "texture/texture.h"

namespace hatch3d::texture {
namespace {

double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

void check_triangle(const MeshTones& tones, std::uint32_t t) {
  if (t >= tones.origin.size())
    throw std::out_of_range("tone_at: triangle " + std::to_string(t) + " of " +
                            std::to_string(tones.origin.size()));
}

}  // namespace

// Barycentric weights slightly outside [0, 1] (points on edges, rounding) can push an
// interpolated vertex tone past the corner tones, hence the clamp.
double tone_at(const MeshTones& tones, const mesh::TexturedMesh& mesh, std::uint32_t t,
               const std::array<double, 3>& b) {
  check_triangle(tones, t);
  switch (tones.origin[t]) {
    case ToneOrigin::texture: {
      const auto& uv = mesh.corner_uv[t];
      const double u = b[0] * uv[0][0] + b[1] * uv[1][0] + b[2] * uv[2][0];
      const double v = b[0] * uv[0][1] + b[1] * uv[1][1] + b[2] * uv[2][1];
      return sample_bilinear(tones.material_images[mesh.triangle_material[t]], u, v);
    }
    case ToneOrigin::vertex_color: {
      const auto& tri = mesh.triangles[t];
      return clamp01(b[0] * tones.vertex_tone[tri[0]] + b[1] * tones.vertex_tone[tri[1]] +
                     b[2] * tones.vertex_tone[tri[2]]);
    }
    case ToneOrigin::base_color: return tones.material_tone[mesh.triangle_material[t]];
    case ToneOrigin::default_grey: break;
  }
  return tones.options.default_grey;
}

double tone_at_uv(const MeshTones& tones, const mesh::TexturedMesh& mesh, std::uint32_t t,
                  const mesh::Vec2& uv) {
  check_triangle(tones, t);
  if (tones.origin[t] == ToneOrigin::texture)
    return sample_bilinear(tones.material_images[mesh.triangle_material[t]], uv[0], uv[1]);
  constexpr double third = 1.0 / 3.0;
  return tone_at(tones, mesh, t, {third, third, third});
}

}  // namespace hatch3d::texture
