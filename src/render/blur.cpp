// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a value buffer, its weights (coverage), the picture size and a kernel. Output: the
// normalised convolution sum k w v / sum k w (see blur_several.cpp for how).
#include <utility>
#include <vector>

#include "internal/blur_several.h"
#include "render/render.h"

namespace hatch3d::render {

std::vector<float> blur(const std::vector<float>& values, const std::vector<float>& weights, int width, int height,
                        const BlurKernel& kernel) {
  return std::move(detail::blur_several({{&values, &weights}}, width, height, kernel)[0]);
}

}  // namespace hatch3d::render
