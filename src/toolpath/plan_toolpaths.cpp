// SPDX-License-Identifier: GPL-3.0-or-later
// Layer plans: the prime tower first (the new tool primes there), then each island of the part
// in nearest-neighbour order: its walls, its skins (the outermost with horizontal hatching),
// its infill; a skirt around everything on the first layer.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.h"
#include "internal/areas.h"
#include "internal/order.h"

namespace hatch3d::toolpath {
namespace {

Path closed_path(Feature feature, const std::vector<Vec2>& ring, double width, double speed) {
  Path p;
  p.feature = feature;
  p.closed = true;
  p.points = ring;
  p.width.assign(p.segment_count(), width);
  p.speed.assign(p.segment_count(), speed);
  return p;
}

Path open_path(Feature feature, const std::vector<Vec2>& points, double width, double speed) {
  Path p;
  p.feature = feature;
  p.points = points;
  p.width.assign(p.segment_count(), width);
  p.speed.assign(p.segment_count(), speed);
  return p;
}

void add_rings(const Regions& regions, Feature feature, double width, double speed, std::vector<Path>& out) {
  for (const auto& r : regions) {
    if (r.outer.size() >= 3) out.push_back(closed_path(feature, r.outer, width, speed));
    for (const auto& hole : r.holes)
      if (hole.size() >= 3) out.push_back(closed_path(feature, hole, width, speed));
  }
}

void add_lines(const Regions& regions, Feature feature, double angle, double spacing, double width, double speed,
               bool connect, std::vector<Path>& out) {
  if (regions.empty()) return;
  const auto segments = clip_lines(regions, angle, spacing);
  if (connect) {
    for (const auto& line : connect_lines(segments, regions, 2.0 * spacing)) out.push_back(open_path(feature, line, width, speed));
  } else {
    for (const auto& s : segments) out.push_back(open_path(feature, {s[0], s[1]}, width, speed));
  }
}

// Horizontal hatching (eq. 4-5): lines at spacing d, cut every s_h; each piece's width from the
// lightness seen above (top skin) or below (bottom skin) at its ends, averaged; speed for the
// constant flow c at that width, clamped to the machine's limits.
void add_hatched_skin(const Regions& regions, bool upward, const hatch::HatchedLayer& layer, double angle,
                      const SkinLightness& lightness, const ToolpathSettings& s, LayerStats& stats,
                      std::vector<Path>& out) {
  if (regions.empty()) return;
  const double h = layer.z_top - layer.z_bottom;
  // Rays start at the layer's slice plane: the surface a top skin shows lies above it (at or
  // below the layer's top: the top layer's z_top, a sum of heights, can overshoot the mesh's top
  // by a rounding, and a ray from there missed the top face), a bottom skin's below it.
  const double z = layer.z;
  const bool white = layer.colour == hatch::Colour::white;
  for (const auto& seg : clip_lines(regions, angle, s.hatch_line_distance)) {
    const double dx = seg[1][0] - seg[0][0], dy = seg[1][1] - seg[0][1];
    const double length = std::hypot(dx, dy);
    const std::size_t pieces = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(length / s.hatch_sampling - 1e-9)));
    Path p;
    p.feature = upward ? Feature::top_skin : Feature::skin;
    std::vector<double> tone(pieces + 1);
    for (std::size_t k = 0; k <= pieces; ++k) {
      const double t = static_cast<double>(k) / static_cast<double>(pieces);
      const Vec2 q{seg[0][0] + t * dx, seg[0][1] + t * dy};
      p.points.push_back(q);
      const std::optional<double> L = lightness ? lightness(q[0], q[1], z, upward) : std::nullopt;
      tone[k] = L ? std::clamp(*L, 0.0, 1.0) : 0.5;
    }
    for (std::size_t k = 0; k < pieces; ++k) {
      const double L = 0.5 * (tone[k] + tone[k + 1]);
      const double width = (white ? L : 1.0 - L) * s.hatch_line_distance;
      const double area = bead_area(width, h);
      double speed = area > 0 ? s.hatch_flow / area : s.max_speed;
      ++stats.hatched_skin_segments;
      if (speed > s.max_speed || speed < s.min_speed) {
        if (area > 0) ++stats.clamped_segments;
        speed = std::clamp(speed, s.min_speed, s.max_speed);
      }
      p.width.push_back(width);
      p.speed.push_back(speed);
    }
    out.push_back(std::move(p));
  }
}

