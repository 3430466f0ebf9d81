// SPDX-License-Identifier: GPL-3.0-or-later
#include "pipeline/pipeline.h"

#include <memory>
#include <vector>

namespace hatch3d::pipeline {

// Both end UVs are interpolated in the segment's own face, and UVs are affine across a face, so
// any UV between them is the face's UV at that point: seams elsewhere cannot leak in. A segment
// that closes a gap lies on no face: mid grey.
hatch::LightnessAt outline_tone(const mesh::TexturedMesh& mesh, const texture::MeshTones& tones) {
  return [&mesh, &tones](const slice::OutlineSegment& s, double t) {
    if (s.triangle == slice::kNone) return 0.5;
    const mesh::Vec2 uv{s.uv_begin[0] + t * (s.uv_end[0] - s.uv_begin[0]),
                        s.uv_begin[1] + t * (s.uv_end[1] - s.uv_begin[1])};
    return texture::tone_at_uv(tones, mesh, s.triangle, uv);
  };
}

tone::Surface surface_of_triangle(const mesh::TexturedMesh& m, std::uint32_t t) {
  const auto& [a, b, c] = m.triangles[t];
  const mesh::Vec3 &p = m.positions[a], &q = m.positions[b], &r = m.positions[c];
  const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
  return tone::surface_of_normal({u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]});
}

std::vector<tone::Surface> triangle_surfaces(const mesh::TexturedMesh& m) {
  std::vector<tone::Surface> out(m.triangle_count());
  for (std::size_t t = 0; t < out.size(); ++t) out[t] = surface_of_triangle(m, static_cast<std::uint32_t>(t));
  return out;
}

hatch::LightnessAt white_share_on_outlines(const mesh::TexturedMesh& m, const texture::MeshTones& tones,
                                           const tone::ToneMap& tone_map) {
  if (tone_map.calibrated()) {
    // Each point asks for the share that shows its target on its own face's slope and facing
    // (each face's surface found once: the samples are many).
    return [tone_of = outline_tone(m, tones), &tone_map,
            surfaces = std::make_shared<const std::vector<tone::Surface>>(triangle_surfaces(m))](const slice::OutlineSegment& s,
                                                                                                 double t) {
      const double tone = tone_of(s, t);
      return s.triangle == slice::kNone ? tone_map.white_share(tone) : tone_map.white_share(tone, (*surfaces)[s.triangle]);
    };
  }
  return [tone_of = outline_tone(m, tones), &tone_map](const slice::OutlineSegment& s, double t) {
    return tone_map.white_share(tone_of(s, t));
  };
}

}  // namespace hatch3d::pipeline
