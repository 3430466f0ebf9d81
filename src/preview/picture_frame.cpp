// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <limits>

#include "preview/outlines.h"

namespace hatch3d::preview {

Frame picture_frame(const slice::LayerStack& stack, LayerRange range) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double x0 = inf, y0 = inf, x1 = -inf, y1 = -inf;
  for (std::size_t i = range.begin; i < std::min(range.end, stack.layers.size()); ++i) {
    for (const auto& loop : stack.layers[i].loops) {
      for (const auto& p : loop.points) {
        x0 = std::min(x0, p.xy[0]);
        y0 = std::min(y0, p.xy[1]);
        x1 = std::max(x1, p.xy[0]);
        y1 = std::max(y1, p.xy[1]);
      }
    }
  }
  if (!(x0 <= x1 && y0 <= y1)) return {};  // nothing to show: a unit frame around the origin
  // A margin keeps thick strokes on the border inside the picture; the floor keeps a single
  // point or a thin sliver from giving a zero-sized view box.
  const double margin = 0.03 * std::max(x1 - x0, y1 - y0) + 0.5;
  return {x0 - margin, y0 - margin, x1 + margin, y1 + margin};
}

}  // namespace hatch3d::preview
