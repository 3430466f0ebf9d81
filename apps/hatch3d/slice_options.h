// SPDX-License-Identifier: GPL-3.0-or-later
// Options every command that slices shares: layer heights, plane position, gap joining, and
// which layers to work on (--layers A:B).
#pragma once
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "preview/outlines.h"
#include "settings/settings.h"
#include "slice/slice.h"

namespace hatch3d::cli {

// The slicing options every command that slices takes: the settings layer_height,
// first_layer_height, plane_position and max_gap, each only when given.
struct SliceCliOptions {
  std::optional<std::string> layer_height, first_layer_height, plane_position, max_gap;
  std::string layers;  // "A:B", inclusive; empty: all (the outline commands)
};

// --layer-height, --first-layer-height, --plane-position, --max-gap; with `what` also --layers
// (`what` completes "Layers to ...", e.g. "draw" or "hatch and draw").
void add_slice_options(CLI::App& command, SliceCliOptions& options, const std::string& what = "");

// Puts the options given into `settings` (over the profile and --set), so that what a run used
// is what it records. Throws InputError naming the option.
void apply_slice_options(const SliceCliOptions& options, settings::Settings& settings);

// "A:B" (both inclusive, 0-based), "A:" (A to the top), ":B", or "A" (one layer).
struct RequestedLayers {
  bool given = false;
  std::size_t first = 0;
  std::optional<std::size_t> last;
};

RequestedLayers parse_layers(const std::string& text);                         // throws InputError
preview::LayerRange layer_range(const RequestedLayers& requested, std::size_t count);  // throws InputError

}  // namespace hatch3d::cli
