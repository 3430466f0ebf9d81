// SPDX-License-Identifier: GPL-3.0-or-later
// A part's place on a shared plate: the whole mesh moved in x and y after its own placement.
#include "mesh/mesh.h"

namespace hatch3d::mesh {

void move_on_plate(TexturedMesh& mesh, const Vec2& offset) {
  if (offset[0] == 0 && offset[1] == 0) return;
  for (Vec3& p : mesh.positions) p = {p[0] + offset[0], p[1] + offset[1], p[2]};
  for (Vec3& corner : mesh.report.bbox_mm) corner = {corner[0] + offset[0], corner[1] + offset[1], corner[2]};
  mesh.report.translation_mm = {mesh.report.translation_mm[0] + offset[0], mesh.report.translation_mm[1] + offset[1],
                                mesh.report.translation_mm[2]};
}

}  // namespace hatch3d::mesh
