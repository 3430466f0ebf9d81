// SPDX-License-Identifier: GPL-3.0-or-later
// Walls, skins and infill areas per layer. The skin rule is the usual one (a point of a layer is
// skin unless every layer within the skin thickness above, and below, covers it), decided by the
// exact region arithmetic of the geometry kernel (polygon.h); horizontal hatching goes on the part the very
// next layer does not cover, which is what is seen from outside.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "internal/areas.h"

namespace hatch3d::toolpath {

std::size_t skin_context_layers(const ToolpathSettings& s, double thinnest_layer) {
  const double h = std::max(thinnest_layer, 1e-6);
  std::size_t count = static_cast<std::size_t>(std::ceil(std::max(s.top_skin_thickness, s.bottom_skin_thickness) / h - 1e-9));
  if (s.horizontal_hatching && s.dense_under_hatched_skin) count = std::max<std::size_t>(count, 2);
  return std::max<std::size_t>(count, 1);  // horizontal hatching looks at the next layer
}

std::vector<LayerAreas> layer_areas(const std::vector<hatch::HatchedLayer>& layers, const ToolpathSettings& s,
                                    std::size_t begin, std::size_t end) {
  const std::size_t n = layers.size();
  end = std::min(end, n);
  begin = std::min(begin, end);
  std::vector<LayerAreas> areas(n);
  const double w = s.line_width;
  tbb::parallel_for(begin, end, [&](std::size_t i) {
    LayerAreas& a = areas[i];
    for (int k = 0; k < s.wall_count; ++k) {
      const Regions& from = k == 0 ? layers[i].regions : a.walls.back();
      Regions wall = polygon::offset(from, k == 0 ? -0.5 * w : -w);
      if (wall.empty()) break;
      a.walls.push_back(std::move(wall));
    }
    // Skin and infill lines end where they overlap the innermost wall by 15 % of a line.
    if (a.walls.size() == static_cast<std::size_t>(s.wall_count)) a.inner = polygon::offset(a.walls.back(), -0.85 * w);
  });

  auto layers_for = [&](double thickness, std::size_t i) {
    const double h = std::max(layers[i].z_top - layers[i].z_bottom, 1e-6);
    std::size_t count = static_cast<std::size_t>(std::ceil(thickness / h - 1e-9));
    if (s.horizontal_hatching && s.dense_under_hatched_skin) count = std::max<std::size_t>(count, 2);
    return count;
  };
  // Each outline's boundary index, built once when first wanted (by any layer's skin test).
  std::vector<std::shared_ptr<const geometry::BoundaryIndex>> indices(n);
  std::vector<std::once_flag> built(n);
  auto outline_index = [&](std::size_t j) -> const std::shared_ptr<const geometry::BoundaryIndex>& {
    std::call_once(built[j], [&] { indices[j] = std::make_shared<const geometry::BoundaryIndex>(layers[j].regions); });
    return indices[j];
  };
  // Each outline's runs of edges, for the tests of one outline inside another, made once when first wanted.
  std::vector<geometry::InnerRuns> runs(n);
  std::vector<std::once_flag> runs_made(n);
  auto outline_runs = [&](std::size_t j) -> const geometry::InnerRuns& {
    std::call_once(runs_made[j], [&] { runs[j] = geometry::inner_runs(layers[j].regions); });
    return runs[j];
  };
  // Each outline's box, made once when first wanted.
  struct Box {
    Vec2 lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
  };
  std::vector<Box> boxes(n);
  std::vector<std::once_flag> boxes_made(n);
  auto outline_box = [&](std::size_t j) -> const Box& {
    std::call_once(boxes_made[j], [&] {
      Box& b = boxes[j];
      for (const auto& region : layers[j].regions) {
        for (const Vec2& p : region.outer) {
          b.lo = {std::min(b.lo[0], p[0]), std::min(b.lo[1], p[1])};
          b.hi = {std::max(b.hi[0], p[0]), std::max(b.hi[1], p[1])};
        }
      }
    });
    return boxes[j];
  };
  // Whether layer j's outline holds layer m's with no boundary contact. Then m's box lies strictly
  // inside j's (exact comparisons of input coordinates): most pairs that do not nest fail there.
  auto holds = [&](std::size_t j, std::size_t m) {
    const Box &bj = outline_box(j), &bm = outline_box(m);
    if (!(bj.lo[0] < bm.lo[0] && bj.lo[1] < bm.lo[1] && bm.hi[0] < bj.hi[0] && bm.hi[1] < bj.hi[1])) return false;
    return geometry::covers_apart(*outline_index(j), layers[j].regions, layers[m].regions, outline_runs(m));
  };
  tbb::parallel_for(begin, end, [&](std::size_t i) {
    LayerAreas& a = areas[i];
    a.outline_index = outline_index(i);
    if (a.inner.empty()) return;
    // Skin is what is not covered by every one of the next `up` layers above (`down` below), all
    // of it where the stack has fewer: inner - (L1 n ... n Lk) = (inner - L1) u ... u (inner - Lk).
    // Each difference is of two ring sets that rarely meet (the inner area lies walls inside
    // its own outline, and neighbouring outlines are alike), where the intersection would
    // resolve k nearly coincident outlines at once, the polygon resolver's slowest case (the
    // alike outlines of a hatched cylinder took most of a second per layer).
    const std::size_t up = layers_for(s.top_skin_thickness, i), down = layers_for(s.bottom_skin_thickness, i);
    // Mostly the neighbour holds the inner area with room to spare, and the difference is empty:
    // an exact test against the neighbour's index says so without the resolution (which would
    // also answer empty: its rings meet nothing and all wind 0 inside), the same answer.
    const geometry::InnerRuns inner_runs = geometry::inner_runs(a.inner);
    auto uncovered_by = [&](std::size_t j) -> Regions {
      if (geometry::covers_apart(*outline_index(j), layers[j].regions, a.inner, inner_runs)) return {};
      return polygon::subtract(a.inner, layers[j].regions);
    };
    Regions next_up, next_down;  // inner - the layer just above / below (all of it at the stack's ends)
    auto exposed = [&](std::size_t count, bool above, Regions& next) -> Regions {
      next = (above ? i + 1 < n : i > 0) ? uncovered_by(above ? i + 1 : i - 1) : a.inner;
      if (count == 0) return {};
      if (above ? i + count >= n : i < count) return a.inner;
      // inner - (L1 n ... n Lk) is the union of inner - Lj over the layers j whose outline does
      // not cover inner; of those, one whose outline holds another's adds nothing (where Lj holds
      // Lm, inner - Lj lies in inner - Lm). So only the innermost outlines are subtracted and
      // united: on a dome's flanks mostly one, where the chain of k - 1 unions of nearly equal
      // crescents took most of the skin rule's time (a sixth of a 0.05 mm sphere's whole run).
      auto layer = [&](std::size_t j) { return above ? i + j : i - j; };
      std::vector<std::size_t> innermost;  // distances j, increasing; no outline of one holds another's
      for (std::size_t j = next.empty() ? 2 : 1; j <= count; ++j) {
        if (j > 1 && geometry::covers_apart(*outline_index(layer(j)), layers[layer(j)].regions, a.inner, inner_runs)) continue;
        if (std::any_of(innermost.begin(), innermost.end(), [&](std::size_t m) { return holds(layer(j), layer(m)); })) continue;
        innermost.erase(std::remove_if(innermost.begin(), innermost.end(), [&](std::size_t m) { return holds(layer(m), layer(j)); }),
                        innermost.end());
        innermost.push_back(j);
      }
      Regions all;
      for (const std::size_t j : innermost) {
        all = polygon::unite(all, j == 1 ? next : polygon::subtract(a.inner, layers[layer(j)].regions));
      }
      return all;
    };
    Regions solid = polygon::unite(exposed(up, true, next_up), exposed(down, false, next_down));
    if (s.horizontal_hatching) {
      a.hatched_top = std::move(next_up);
      a.hatched_bottom = std::move(next_down);
      // Where a layer is both a top and a bottom (a one-layer plate), the top is hatched.
      a.hatched_bottom = polygon::subtract(a.hatched_bottom, a.hatched_top);
      solid = polygon::subtract(polygon::subtract(solid, a.hatched_top), a.hatched_bottom);
    }
    a.skin = std::move(solid);
    Regions not_infill = polygon::unite(a.skin, polygon::unite(a.hatched_top, a.hatched_bottom));
    a.infill = polygon::subtract(a.inner, not_infill);
  });
  return areas;
}

}  // namespace hatch3d::toolpath
