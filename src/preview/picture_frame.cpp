// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <limits>

#include "preview/outlines.h"
#include "internal/page.h"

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
  return page::frame_around(x0, y0, x1, y1);
}

}  // namespace hatch3d::preview
