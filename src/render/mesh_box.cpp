// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a mesh. Output: the box of its vertices (empty for no vertices: min > max).
#include <algorithm>
#include <limits>

#include "render/render.h"

namespace hatch3d::render {

Box mesh_box(const mesh::TexturedMesh& mesh) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Box box{{inf, inf, inf}, {-inf, -inf, -inf}};
  for (const auto& p : mesh.positions) {
    for (int a = 0; a < 3; ++a) box.min[a] = std::min(box.min[a], p[a]), box.max[a] = std::max(box.max[a], p[a]);
  }
  return box;
}

}  // namespace hatch3d::render
