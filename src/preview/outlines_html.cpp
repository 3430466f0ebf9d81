// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "preview/outlines.h"
#include "internal/page.h"

namespace hatch3d::preview {
namespace {

std::string layer_label(const slice::Layer& layer) {
  double area = 0;
  std::size_t points = 0, gaps = 0;
  for (const auto& loop : layer.loops) {
    area += loop.area;
    points += loop.points.size();
    gaps += loop.closed_gap ? 1 : 0;
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "layer %zu: z = %.3f mm, %zu loops, %zu points, %.3f mm\u00b2", layer.index, layer.z,
                layer.loops.size(), points, area);
  std::string label = buf;
  if (gaps) label += ", " + std::to_string(gaps) + " gaps closed";
  if (!layer.skipped.empty()) label += ", " + std::to_string(layer.skipped.size()) + " open outlines skipped";
  return label;
}

}  // namespace

// The common slider page (page.h) with one outline picture per layer.
std::string outlines_html(const slice::LayerStack& stack, LayerRange range, const SegmentTone& tone,
                          const std::string& title) {
  const std::size_t end = std::min(range.end, stack.layers.size());
  const std::size_t begin = std::min(range.begin, end);
  const Frame frame = picture_frame(stack, {begin, end});
  std::vector<page::PageLayer> layers;
  layers.reserve(end - begin);
  for (std::size_t i = begin; i < end; ++i) {
    const auto& layer = stack.layers[i];
    layers.push_back({layer.index, layer_label(layer), layer_svg(layer, frame, tone)});
  }
  return page::layer_page("outlines", title, layers);
}

}  // namespace hatch3d::preview
