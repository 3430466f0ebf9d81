// SPDX-License-Identifier: GPL-3.0-or-later
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "core/wait_on_unwind.h"
#include "pipeline/pipeline.h"

namespace hatch3d::pipeline {

PlanTotals plan_layers(const mesh::TexturedMesh& m, const texture::MeshTones& tones, const tone::ToneMap& tone_map,
                       const slice::Slicer& slicer, const PrintSetup& setup, const PlanSink& sink,
                       const PlanSink& plain_sink, slice::SliceReport& slice_report, const ProgressCallback& progress,
                       const texture::VerticalProbe* given_probe) {
  const hatch::LightnessAt lightness = white_share_on_outlines(m, tones, tone_map);
  // Unless given, the skins' ray index is built beside the first window's slicing and hatching,
  // which do not need it; the first planning waits for it.
  std::optional<texture::VerticalProbe> own_probe;
  const texture::VerticalProbe* probe = given_probe;
  tbb::task_group probing;
  if (!probe) probing.run([&] { probe = &own_probe.emplace(m); });
  const core::WaitOnUnwind probe_guard{probing};
  const toolpath::SkinLightness skin = [&](double x, double y, double z, bool upward) -> std::optional<double> {
    const texture::SurfaceHit hit = probe->first_hit(x, y, z, upward);
    if (hit.triangle == texture::kNoTriangle) return std::nullopt;
    const double tone = texture::tone_at(tones, m, hit.triangle, hit.barycentric);
    // A skin is horizontal hatching: with a calibration, the curves of the face it sees.
    return tone_map.calibrated() ? tone_map.white_share(tone, surface_of_triangle(m, hit.triangle)) : tone_map.white_share(tone);
  };
  const toolpath::ToolpathSettings& planning = setup.planning;
  toolpath::ToolpathSettings plain_planning = planning;
  plain_planning.horizontal_hatching = false;

  PlanTotals totals;
  const std::size_t n = slicer.layer_count();
  double thinnest = std::numeric_limits<double>::infinity();
  for (const auto& layer : slicer.planes()) thinnest = std::min(thinnest, layer.z_top - layer.z_bottom);
  const std::size_t context =
      std::max(toolpath::skin_context_layers(planning, thinnest), toolpath::skin_context_layers(plain_planning, thinnest));
  const std::size_t window = layer_window(context);  // the plans do not depend on it
  struct Rolling {  // hatched layers [first, first + layers.size()) of the stack
    std::size_t first = 0;
    std::vector<hatch::HatchedLayer> layers;
  };
  Rolling rolling, plain_rolling;
  const hatch::HatchSettings hatch_with = setup.hatched ? setup.hatching : hatch::without_hatching(setup.hatching);
  // Forgets the layers below `lo`, then slices and hatches layers up to `hi` (both ways when the
  // print without hatching is wanted). Forgetting first: no window from here on reads those
  // below, so they are not held while the new ones are hatched.
  auto advance = [&](std::size_t lo, std::size_t hi) {
    for (Rolling* r : {&rolling, &plain_rolling}) {
      const std::size_t gone = std::min(lo > r->first ? lo - r->first : 0, r->layers.size());
      r->layers.erase(r->layers.begin(), r->layers.begin() + static_cast<std::ptrdiff_t>(gone));
      r->first += gone;
    }
    const std::size_t have = rolling.first + rolling.layers.size();
    if (hi > have) {
      slice::LayerStack chunk;
      chunk.layers = slicer.slice(have, hi);
      for (const auto& layer : chunk.layers) slice::add_to_report(layer, slice_report);
      const std::size_t count = chunk.layers.size();
      // Planning reads only the resolved regions: the displaced loops they came from (as many
      // points again) are freed at once, not kept through the window and its context.
      auto keep = [](Rolling& r, std::vector<hatch::HatchedLayer> hatched) {
        for (auto& layer : hatched) {
          std::vector<hatch::DisplacedLoop>().swap(layer.displaced);
          r.layers.push_back(std::move(layer));
        }
      };
      keep(rolling, hatch::hatch_layers(chunk, lightness, hatch_with, 0, count));
      if (plain_sink) keep(plain_rolling, hatch::hatch_layers(chunk, lightness, hatch::without_hatching(setup.hatching), 0, count));
    }
  };
  toolpath::ToolpathSettings quiet = planning;
  quiet.progress = nullptr;
  plain_planning.progress = nullptr;
  // An ooze shield leans on the layers above it (top-down), so it needs the whole stack first:
  // one extra slicing pass, keeping only each layer's outline points (their convex hull decides).
  toolpath::OozeShields shields;
  if (planning.ooze_shield) {
    std::vector<std::vector<toolpath::Vec2>> points(n);
    std::vector<double> heights(n);
    for (std::size_t a = 0; a < n; a += window) {
      const std::size_t b = std::min(n, a + window);
      for (auto& layer : slicer.slice(a, b)) {
        heights[layer.index] = layer.z_top - layer.z_bottom;
        std::vector<toolpath::Vec2> all;
        for (const auto& loop : layer.loops)
          for (const auto& p : loop.points) all.push_back(p.xy);
        points[layer.index] = toolpath::convex_hull(all);
      }
    }
    shields = toolpath::ooze_shields(points, heights, planning);
  }
  const toolpath::OozeShields* shield_rings = planning.ooze_shield ? &shields : nullptr;
  // The sinks (writing G-code: serial) take one window's plans while the next window is planned,
  // one window at a time and in order, so neither core waits for the writing.
  tbb::task_group writing;
  std::vector<toolpath::LayerPlan> to_write, plain_to_write;
  const core::WaitOnUnwind guard{writing};
  for (std::size_t a = 0; a < n; a += window) {
    if (progress) progress("slicing, hatching, planning", static_cast<double>(a) / static_cast<double>(n));
    const std::size_t b = std::min(n, a + window);
    const std::size_t lo = a > context ? a - context : 0, hi = std::min(n, b + context);
    advance(lo, hi);
    if (a == 0) probing.wait();
    std::vector<toolpath::LayerPlan> plans =
        toolpath::plan_toolpaths(rolling.layers, skin, quiet, a - rolling.first, b - rolling.first, shield_rings);
    for (const auto& plan : plans) {
      totals.hatched_skin_segments += plan.stats.hatched_skin_segments;
      totals.clamped_segments += plan.stats.clamped_segments;
    }
    std::vector<toolpath::LayerPlan> plain_plans;
    if (plain_sink) {
      plain_plans = toolpath::plan_toolpaths(plain_rolling.layers, skin, plain_planning, a - plain_rolling.first,
                                             b - plain_rolling.first, shield_rings);
    }
    writing.wait();  // the window before is written (a sink's exception comes out here)
    to_write = std::move(plans);
    plain_to_write = std::move(plain_plans);
    writing.run([&] {
      for (auto& plan : to_write) sink(std::move(plan));
      for (auto& plan : plain_to_write) plain_sink(std::move(plan));
    });
  }
  writing.wait();
  probing.wait();  // done already, unless the stack had no window
  if (progress) progress("slicing, hatching, planning", 1.0);
  return totals;
}

}  // namespace hatch3d::pipeline
