// SPDX-License-Identifier: GPL-3.0-or-later
// Units, up axis and placement. Runs before welding and validation, so that every later
// decision is taken on the coordinates the slicer will see.
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

double millimetres_per(Unit unit) {
  switch (unit) {
    case Unit::cm: return 10.0;
    case Unit::m: return 1000.0;
    case Unit::in: return 25.4;
    default: return 1.0;
  }
}

}  // namespace

void require_finite_positions(const TexturedMesh& mesh) {
  // Only referenced vertices matter; an unused NaN vertex is dropped by welding.
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (std::uint32_t v : mesh.triangles[t]) {
      const Vec3& p = mesh.positions[v];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
        throw InputError(mesh.source_path, "vertex " + std::to_string(v) + " has a coordinate that is " +
                                               (std::isnan(p[0] + p[1] + p[2]) ? "NaN" : "infinite"));
      }
    }
  }
}

void place(TexturedMesh& mesh, const FileConventions& file, const LoadOptions& options) {
  const Unit unit = options.unit == Unit::automatic ? file.unit : options.unit;
  const UpAxis up = options.up == UpAxis::automatic ? file.up : options.up;
  const double factor = millimetres_per(unit) * options.scale;
  const bool y_up = up == UpAxis::y;

  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-lo[0], -lo[1], -lo[2]};
  std::vector<std::uint8_t> used(mesh.positions.size(), 0);
  for (const auto& t : mesh.triangles)
    for (std::uint32_t v : t) used[v] = 1;
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    Vec3& p = mesh.positions[i];
    // Y up to Z up is a rotation by +90 degrees about X: (x, y, z) -> (x, -z, y), exact.
    if (y_up) p = {p[0], -p[2], p[1]};
    if (factor != 1.0) p = {p[0] * factor, p[1] * factor, p[2] * factor};
    if (!used[i]) continue;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(lo[k]) || !std::isfinite(hi[k])) {
      throw InputError(mesh.source_path, "coordinates overflow after scaling by " + std::to_string(factor));
    }
  }
  Vec3 shift{0, 0, 0};
  if (options.center) {
    shift[0] = -(0.5 * lo[0] + 0.5 * hi[0]);  // no overflow of hi - lo near the double range
    shift[1] = -(0.5 * lo[1] + 0.5 * hi[1]);
  }
  if (options.place_on_plate) shift[2] = -lo[2];
  if (shift[0] != 0 || shift[1] != 0 || shift[2] != 0) {
    for (Vec3& p : mesh.positions) p = {p[0] + shift[0], p[1] + shift[1], p[2] + shift[2]};
  }
  // Coordinates near the double range overflow when shifted (and in every later product).
  constexpr double kLargest = 1e12;  // mm: a million kilometres
  for (int k = 0; k < 3; ++k) {
    if (std::abs(lo[k] + shift[k]) > kLargest || std::abs(hi[k] + shift[k]) > kLargest) {
      throw InputError(mesh.source_path, "coordinates beyond 1e12 mm after placement; check --unit and --scale");
    }
  }
  mesh.report.unit = unit;
  mesh.report.up = y_up ? UpAxis::y : UpAxis::z;
  mesh.report.scale_to_mm = factor;
  mesh.report.translation_mm = shift;
}

}  // namespace hatch3d::mesh::detail
