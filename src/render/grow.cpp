// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a box and a margin in mm. Output: the box grown by the margin on every side.
#include "render/render.h"

namespace hatch3d::render {

Box grow(const Box& box, double margin) {
  Box g = box;
  for (int a = 0; a < 3; ++a) g.min[a] -= margin, g.max[a] += margin;
  return g;
}

}  // namespace hatch3d::render
