// SPDX-License-Identifier: GPL-3.0-or-later
#include "pipeline/pipeline.h"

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

hatch::LightnessAt white_share_on_outlines(const mesh::TexturedMesh& m, const texture::MeshTones& tones,
                                           const tone::ToneMap& tone_map) {
  return [tone_of = outline_tone(m, tones), &tone_map](const slice::OutlineSegment& s, double t) {
    return tone_map.white_share(tone_of(s, t));
  };
}

}  // namespace hatch3d::pipeline
