// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a unit surface normal and the max_slope setting. Output: which hatching strategy such
// a surface gets (vertical, diagonal or horizontal; none for a zero normal).
#include <cmath>

#include "render/render.h"

namespace hatch3d::render {

// By the normal's elevation above the horizontal plane: within 10 degrees of horizontal the
// layers' sides show (eq. 1); beyond max_slope eq. 2 is clamped and the skin's horizontal
// hatching takes over; between, the top bands of the layers show (eq. 2).
SurfaceClass surface_class(const std::array<float, 3>& n, double max_slope_deg) {
  const double len = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
  if (!(len > 0)) return SurfaceClass::none;
  constexpr double kDeg = 3.14159265358979323846 / 180;
  const double rise = std::abs(n[2]) / len;  // sine of the elevation
  if (rise <= std::sin(10 * kDeg)) return SurfaceClass::vertical;
  if (rise > std::sin(max_slope_deg * kDeg)) return SurfaceClass::horizontal;
  return SurfaceClass::diagonal;
}

}  // namespace hatch3d::render
