// SPDX-License-Identifier: GPL-3.0-or-later
// Every layer: displace its outlines (colour by parity), then resolve them to the region of
// positive winding number and nest the resulting rings into regions with holes.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "hatch/hatch.h"
#include "polygon/polygon.h"

namespace hatch3d::hatch {
namespace {

std::vector<Region> resolve(const std::vector<DisplacedLoop>& loops, Arithmetic arithmetic, std::size_t& ring_count,
                            std::size_t& crossings) {
  std::vector<polygon::Ring> rings;
  for (const DisplacedLoop& loop : loops) {
    if (loop.points.size() < 3) continue;
    polygon::Ring ring;
    ring.points = loop.points;
    ring.ids = loop.segment;
    rings.push_back(std::move(ring));
  }
  polygon::ResolveStats stats;
  const std::vector<polygon::Ring> resolved = polygon::resolve_positive_winding(rings, &stats, arithmetic);
  ring_count = resolved.size();
  crossings = stats.crossings;
  return polygon::to_regions(resolved);
}

}  // namespace

void accumulate(DisplaceStats& a, const DisplaceStats& b) {
  if (b.offsets_seen > 0) {
    a.min_offset = a.offsets_seen == 0 ? b.min_offset : std::min(a.min_offset, b.min_offset);
    a.max_offset = a.offsets_seen == 0 ? b.max_offset : std::max(a.max_offset, b.max_offset);
  }
  a.offsets_seen += b.offsets_seen;
  a.samples += b.samples;
  a.shortcut_corners += b.shortcut_corners;
  a.bevelled_corners += b.bevelled_corners;
  a.mean_offset_corners += b.mean_offset_corners;
  a.dropped_samples += b.dropped_samples;
  a.collapsed_loops += b.collapsed_loops;
}

std::vector<HatchedLayer> hatch_layers(const slice::LayerStack& stack, const LightnessAt& lightness,
                                       const HatchSettings& settings) {
  return hatch_layers(stack, lightness, settings, 0, stack.layers.size());
}

std::vector<HatchedLayer> hatch_layers(const slice::LayerStack& stack, const LightnessAt& lightness,
                                       const HatchSettings& settings, std::size_t begin, std::size_t end) {
  validate(settings);
  end = std::min(end, stack.layers.size());
  begin = std::min(begin, end);
  std::vector<HatchedLayer> out(end - begin);
  tbb::parallel_for(begin, end, [&](std::size_t k) {
    const slice::Layer& layer = stack.layers[k];
    HatchedLayer& h = out[k - begin];
    h.index = layer.index;
    h.z = layer.z;
    h.z_bottom = layer.z_bottom;
    h.z_top = layer.z_top;
    h.colour = layer_colour(layer.index, settings);
    const double height = layer.z_top - layer.z_bottom;
    const bool seen_blend = settings.blend == Blend::seen;
    SeenProfile profile;  // a segment's samples come one after another: one profile for them
    for (const slice::Loop& loop : layer.loops) {
      std::size_t profile_of = static_cast<std::size_t>(-1);
      const OffsetAt offset = [&](std::size_t i, double t) {
        const slice::OutlineSegment& s = loop.segments[i];
        if (s.triangle == slice::kNone) return settings.static_offset_mm;  // a joined gap: no surface
        if (!seen_blend) return hatch_offset(lightness(s, t), height, s.normal, h.colour, settings);
        if (profile_of != i) seen_profile(height, s.normal, settings, profile), profile_of = i;
        return seen_offset(profile, lightness(s, t), h.colour, settings);
      };
      h.displaced.push_back(displace_loop(loop, offset, settings, h.stats));
    }
    h.regions = resolve(h.displaced, settings.arithmetic, h.resolved_rings, h.crossings);
  });
  return out;
}

}  // namespace hatch3d::hatch
