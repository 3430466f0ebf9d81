// SPDX-License-Identifier: GPL-3.0-or-later
#include "apps/hatch3d/slice_options.h"

#include <cmath>

#include "core/error.h"

namespace hatch3d::cli {
namespace {

// Thicker than 10 mm is no FDM layer: most likely a unit mix-up (metres, or microns typed as mm).
void check_height(const char* name, double h) {
  if (!(h > 0.0 && h <= 10.0)) throw InputError(name, "must be greater than 0 and at most 10 mm");
}

std::optional<std::size_t> parse_index(const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 9) return std::nullopt;
  return static_cast<std::size_t>(std::stoul(text));
}

}  // namespace

slice::SliceOptions SliceCliOptions::slice_options() const {
  slice::SliceOptions base;
  base.layer_height = 0.1;
  base.first_layer_height = 0.1;
  base.plane_position = 0.5;
  base.max_gap_mm = 0.5;
  return slice_options(base);
}

slice::SliceOptions SliceCliOptions::slice_options(const slice::SliceOptions& base) const {
  const SliceCliOptions& o = *this;
  slice::SliceOptions s = base;
  if (o.layer_height) {
    check_height("--layer-height", *o.layer_height);
    s.layer_height = *o.layer_height;
    s.first_layer_height = *o.layer_height;
  }
  if (o.first_layer_height) {
    check_height("--first-layer-height", *o.first_layer_height);
    s.first_layer_height = *o.first_layer_height;
  }
  if (o.plane_position) {
    if (!(*o.plane_position >= 0.0 && *o.plane_position <= 1.0)) {
      throw InputError("--plane-position", "must lie in [0, 1] (0: the layer's bottom, 1: its top)");
    }
    s.plane_position = *o.plane_position;
  }
  if (o.max_gap_mm) {
    if (!(*o.max_gap_mm >= 0.0) || !std::isfinite(*o.max_gap_mm)) throw InputError("--max-gap", "must be a finite number >= 0");
    s.max_gap_mm = *o.max_gap_mm;
  }
  return s;
}

RequestedLayers parse_layers(const std::string& text) {
  RequestedLayers r;
  if (text.empty()) return r;
  r.given = true;
  const auto colon = text.find(':');
  const std::string a = text.substr(0, colon);
  const std::string b = colon == std::string::npos ? a : text.substr(colon + 1);
  const auto bad = [&text]() {
    return InputError("--layers", "expected A:B, A:, :B or A with layer indices counted from 0, got '" + text + "'");
  };
  if (!a.empty()) {
    const auto first = parse_index(a);
    if (!first) throw bad();
    r.first = *first;
  } else if (colon == std::string::npos) {
    throw bad();
  }
  if (!b.empty()) {
    r.last = parse_index(b);
    if (!r.last) throw bad();
    if (*r.last < r.first) throw InputError("--layers", "the last layer comes before the first in '" + text + "'");
  }
  return r;
}

preview::LayerRange layer_range(const RequestedLayers& r, std::size_t count) {
  if (!r.given) return {0, count};
  if (r.first >= count || (r.last && *r.last >= count)) {
    throw InputError("--layers", "outside the layers: this mesh has " + std::to_string(count) + " layers (0 to " +
                                     std::to_string(count ? count - 1 : 0) + ")");
  }
  return {r.first, r.last ? *r.last + 1 : count};
}

void add_slice_options(CLI::App& sub, SliceCliOptions& o, const std::string& what) {
  sub.add_option("--layer-height", o.layer_height, "Layer height in mm (default 0.1)");
  sub.add_option("--first-layer-height", o.first_layer_height, "Height of the first layer in mm (default: the layer height)");
  sub.add_option("--plane-position", o.plane_position, "Where each layer is sliced: 0 its bottom, 1 its top (default 0.5)");
  sub.add_option("--max-gap", o.max_gap_mm, "Open outlines whose ends lie closer (mm) are closed (default 0.5)");
  sub.add_option("--layers", o.layers, "Layers to " + what + ": A:B (inclusive, from 0), A:, :B or A (default: all)");
}

}  // namespace hatch3d::cli
