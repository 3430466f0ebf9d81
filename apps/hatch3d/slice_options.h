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
  // Each only when given on the command line.
  std::optional<double> layer_height;        // default 0.1 mm
  std::optional<double> first_layer_height;  // default: the layer height
  std::optional<double> plane_position;      // default 0.5
  std::optional<double> max_gap_mm;          // default 0.5 mm
  std::string layers;  // "A:B", inclusive; empty: all

  // The options given, over the defaults above. Throws InputError naming the option.
  slice::SliceOptions slice_options() const;
  // The options given, over `base` (e.g. a profile's); --layer-height alone also sets the first
  // layer's height. Throws InputError naming the option.
  slice::SliceOptions slice_options(const slice::SliceOptions& base) const;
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
