// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/render: render::blur of several buffers of one size with one kernel, whose
// transform is then computed once (the comparison blurs the target and the print).
#pragma once
#include <vector>

#include "render/render.h"

namespace hatch3d::render::detail {

struct BlurInput {
  const std::vector<float>* values;
  const std::vector<float>* weights;
};

std::vector<std::vector<float>> blur_several(const std::vector<BlurInput>& inputs, int width, int height,
                                             const BlurKernel& kernel);

}  // namespace hatch3d::render::detail
