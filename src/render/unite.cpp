// SPDX-License-Identifier: GPL-3.0-or-later
// Input: two boxes. Output: the smallest box holding both (the frame of pictures that must
// line up pixel for pixel, such as a target and its print).
#include <algorithm>

#include "render/render.h"

namespace hatch3d::render {

Box unite(const Box& a, const Box& b) {
  Box u = a;
  for (int k = 0; k < 3; ++k) u.min[k] = std::min(u.min[k], b.min[k]), u.max[k] = std::max(u.max[k], b.max[k]);
  return u;
}

}  // namespace hatch3d::render
