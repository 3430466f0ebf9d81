// SPDX-License-Identifier: GPL-3.0-or-later
// Hand-made hatched layers for the toolpath tests: stacks of 0.1 mm layers whose regions are
// given per layer, and the prism whose every layer is the same regions.
#pragma once
#include <cstddef>
#include <vector>

#include "hatch/hatch.h"

namespace hatch3d::test {

// `count` layers of 0.1 mm, layer i's regions shape(i), colours by parity (black first).
template <class Shape>
std::vector<hatch::HatchedLayer> stack(std::size_t count, Shape&& shape) {
  std::vector<hatch::HatchedLayer> layers(count);
  for (std::size_t i = 0; i < count; ++i) {
    layers[i].index = i;
    layers[i].z_bottom = 0.1 * static_cast<double>(i);
    layers[i].z_top = layers[i].z_bottom + 0.1;
    layers[i].z = layers[i].z_bottom + 0.05;
    layers[i].colour = i % 2 == 0 ? hatch::Colour::black : hatch::Colour::white;
    layers[i].regions = shape(i);
  }
  return layers;
}

// A prism of `count` layers of 0.1 mm whose every layer is `regions`, colours by parity (black first).
inline std::vector<hatch::HatchedLayer> prism(const std::vector<hatch::Region>& regions, std::size_t count) {
  return stack(count, [&regions](std::size_t) { return regions; });
}

}  // namespace hatch3d::test
