// SPDX-License-Identifier: GPL-3.0-or-later
// Layer extents and slicing planes. Each top is computed as first + k * h (not accumulated),
// so plane heights do not drift over thousands of layers.
#include <cmath>
#include <string>

#include "core/error.h"
#include "slice/slice.h"

namespace hatch3d::slice {
namespace {

void require(bool ok, const char* setting, const std::string& reason) {
  if (!ok) throw InputError(setting, reason);
}

}  // namespace

std::vector<Layer> layer_planes(double z_max, const SliceOptions& o) {
  require(std::isfinite(o.layer_height) && o.layer_height > 0 && o.layer_height <= 10, "--layer-height",
          "must lie in (0, 10] mm");
  require(std::isfinite(o.first_layer_height) && o.first_layer_height > 0 && o.first_layer_height <= 10,
          "--first-layer-height", "must lie in (0, 10] mm");
  require(o.plane_position >= 0 && o.plane_position <= 1, "--plane-position", "must lie in [0, 1]");
  require(o.max_gap_mm >= 0 && std::isfinite(o.max_gap_mm), "--max-gap", "must be a non-negative number of mm");
  require(std::isfinite(z_max), "--layer-height", "the model's height is not finite");
  std::vector<Layer> layers;
  if (!(z_max > 0)) return layers;
  const double count = std::ceil((z_max - o.first_layer_height) / o.layer_height) + 1;
  require(count <= 2e6, "--layer-height", "would make " + std::to_string(static_cast<long long>(count)) +
                                              " layers (more than 2 million): check the units");
  for (std::size_t k = 0;; ++k) {
    Layer layer;
    layer.index = k;
    layer.z_bottom = k == 0 ? 0.0 : o.first_layer_height + double(k - 1) * o.layer_height;
    layer.z_top = o.first_layer_height + double(k) * (k == 0 ? 0.0 : o.layer_height);
    if (layer.z_bottom >= z_max) break;
    // The ends exactly, so that planes at a layer's top or bottom hit faces there exactly.
    layer.z = o.plane_position == 1.0   ? layer.z_top
              : o.plane_position == 0.0 ? layer.z_bottom
                                        : layer.z_bottom + o.plane_position * (layer.z_top - layer.z_bottom);
    layers.push_back(layer);
  }
  return layers;
}

}  // namespace hatch3d::slice
