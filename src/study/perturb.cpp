// SPDX-License-Identifier: GPL-3.0-or-later
// The perturbations of a loaded mesh. Each is deterministic from its seed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <set>

#include "internal/random.h"
#include "study/study.h"

namespace hatch3d::study {
namespace {

using mesh::Vec3;
constexpr double kPi = 3.14159265358979323846;

std::array<Vec3, 2> bbox(const mesh::TexturedMesh& m) {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-lo[0], -lo[1], -lo[2]};
  for (const Vec3& p : m.positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  return {lo, hi};
}

// Centred on x = y = 0 and standing on z = 0, as load_mesh places meshes.
void place_again(mesh::TexturedMesh& m) {
  if (m.positions.empty()) return;
  const auto [lo, hi] = bbox(m);
  const Vec3 shift{-0.5 * (lo[0] + hi[0]), -0.5 * (lo[1] + hi[1]), -lo[2]};
  for (Vec3& p : m.positions)
    for (int k = 0; k < 3; ++k) p[k] += shift[k];
  for (Vec3& p : m.positions) p[2] = std::max(p[2], 0.0);  // -0 or a rounding below the plate
}

std::string format(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

PerturbReport rotate(mesh::TexturedMesh& m, detail::Random& rng) {
  // Axis uniform on the sphere (z uniform in [-1, 1], longitude uniform), angle uniform.
  const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * kPi), angle = rng.uniform(0, 2 * kPi);
  const double r = std::sqrt(std::max(0.0, 1 - z * z));
  const Vec3 u{r * std::cos(phi), r * std::sin(phi), z};
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  const double R[3][3] = {{t * u[0] * u[0] + c, t * u[0] * u[1] - s * u[2], t * u[0] * u[2] + s * u[1]},
                          {t * u[0] * u[1] + s * u[2], t * u[1] * u[1] + c, t * u[1] * u[2] - s * u[0]},
                          {t * u[0] * u[2] - s * u[1], t * u[1] * u[2] + s * u[0], t * u[2] * u[2] + c}};
  const auto [lo, hi] = bbox(m);
  const Vec3 centre{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  for (Vec3& p : m.positions) {
    const Vec3 d{p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]};
    for (int i = 0; i < 3; ++i) p[i] = centre[i] + R[i][0] * d[0] + R[i][1] * d[1] + R[i][2] * d[2];
  }
  place_again(m);
  PerturbReport rep;
  rep.vertices_moved = m.positions.size();
  rep.what = format("rotated %.3f deg about (%.4f, %.4f, %.4f)", angle * 180 / kPi, u[0], u[1], u[2]);
  return rep;
}

PerturbReport jitter(mesh::TexturedMesh& m, detail::Random& rng, const PerturbSettings& s) {
  PerturbReport rep;
  for (Vec3& p : m.positions) {
    bool moved = false;
    for (double& x : p) {
      const double before = x;
      const bool up = rng.coin();
      if (rng.coin()) {
        const int ulps = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(std::max(1, s.jitter_ulps))));
        for (int i = 0; i < ulps; ++i) x = std::nextafter(x, up ? std::numeric_limits<double>::infinity()
                                                                : -std::numeric_limits<double>::infinity());
      } else {
        const double d = rng.uniform() * s.jitter_mm;
        x += up ? d : -d;
      }
      moved = moved || x != before;
    }
    if (moved) ++rep.vertices_moved;
  }
  rep.what = "jittered " + std::to_string(rep.vertices_moved) + " vertices";
  return rep;
}

PerturbReport snap(mesh::TexturedMesh& m, const PerturbSettings& s) {
  PerturbReport rep;
  if (m.positions.empty()) return rep;
  const auto [lo, hi] = bbox(m);
  const std::vector<slice::Layer> planes = slice::layer_planes(hi[2], s.slicing);
  std::vector<double> z;
  for (const auto& l : planes) z.push_back(l.z);
  std::sort(z.begin(), z.end());
  const double tol = s.snap_distance_layers * s.slicing.layer_height;
  for (Vec3& p : m.positions) {
    auto it = std::lower_bound(z.begin(), z.end(), p[2]);
    double best = std::numeric_limits<double>::infinity(), at = 0;
    for (auto j : {it, it == z.begin() ? it : it - 1})
      if (j != z.end() && std::abs(*j - p[2]) < best) best = std::abs(*j - p[2]), at = *j;
    if (best <= tol && p[2] != at) {
      p[2] = at;
      ++rep.vertices_moved;
    }
  }
  rep.what = "snapped " + std::to_string(rep.vertices_moved) + " vertices onto slicing planes";
  return rep;
}

