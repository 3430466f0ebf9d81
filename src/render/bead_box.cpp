// SPDX-License-Identifier: GPL-3.0-or-later
// Input: beads. Output: the box where their surface can be: paths grown by half a width
// sideways and down by their heights (prime tower and skirt only when asked).
#include <algorithm>
#include <limits>

#include "render/render.h"

namespace hatch3d::render {

Box bead_box(const std::vector<Bead>& beads, bool with_support) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Box box{{inf, inf, inf}, {-inf, -inf, -inf}};
  for (const Bead& b : beads) {
    if (!with_support && b.role != BeadRole::part) continue;
    const double r = b.width / 2;
    for (const Vec3& p : {b.from, b.to}) {
      const Vec3 lo{p[0] - r, p[1] - r, p[2] - b.height}, hi{p[0] + r, p[1] + r, p[2]};
      for (int a = 0; a < 3; ++a) box.min[a] = std::min(box.min[a], lo[a]), box.max[a] = std::max(box.max[a], hi[a]);
    }
  }
  return box;
}

}  // namespace hatch3d::render