// Concentric squares from the outside in, as many as the density asks for.
std::vector<Path> prime_tower(const ToolpathSettings& s, double speed) {
  std::vector<Path> out;
  const double w = s.line_width, half = 0.5 * s.prime_tower_size;
  const int rings = std::max(1, static_cast<int>(std::ceil(s.prime_tower_density * half / w)));
  for (int k = 0; k < rings; ++k) {
    const double r = half - (k + 0.5) * w;
    if (r < 0.5 * w) break;
    const double x = s.prime_tower_x, y = s.prime_tower_y;
    out.push_back(closed_path(Feature::prime_tower, {{x - r, y - r}, {x + r, y - r}, {x + r, y + r}, {x - r, y + r}}, w, speed));
  }
  return out;
}

Regions tower_region(const ToolpathSettings& s) {
  const double half = 0.5 * s.prime_tower_size, x = s.prime_tower_x, y = s.prime_tower_y;
  return {polygon::Region{{{x - half, y - half}, {x + half, y - half}, {x + half, y + half}, {x - half, y + half}}, {}}};
}

Vec2 centre_of(const polygon::Region& r) {
  Vec2 c{0, 0};
  for (const Vec2& p : r.outer) {
    c[0] += p[0];
    c[1] += p[1];
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, r.outer.size()));
  return {c[0] / n, c[1] / n};
}

// Which island of `islands` holds p (inside it or on its boundary, decided exactly), for
// grouping paths per island; islands.size() if none.
// With the islands' boundary index, a point strictly inside one (interiors are disjoint: the
// only one) is answered by it; on a boundary or outside every island, by the scan.
std::size_t island_of(const Regions& islands, const geometry::BoundaryIndex* index, const Vec2& p) {
  if (index) {
    const geometry::Location where = index->locate(p, 0.0);
    if (!where.on_boundary && where.region >= 0) return static_cast<std::size_t>(where.region);
  }
  for (std::size_t k = 0; k < islands.size(); ++k)
    if (polygon::locate(islands[k], p) != polygon::Location::outside) return k;
  return islands.size();
}

