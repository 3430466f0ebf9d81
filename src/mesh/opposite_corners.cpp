// SPDX-License-Identifier: GPL-3.0-or-later
#include <stdexcept>

#include "internal/edge_pairs.h"
#include "mesh/mesh.h"

namespace hatch3d::mesh {

std::vector<std::uint32_t> opposite_corners(const TexturedMesh& mesh) {
  const std::vector<detail::EdgeUse> uses = detail::sorted_edge_uses(mesh.triangles);
  std::vector<std::uint32_t> opposite(uses.size(), kBorder);
  for (std::size_t i = 0; i < uses.size();) {
    const bool paired = i + 1 < uses.size() && uses[i + 1].same_edge(uses[i]);
    if (paired && (uses[i + 1].reversed() == uses[i].reversed() || (i + 2 < uses.size() && uses[i + 2].same_edge(uses[i])))) {
      throw std::logic_error("opposite_corners: an edge is used twice in the same direction or by three faces");
    }
    if (paired) {
      opposite[uses[i].corner] = uses[i + 1].corner;
      opposite[uses[i + 1].corner] = uses[i].corner;
    }
    i += paired ? 2 : 1;
  }
  return opposite;
}

}  // namespace hatch3d::mesh
