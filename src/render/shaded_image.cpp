// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a render. Output: its shaded picture as an RGB image.
#include "render/render.h"

namespace hatch3d::render {

Image shaded_image(const Render& render) { return {render.width, render.height, 3, render.rgb}; }

}  // namespace hatch3d::render
