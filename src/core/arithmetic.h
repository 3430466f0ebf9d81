// SPDX-License-Identifier: GPL-3.0-or-later
// Which arithmetic decides topology: the project's exact predicates, or the floating-point
// baseline robustness studies compare them with (`hatch3d study --arithmetic double`).
//
// floating_point is what a slicer written the usual way does: orientations, collinearity and
// the order of points along an edge decided by evaluating their formulas in double and comparing
// with a small tolerance (kFloatingEpsilonMm), each triangle sliced on its own and the segments
// joined by endpoint proximity. It exists to be measured against; prints use exact.
#pragma once
#include <array>
#include <cmath>
#include <string>

#include "core/error.h"

namespace hatch3d {

enum class Arithmetic { exact, floating_point };

// The tolerance of the floating-point baseline's decisions, in mm: points closer than this to a
// line count as on it, vertices closer to a plane as on it, segment ends closer as one point.
constexpr double kFloatingEpsilonMm = 1e-9;

// The baseline's orientation of r against the line p -> q: the determinant in double, 0 when r
// lies within kFloatingEpsilonMm of the line (+1 left, -1 right). One rule for every stage.
inline int floating_orientation(const std::array<double, 2>& p, const std::array<double, 2>& q,
                                const std::array<double, 2>& r) {
  const double ux = q[0] - p[0], uy = q[1] - p[1];
  const double det = ux * (r[1] - p[1]) - uy * (r[0] - p[0]);
  const double tolerance = kFloatingEpsilonMm * std::hypot(ux, uy);
  return det > tolerance ? 1 : (det < -tolerance ? -1 : 0);
}

inline const char* to_string(Arithmetic a) { return a == Arithmetic::exact ? "exact" : "double"; }

// "exact" or "double"; throws InputError(option, reason) for anything else.
inline Arithmetic parse_arithmetic(const std::string& name, const std::string& option = "--arithmetic") {
  if (name == "exact") return Arithmetic::exact;
  if (name == "double") return Arithmetic::floating_point;
  throw InputError(option, "unknown arithmetic '" + name + "' (exact or double)");
}

}  // namespace hatch3d
