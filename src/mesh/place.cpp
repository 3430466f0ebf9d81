// SPDX-License-Identifier: GPL-3.0-or-later
// Units, up axis, turns, size and placement. Runs before welding and validation, so that every
// later decision is taken on the coordinates the slicer will see.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/setting_table.h"
#include "internal/atomics.h"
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

// The file's up axis turned to +Z: a quarter or half turn (a proper rotation, so faces keep
// their outsides), exact.
Vec3 turn_up(const Vec3& p, UpAxis up) {
  switch (up) {
    case UpAxis::x: return {-p[2], p[1], p[0]};      // +90 degrees about Y
    case UpAxis::neg_x: return {p[2], p[1], -p[0]};  // -90 degrees about Y
    case UpAxis::y: return {p[0], -p[2], p[1]};      // +90 degrees about X
    case UpAxis::neg_y: return {p[0], p[2], -p[1]};  // -90 degrees about X
    case UpAxis::neg_z: return {p[0], -p[1], -p[2]}; // 180 degrees about X
    default: return p;
  }
}

// cos and sin of an angle in degrees; exact (0, 1, -1) for multiples of 90.
std::array<double, 2> cos_sin(double degrees) {
  const double quarters = degrees / 90;
  if (quarters == std::round(quarters) && std::abs(quarters) < 1e15) {
    const long long k = ((static_cast<long long>(quarters) % 4) + 4) % 4;
    static constexpr std::array<std::array<double, 2>, 4> exact = {{{1, 0}, {0, 1}, {-1, 0}, {0, -1}}};
    return exact[static_cast<std::size_t>(k)];
  }
  constexpr double kPi = 3.14159265358979323846;
  const double r = degrees * kPi / 180;
  return {std::cos(r), std::sin(r)};
}

using Matrix = std::array<Vec3, 3>;  // rows

Matrix multiply(const Matrix& a, const Matrix& b) {
  Matrix m{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return m;
}

Vec3 transform(const Matrix& m, const Vec3& p) {
  return {m[0][0] * p[0] + m[0][1] * p[1] + m[0][2] * p[2], m[1][0] * p[0] + m[1][1] * p[1] + m[1][2] * p[2],
          m[2][0] * p[0] + m[2][1] * p[1] + m[2][2] * p[2]};
}

// Rz * Ry * Rx: first about X, then Y, then Z (right-handed, about the fixed axes).
Matrix turns(const std::array<double, 3>& degrees) {
  const auto [cx, sx] = cos_sin(degrees[0]);
  const auto [cy, sy] = cos_sin(degrees[1]);
  const auto [cz, sz] = cos_sin(degrees[2]);
  const Matrix rx{{{1, 0, 0}, {0, cx, -sx}, {0, sx, cx}}};
  const Matrix ry{{{cy, 0, sy}, {0, 1, 0}, {-sy, 0, cy}}};
  const Matrix rz{{{cz, -sz, 0}, {sz, cz, 0}, {0, 0, 1}}};
  return multiply(rz, multiply(ry, rx));
}

struct Box {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};
  void add(const Vec3& p) {
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  }
};

// Every step below visits each vertex or face once, on every core: minima, maxima and the
// first bad face do not depend on the order.
constexpr std::size_t kGrain = std::size_t{1} << 14;

template <class Body>
void each_position(TexturedMesh& mesh, Body body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.positions.size(), kGrain), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) body(mesh.positions[i]);
  });
}

Box used_box(const TexturedMesh& mesh, const std::vector<std::uint8_t>& used) {
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, mesh.positions.size(), kGrain), Box{},
      [&](const tbb::blocked_range<std::size_t>& r, Box b) {
        for (std::size_t i = r.begin(); i < r.end(); ++i)
          if (used[i]) b.add(mesh.positions[i]);
        return b;
      },
      [](Box a, const Box& b) {
        a.add(b.lo), a.add(b.hi);
        return a;
      });
}

}  // namespace

void require_finite_positions(const TexturedMesh& mesh) {
  // Only referenced vertices matter; an unused NaN vertex is dropped by welding. The message
  // names the first bad face's first bad vertex, as a scan in face order would.
  auto finite = [&mesh](std::uint32_t v) {
    const Vec3& p = mesh.positions[v];
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
  };
  const std::size_t n = mesh.triangles.size();
  const std::size_t first_bad = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, kGrain), n,
      [&](const tbb::blocked_range<std::size_t>& r, std::size_t found) {
        for (std::size_t t = r.begin(); t < std::min(r.end(), found); ++t) {
          const auto& f = mesh.triangles[t];
          if (!finite(f[0]) || !finite(f[1]) || !finite(f[2])) return t;
        }
        return found;
      },
      [](std::size_t a, std::size_t b) { return std::min(a, b); });
  if (first_bad == n) return;
  for (std::uint32_t v : mesh.triangles[first_bad]) {
    if (finite(v)) continue;
    const Vec3& p = mesh.positions[v];
    throw InputError(mesh.source_path, "vertex " + std::to_string(v) + " has a coordinate that is " +
                                           (std::isnan(p[0] + p[1] + p[2]) ? "NaN" : "infinite"));
  }
}