LayerPlan plan_layer(const hatch::HatchedLayer& layer, const LayerAreas& a, const Regions* skirt_around,
                     const std::vector<Vec2>* shield, const SkinLightness& lightness, const ToolpathSettings& s) {
  LayerPlan plan;
  plan.index = layer.index;
  plan.z = layer.z_top;
  plan.height = layer.z_top - layer.z_bottom;
  plan.colour = layer.colour;
  plan.extruder = layer.colour == hatch::Colour::black ? s.black_extruder : s.white_extruder;
  const bool first = layer.index == 0;
  auto speed = [&](double v) { return first ? std::min(v, s.first_layer_speed) : v; };
  const double w = s.line_width;
  const bool odd = layer.index % 2 == 1;
  const double skin_angle = odd ? -s.skin_angle_deg : s.skin_angle_deg;

  std::vector<Path> fixed;
  if (s.prime_tower) fixed = prime_tower(s, speed(s.infill_speed));
  if (skirt_around) {
    for (int k = 0; k < s.skirt_loops; ++k) {
      add_rings(polygon::offset(*skirt_around, s.skirt_distance + (k + 0.5) * w), Feature::skirt, w,
                speed(s.inner_wall_speed), fixed);
    }
  }
  if (shield && shield->size() >= 3) fixed.push_back(closed_path(Feature::ooze_shield, *shield, w, speed(s.inner_wall_speed)));

  // Paths of the part, grouped per island of the outline, in the order walls (inside out, so the
  // outer wall leans on the inner one), skin, infill.
  const Regions& islands = layer.regions;
  std::vector<std::vector<Path>> walls(islands.size() + 1), rest(islands.size() + 1);
  for (std::size_t k = a.walls.size(); k-- > 0;) {
    std::vector<Path> ring_paths;
    add_rings(a.walls[k], k == 0 ? Feature::wall_outer : Feature::wall_inner, w,
              speed(k == 0 ? s.outer_wall_speed : s.inner_wall_speed), ring_paths);
    for (auto& p : ring_paths) walls[island_of(islands, a.outline_index.get(), p.points[0])].push_back(std::move(p));
  }
  std::vector<Path> inside;
  add_hatched_skin(a.hatched_top, true, layer, skin_angle, lightness, s, plan.stats, inside);
  add_hatched_skin(a.hatched_bottom, false, layer, skin_angle, lightness, s, plan.stats, inside);
  add_lines(a.skin, Feature::skin, skin_angle, w, w, speed(s.skin_speed), true, inside);
  if (s.infill_density > 0) {
    const double spacing = w / s.infill_density;
    if (s.infill_pattern == InfillPattern::grid) {
      add_lines(a.infill, Feature::fill, s.infill_angle_deg, 2 * spacing, w, speed(s.infill_speed), s.connect_infill, inside);
      add_lines(a.infill, Feature::fill, s.infill_angle_deg + 90, 2 * spacing, w, speed(s.infill_speed), s.connect_infill,
                inside);
    } else {
      add_lines(a.infill, Feature::fill, odd ? s.infill_angle_deg + 90 : s.infill_angle_deg, spacing, w,
                speed(s.infill_speed), s.connect_infill, inside);
    }
  }
  for (auto& p : inside) {
    // A segment's midpoint decides: line ends may sit on an island's boundary.
    const Vec2 m = p.points.size() >= 2 ? Vec2{0.5 * (p.points[0][0] + p.points[1][0]), 0.5 * (p.points[0][1] + p.points[1][1])}
                                        : p.points[0];
    rest[island_of(islands, a.outline_index.get(), m)].push_back(std::move(p));
  }

  // Islands in nearest-neighbour order from where the fixed paths end.
  TravelSettings travel;
  travel.combing = s.combing;
  Regions part = islands;
  if (s.prime_tower) {
    const Regions tower = tower_region(s);
    part.insert(part.end(), tower.begin(), tower.end());
  }
  const Vec2 start = s.prime_tower ? Vec2{s.prime_tower_x, s.prime_tower_y} : Vec2{0, 0};
  // The boundary indices are built once: the part's for the fixed paths (and for a lone island
  // when there is no tower: then the part is that island), each island's for both its groups.
  const geometry::BoundaryIndex part_index(part);
  Vec2 at = order_paths(fixed, fixed.size(), start, part_index, travel);
  plan.paths = std::move(fixed);
  std::vector<bool> done(islands.size() + 1, false);
  for (std::size_t visited = 0; visited <= islands.size(); ++visited) {
    std::size_t best = islands.size() + 1;
    double best_d = INFINITY;
    for (std::size_t k = 0; k <= islands.size(); ++k) {
      if (done[k] || (walls[k].empty() && rest[k].empty())) continue;
      const Vec2 c = k < islands.size() ? centre_of(islands[k]) : at;
      const double d = std::hypot(c[0] - at[0], c[1] - at[1]);
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
    if (best > islands.size()) break;
    done[best] = true;
    // Travel decisions against this island alone: the same answers (its paths lie inside it,
    // and a travel from elsewhere crosses its boundary either way), at a fraction of the cost.
    const bool whole_part = best == islands.size() || (islands.size() == 1 && part.size() == 1);
    std::optional<geometry::BoundaryIndex> island_index;
    const bool lone_island = islands.size() == 1 && a.outline_index;  // the outline's own index (skin_areas built it)
    if (!whole_part && !lone_island) island_index.emplace(Regions{islands[best]});
    const geometry::BoundaryIndex& island = whole_part ? part_index : lone_island ? *a.outline_index : *island_index;
    for (auto* group : {&walls[best], &rest[best]}) {
      if (group->empty()) continue;
      at = order_paths(*group, 0, at, island, travel);
      for (auto& p : *group) plan.paths.push_back(std::move(p));
    }
  }
  for (std::size_t k = 0; k < plan.paths.size(); ++k) {
    const Path& p = plan.paths[k];
    plan.stats.retractions += p.retract ? 1 : 0;
  }
  return plan;
}

// The outer wall carries the tone: there the path's deviation is an error of the hatching offset,
// and an offset error d changes the white share seen by up to d / (2 a) (eq. 1, a = A h / 2 = 0.08
// mm at the paper's 0.1 mm layers). A tenth of the default 0.01 mm is the G-code's own resolution
// (1 um, 0.6 % of share at most): the hatching as before, up to the rounding every point gets
// anyway. Measured: the whole 0.01 mm raised the plaque sample's front tone error by 9 %, a
// quarter of it the paper's fig. 5 gradient's by a third (0.009 -> 0.012); a tenth changes neither.
constexpr double kOuterWallDeviationShare = 0.1;

}  // namespace

