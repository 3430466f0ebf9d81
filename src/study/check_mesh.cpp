// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>

#include "study/study.h"

namespace hatch3d::study {

std::optional<Broken> check_mesh(const mesh::TexturedMesh& m) {
  for (std::size_t v = 0; v < m.positions.size(); ++v)
    for (const double x : m.positions[v])
      if (!std::isfinite(x)) return Broken{"finite", "vertex " + std::to_string(v) + " has a non-finite coordinate"};
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (const auto v : m.triangles[t])
      if (v >= m.positions.size()) return Broken{"indices", "triangle " + std::to_string(t) + " names a missing vertex"};
  return std::nullopt;
}

}  // namespace hatch3d::study