void place(TexturedMesh& mesh, const FileConventions& file, const LoadOptions& options) {
  const Unit unit = options.unit == Unit::automatic ? file.unit : options.unit;
  const UpAxis up = options.up == UpAxis::automatic ? file.up : options.up;
  for (const double d : options.rotate_deg) {
    if (!std::isfinite(d)) throw InputError("--rotate", "the angles must be finite numbers of degrees");
  }
  const bool sized = options.fit_mm > 0 || options.height_mm > 0;
  if (!(options.fit_mm >= 0) || !(options.height_mm >= 0) || !std::isfinite(options.fit_mm) || !std::isfinite(options.height_mm)) {
    throw InputError(options.height_mm > 0 ? "--height" : "--fit", "must be a positive finite number of mm");
  }
  if (options.fit_mm > 0 && options.height_mm > 0) throw InputError("--fit", "give --fit or --height, not both");
  double factor = millimetres_per(unit) * (sized ? 1.0 : options.scale);

  std::vector<std::uint8_t> used(mesh.positions.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.triangles.size(), kGrain), [&](const auto& r) {
    for (std::size_t t = r.begin(); t < r.end(); ++t)
      for (std::uint32_t v : mesh.triangles[t]) atomic_store(used[v], std::uint8_t{1});
  });
  each_position(mesh, [&](Vec3& p) {
    p = turn_up(p, up);
    if (factor != 1.0) p = {p[0] * factor, p[1] * factor, p[2] * factor};
  });
  Box box = used_box(mesh, used);
  if (options.rotate_deg != std::array<double, 3>{0, 0, 0}) {
    // About the box's centre c: p -> R p + (c - R c). For quarter turns R p is exact and the box
    // of the turned points is the turned box.
    const Matrix r = turns(options.rotate_deg);
    const Vec3 c{0.5 * box.lo[0] + 0.5 * box.hi[0], 0.5 * box.lo[1] + 0.5 * box.hi[1], 0.5 * box.lo[2] + 0.5 * box.hi[2]};
    const Vec3 rc = transform(r, c);
    // Axes that the placement below centres or puts on the plate need no shift back (and get
    // none, so a quarter turn gives the same coordinates as the matching --up, bit for bit).
    const Vec3 back{options.center ? 0 : c[0] - rc[0], options.center ? 0 : c[1] - rc[1],
                    options.place_on_plate ? 0 : c[2] - rc[2]};
    each_position(mesh, [&](Vec3& p) {
      const Vec3 q = transform(r, p);
      p = {q[0] + back[0], q[1] + back[1], q[2] + back[2]};
    });
    box = used_box(mesh, used);
  }
  if (sized) {
    const double side = options.fit_mm > 0 ? std::max({box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]})
                                           : box.hi[2] - box.lo[2];
    const char* option = options.fit_mm > 0 ? "--fit" : "--height";
    if (!(side > 0) || !std::isfinite(side)) {
      throw InputError(option, std::string("the model has no ") + (options.fit_mm > 0 ? "size" : "height") + " to scale to " +
                                   settings::format_number(options.fit_mm > 0 ? options.fit_mm : options.height_mm) + " mm");
    }
    const double to_size = (options.fit_mm > 0 ? options.fit_mm : options.height_mm) / side;
    each_position(mesh, [&](Vec3& p) { p = {p[0] * to_size, p[1] * to_size, p[2] * to_size}; });
    factor *= to_size;
    box = used_box(mesh, used);
  }
  const Vec3 lo = box.lo, hi = box.hi;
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
    each_position(mesh, [&](Vec3& p) { p = {p[0] + shift[0], p[1] + shift[1], p[2] + shift[2]}; });
  }
  // Coordinates near the double range overflow when shifted (and in every later product).
  constexpr double kLargest = 1e12;  // mm: a million kilometres
  for (int k = 0; k < 3; ++k) {
    if (std::abs(lo[k] + shift[k]) > kLargest || std::abs(hi[k] + shift[k]) > kLargest) {
      throw InputError(mesh.source_path, "coordinates beyond 1e12 mm after placement; check --unit and --scale");
    }
  }
  mesh.report.unit = unit;
  mesh.report.up = up;
  mesh.report.rotate_deg = options.rotate_deg;
  mesh.report.scale_to_mm = factor;
  mesh.report.translation_mm = shift;
}

}  // namespace hatch3d::mesh::detail