std::vector<LayerPlan> plan_toolpaths(const std::vector<hatch::HatchedLayer>& layers, const SkinLightness& lightness,
                                      const ToolpathSettings& settings, std::size_t begin, std::size_t end,
                                      const OozeShields* shields) {
  validate(settings);
  end = std::min(end, layers.size());
  begin = std::min(begin, end);
  OozeShields own_shields;
  if (settings.ooze_shield && !shields) {
    std::size_t count = 0;
    for (const auto& layer : layers) count = std::max(count, layer.index + 1);
    std::vector<std::vector<Vec2>> points(count);
    std::vector<double> heights(count, 0.0);
    for (const auto& layer : layers) {
      heights[layer.index] = layer.z_top - layer.z_bottom;
      for (const auto& r : layer.regions) points[layer.index].insert(points[layer.index].end(), r.outer.begin(), r.outer.end());
    }
    own_shields = ooze_shields(points, heights, settings);
    shields = &own_shields;
  }
  auto shield_of = [&](std::size_t index) -> const std::vector<Vec2>* {
    return settings.ooze_shield && shields && index < shields->size() ? &(*shields)[index] : nullptr;
  };
  if (settings.progress) settings.progress("planning toolpaths", 0.0);
  std::vector<LayerAreas> areas = layer_areas(layers, settings, begin, end);
  if (settings.progress) settings.progress("planning toolpaths", 0.5);
  std::vector<LayerPlan> plans(end - begin);
  // The skirt goes around the first layer and the tower.
  Regions skirt_around;
  const bool skirt = settings.skirt_loops > 0 && begin < end && layers[begin].index == 0;
  if (skirt) {
    skirt_around = layers[begin].regions;
    if (settings.prime_tower) skirt_around = polygon::unite(skirt_around, tower_region(settings));
    const std::vector<Vec2>* shield = shield_of(layers[begin].index);
    if (shield && shield->size() >= 3) skirt_around = polygon::unite(skirt_around, {polygon::Region{*shield, {}}});
  }
  tbb::parallel_for(begin, end, [&](std::size_t i) {
    plans[i - begin] = plan_layer(layers[i], areas[i], skirt && i == begin ? &skirt_around : nullptr,
                                  shield_of(layers[i].index), lightness, settings);
    areas[i] = LayerAreas{};  // planned: freed now, not when the whole range is
    // After the order and the travels: simplifying keeps each path's ends, so they still hold.
    for (Path& p : plans[i - begin].paths)
      simplify_path(p, p.feature == Feature::wall_outer ? settings.max_deviation * kOuterWallDeviationShare : settings.max_deviation);
  });
  // Travel length, for the report.
  for (auto& plan : plans) {
    Vec2 at{0, 0};
    bool have = false;
    for (const Path& p : plan.paths) {
      if (p.points.empty()) continue;
      if (have) {
        Vec2 from = at;
        for (const Vec2& v : p.travel_via) {
          plan.stats.travel_mm += std::hypot(v[0] - from[0], v[1] - from[1]);
          from = v;
        }
        plan.stats.travel_mm += std::hypot(p.points[0][0] - from[0], p.points[0][1] - from[1]);
      }
      at = p.closed ? p.points[0] : p.points.back();
      have = true;
    }
  }
  if (settings.progress) settings.progress("planning toolpaths", 1.0);
  return plans;
}

}  // namespace hatch3d::toolpath