PerturbReport scale(mesh::TexturedMesh& m, detail::Random& rng) {
  const double f = std::exp2(rng.uniform(-1, 1));
  for (Vec3& p : m.positions)
    for (double& x : p) x *= f;
  place_again(m);
  PerturbReport rep;
  rep.vertices_moved = m.positions.size();
  rep.what = format("scaled by %.6f", f);
  return rep;
}

// `count` distinct triangle indices, sorted (Floyd's sampling).
std::vector<std::size_t> pick(std::size_t n, std::size_t count, detail::Random& rng) {
  std::set<std::size_t> chosen;
  for (std::size_t j = n - count; j < n; ++j) {
    const std::size_t t = static_cast<std::size_t>(rng.below(j + 1));
    if (!chosen.insert(t).second) chosen.insert(j);
  }
  return {chosen.begin(), chosen.end()};
}

PerturbReport duplicate(mesh::TexturedMesh& m, detail::Random& rng, const PerturbSettings& s) {
  const std::size_t n = m.triangles.size();
  const auto chosen = pick(n, faces_to_change(n, s.face_fraction), rng);
  for (const std::size_t t : chosen) {
    m.triangles.push_back(m.triangles[t]);
    if (t < m.corner_uv.size()) m.corner_uv.push_back(m.corner_uv[t]);
    if (t < m.has_uv.size()) m.has_uv.push_back(m.has_uv[t]);
    if (t < m.triangle_material.size()) m.triangle_material.push_back(m.triangle_material[t]);
    if (t < m.triangle_part.size()) m.triangle_part.push_back(m.triangle_part[t]);
  }
  PerturbReport rep;
  rep.triangles_added = chosen.size();
  rep.what = "duplicated " + std::to_string(chosen.size()) + " of " + std::to_string(n) + " triangles";
  return rep;
}

PerturbReport flip(mesh::TexturedMesh& m, detail::Random& rng, const PerturbSettings& s) {
  const std::size_t n = m.triangles.size();
  const auto chosen = pick(n, faces_to_change(n, s.face_fraction), rng);
  for (const std::size_t t : chosen) {
    std::swap(m.triangles[t][1], m.triangles[t][2]);
    if (t < m.corner_uv.size()) std::swap(m.corner_uv[t][1], m.corner_uv[t][2]);
  }
  PerturbReport rep;
  rep.triangles_flipped = chosen.size();
  rep.what = "reversed " + std::to_string(chosen.size()) + " of " + std::to_string(n) + " triangles";
  return rep;
}

}  // namespace

std::size_t faces_to_change(std::size_t triangles, double fraction) {
  if (triangles == 0) return 0;
  const auto k = static_cast<std::size_t>(std::llround(fraction * static_cast<double>(triangles)));
  return std::clamp<std::size_t>(k, 1, triangles);
}

PerturbReport perturb(mesh::TexturedMesh& mesh, Perturbation p, std::uint64_t seed, const PerturbSettings& settings) {
  detail::Random rng(seed);
  PerturbReport rep;
  switch (p) {
    case Perturbation::none: rep.what = "unchanged"; break;
    case Perturbation::rotate: rep = rotate(mesh, rng); break;
    case Perturbation::jitter: rep = jitter(mesh, rng, settings); break;
    case Perturbation::snap_to_planes: rep = snap(mesh, settings); break;
    case Perturbation::scale: rep = scale(mesh, rng); break;
    case Perturbation::duplicate_faces: rep = duplicate(mesh, rng, settings); break;
    case Perturbation::flip_some_faces: rep = flip(mesh, rng, settings); break;
  }
  if (p != Perturbation::none) mesh.opposite_corner.clear();
  return rep;
}

}  // namespace hatch3d::study
