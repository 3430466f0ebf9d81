// SPDX-License-Identifier: GPL-3.0-or-later
// Input: what a G-code file says. Output: the colours of T0 and T1 as its settings give them.
#include <array>

#include "render/render.h"
#include "tone/tone.h"

namespace hatch3d::render {

std::array<colour::Srgb, 2> tool_colours(const GcodeRead& g) {
  std::array<colour::Srgb, 2> c{tone::kDefaultDark, tone::kDefaultLight};
  // Older hatch3d files: which tool printed the black layers, in the colours drawn then.
  if (g.black_tool == 1 || g.white_tool == 0) c = {tone::kDefaultLight, tone::kDefaultDark};
  for (std::size_t t = 0; t < 2; ++t)
    if (g.tool_colour[t]) c[t] = *g.tool_colour[t];
  return c;
}

}  // namespace hatch3d::render
