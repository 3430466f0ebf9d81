// SPDX-License-Identifier: GPL-3.0-or-later
#include "preview/outlines.h"

namespace hatch3d::preview {

// Both end UVs are interpolated in the segment's own face, and UVs are affine across a face, so
// any UV between them is the face's UV at that point: seams elsewhere cannot leak in. A segment
// that closes a gap lies on no face: mid grey.
SegmentTone mesh_segment_tone(const mesh::TexturedMesh& mesh, const texture::MeshTones& tones) {
  return [&mesh, &tones](const slice::OutlineSegment& s, double t) {
    if (s.triangle == slice::kNone) return 0.5;
    const mesh::Vec2 uv{s.uv_begin[0] + t * (s.uv_end[0] - s.uv_begin[0]),
                        s.uv_begin[1] + t * (s.uv_end[1] - s.uv_begin[1])};
    return texture::tone_at_uv(tones, mesh, s.triangle, uv);
  };
}

}  // namespace hatch3d::preview
