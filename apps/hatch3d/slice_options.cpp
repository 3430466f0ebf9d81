// SPDX-License-Identifier: GPL-3.0-or-later
#include "apps/hatch3d/slice_options.h"

#include <cmath>

#include "apps/hatch3d/settings_options.h"
#include "core/error.h"

namespace hatch3d::cli {
namespace {

std::optional<std::size_t> parse_index(const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 9) return std::nullopt;
  return static_cast<std::size_t>(std::stoul(text));
}

}  // namespace

void apply_slice_options(const SliceCliOptions& o, settings::Settings& s) {
  apply_setting_option(s, "layer_height", o.layer_height);
  apply_setting_option(s, "first_layer_height", o.first_layer_height);
  apply_setting_option(s, "plane_position", o.plane_position);
  apply_setting_option(s, "max_gap", o.max_gap);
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
  add_setting_option(sub, "layer_height", o.layer_height);
  add_setting_option(sub, "first_layer_height", o.first_layer_height);
  add_setting_option(sub, "plane_position", o.plane_position);
  add_setting_option(sub, "max_gap", o.max_gap);
  if (!what.empty())
    sub.add_option("--layers", o.layers, "Layers to " + what + ": A:B (inclusive, from 0), A:, :B or A (default: all)");
}

}  // namespace hatch3d::cli
