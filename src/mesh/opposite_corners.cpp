// SPDX-License-Identifier: GPL-3.0-or-later
#include <stdexcept>

#include "internal/edge_pairs.h"
#include "mesh/mesh.h"

namespace hatch3d::mesh {

std::vector<std::uint32_t> opposite_corners(const TexturedMesh& mesh) {
  std::vector<std::uint32_t> opposite;
  if (!detail::pair_opposite_corners(detail::vertex_corners(mesh.triangles), opposite)) {
    throw std::logic_error("opposite_corners: an edge is used twice in the same direction or by three faces");
  }
  return opposite;
}

}  // namespace hatch3d::mesh
