// SPDX-License-Identifier: GPL-3.0-or-later
// The hatching's invariants: simple, properly nested regions (exact predicates) and offsets
// within what the settings allow.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "study/study.h"

namespace hatch3d::study {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_2;
constexpr double kPi = 3.14159265358979323846;

std::vector<P> points(const std::vector<hatch::Vec2>& ring) {
  std::vector<P> out;
  out.reserve(ring.size());
  for (const auto& v : ring) out.emplace_back(v[0], v[1]);
  return out;
}

std::string where(const hatch::HatchedLayer& layer, std::size_t region) {
  return "layer " + std::to_string(layer.index) + " region " + std::to_string(region);
}

bool finite(const std::vector<hatch::Vec2>& ring) {
  for (const auto& p : ring)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) return false;
  return true;
}

}  // namespace

double offset_bound(const hatch::HatchSettings& s, double h) {
  double bound = std::abs(s.static_offset_mm);
  if (s.blend == hatch::Blend::seen) {
    if (!s.vertical && !s.diagonal) return bound;
    // seen_offset never moves a layer by more than half its search range, 2 (s + h) + the
    // overhang of full sag, with s at the steepest step h tan(max slope).
    double full_sag = s.sag_ratio * h;  // A h
    if (!s.sag_table.empty()) {
      full_sag = 0;
      for (const auto& row : s.sag_table) full_sag = std::max(full_sag, row[1]);
    }
    return bound + 0.5 * (2 * (h * std::tan(s.max_slope_deg * kPi / 180.0) + h) + full_sag);
  }
  if (s.vertical) {
    double vertical = 0.5 * s.sag_ratio * h;  // a = A h / 2
    if (!s.sag_table.empty()) {
      vertical = 0;
      for (const auto& row : s.sag_table) vertical = std::max(vertical, 0.5 * std::abs(row[1]));
    }
    bound += vertical;
  }
  if (s.diagonal) bound += s.diagonal_weight * 0.5 * h * std::tan(s.max_slope_deg * kPi / 180.0);
  return bound;
}

std::optional<Broken> check_hatch(const std::vector<hatch::HatchedLayer>& layers, const hatch::HatchSettings& s) {
  for (const auto& layer : layers) {
    for (std::size_t d = 0; d < layer.displaced.size(); ++d)
      if (!finite(layer.displaced[d].points))
        return Broken{"finite", "layer " + std::to_string(layer.index) + " displaced loop " + std::to_string(d) +
                                    " has a non-finite point"};
    std::vector<std::vector<hatch::Vec2>> rings;
    for (std::size_t r = 0; r < layer.regions.size(); ++r) {
      const hatch::Region& region = layer.regions[r];
      if (!finite(region.outer)) return Broken{"finite", where(layer, r) + ": a non-finite outer point"};
      if (region.outer.size() < 3) return Broken{"region-simple", where(layer, r) + ": an outer of fewer than 3 points"};
      const std::vector<P> outer = points(region.outer);
      if (CGAL::orientation_2(outer.begin(), outer.end(), K()) != CGAL::COUNTERCLOCKWISE)
        return Broken{"region-orientation", where(layer, r) + ": the outer is not counter-clockwise"};
      rings.push_back(region.outer);
      for (std::size_t h = 0; h < region.holes.size(); ++h) {
        const auto& hole = region.holes[h];
        const std::string name = where(layer, r) + " hole " + std::to_string(h);
        if (!finite(hole)) return Broken{"finite", name + ": a non-finite point"};
        if (hole.size() < 3) return Broken{"region-simple", name + ": fewer than 3 points"};
        const std::vector<P> ring = points(hole);
        if (CGAL::orientation_2(ring.begin(), ring.end(), K()) != CGAL::CLOCKWISE)
          return Broken{"region-orientation", name + " is not clockwise"};
        for (const P& p : ring) {
          const CGAL::Bounded_side side = CGAL::bounded_side_2(outer.begin(), outer.end(), p, K());
          if (side == CGAL::ON_BOUNDARY) continue;
          if (side == CGAL::ON_UNBOUNDED_SIDE) return Broken{"hole-inside-outer", name + " lies outside its outer"};
          break;
        }
        rings.push_back(hole);
      }
    }
    if (const auto c = find_crossing(rings))
      return Broken{"region-simple", "layer " + std::to_string(layer.index) + ": ring " + std::to_string(c->ring_a) +
                                         " segment " + std::to_string(c->segment_a) + " crosses ring " +
                                         std::to_string(c->ring_b) + " segment " + std::to_string(c->segment_b)};
    if (layer.stats.offsets_seen > 0) {
      const double bound = offset_bound(s, layer.z_top - layer.z_bottom);
      const double worst = std::max(std::abs(layer.stats.min_offset), std::abs(layer.stats.max_offset));
      if (!(worst <= bound * (1 + 1e-12) + 1e-15)) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "layer %zu: offset %.6g mm beyond the bound %.6g mm", layer.index,
                      std::abs(layer.stats.min_offset) > std::abs(layer.stats.max_offset) ? layer.stats.min_offset
                                                                                          : layer.stats.max_offset,
                      bound);
        return Broken{"offset-bound", buf};
      }
    }
  }
  return std::nullopt;
}

}  // namespace hatch3d::study
