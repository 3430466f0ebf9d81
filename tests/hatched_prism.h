// SPDX-License-Identifier: GPL-3.0-or-later
// Hand-made hatched layers for the toolpath tests: a prism whose every layer is the same regions.
#pragma once
#include <cstddef>
#include <vector>

#include "hatch/hatch.h"

namespace hatch3d::test {

// A prism of `count` layers of 0.1 mm whose every layer is `regions`, colours by parity (black first).
inline std::vector<hatch::HatchedLayer> prism(const std::vector<hatch::Region>& regions, std::size_t count) {
  std::vector<hatch::HatchedLayer> layers(count);
  for (std::size_t i = 0; i < count; ++i) {
    layers[i].index = i;
    layers[i].z_bottom = 0.1 * static_cast<double>(i);
    layers[i].z_top = layers[i].z_bottom + 0.1;
    layers[i].z = layers[i].z_bottom + 0.05;
    layers[i].colour = i % 2 == 0 ? hatch::Colour::black : hatch::Colour::white;
    layers[i].regions = regions;
  }
  return layers;
}

}  // namespace hatch3d::test
