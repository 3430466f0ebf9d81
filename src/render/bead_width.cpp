// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a bead's cross-section area (mm^2) and height (mm). Output: its width by eq. 5 inverted.
#include <cmath>

#include "render/render.h"

namespace hatch3d::render {

// Eq. 5 is continuous at w = h (both branches give pi h^2 / 4), so the inverse is too: a stadium
// above that area, a round bead (narrower than the layer) below it.
double bead_width(double area, double height) {
  constexpr double kPi = 3.14159265358979323846;
  if (!(area > 0) || !(height > 0)) return 0;
  const double round = kPi * 0.25 * height * height;
  if (area >= round) return (area - round) / height + height;
  return 2 * std::sqrt(area / kPi);
}

}  // namespace hatch3d::render
