// SPDX-License-Identifier: GPL-3.0-or-later
// Options every command that slices shares: layer heights, plane position, gap joining, and
// which layers to work on (--layers A:B).
#pragma once
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "preview/outlines.h"
#include "slice/slice.h"

namespace hatch3d::cli {

struct SliceCliOptions {
  double layer_height = 0.1;
  std::optional<double> first_layer_height;  // default: the layer height
  double plane_position = 0.5;
  double max_gap_mm = 0.5;
  std::string layers;  // "A:B", inclusive; empty: all

  slice::SliceOptions slice_options() const;  // throws InputError naming the option
};

// `what` completes "Layers to ...", e.g. "draw" or "hatch and draw".
void add_slice_options(CLI::App& command, SliceCliOptions& options, const std::string& what);

// "A:B" (both inclusive, 0-based), "A:" (A to the top), ":B", or "A" (one layer).
struct RequestedLayers {
  bool given = false;
  std::size_t first = 0;
  std::optional<std::size_t> last;
};

RequestedLayers parse_layers(const std::string& text);                         // throws InputError
preview::LayerRange layer_range(const RequestedLayers& requested, std::size_t count);  // throws InputError

}  // namespace hatch3d::cli
