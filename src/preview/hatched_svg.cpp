// SPDX-License-Identifier: GPL-3.0-or-later
// Hatched layer pictures and their slider page.
#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "preview/hatched.h"
#include "internal/page.h"

namespace hatch3d::preview {
namespace {

using page::put_width;
using page::put_xy;

const char* colour_name(hatch::Colour c) { return c == hatch::Colour::black ? "black" : "white"; }

template <class Points, class Get>
void put_polygon(std::string& out, const Points& points, const Get& xy) {
  out += "<polygon points=\"";
  for (std::size_t i = 0; i < points.size(); ++i) put_xy(out, xy(points[i]), i == 0);
  out += "\"/>\n";
}

void put_ring_path(std::string& out, const std::vector<hatch::Vec2>& ring) {
  if (ring.size() < 3) return;
  out += 'M';
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (i == 1) out += " L";
    put_xy(out, ring[i], false);
  }
  out += " Z";
}

std::string offsets_text(const hatch::DisplaceStats& s) {
  if (s.offsets_seen == 0) return "no offsets";
  char buf[80];
  std::snprintf(buf, sizeof buf, "offsets %.3f to %.3f mm", s.min_offset, s.max_offset);
  return buf;
}

std::string layer_label(const hatch::HatchedLayer& layer, const slice::Layer& slice_layer) {
  double slice_area = 0;
  for (const auto& loop : slice_layer.loops) slice_area += loop.area;
  std::size_t holes = 0;
  for (const auto& r : layer.regions) holes += r.holes.size();
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "layer %zu (%s): z = %.3f mm, %zu regions, %zu holes, %.3f mm\u00b2 (slice %.3f mm\u00b2), %zu samples, ",
                layer.index, colour_name(layer.colour), layer.z, layer.regions.size(), holes, regions_area(layer.regions),
                slice_area, layer.stats.samples);
  return buf + offsets_text(layer.stats);
}

}  // namespace

LayerRange hatched_range(const slice::LayerStack& stack, const std::vector<hatch::HatchedLayer>& hatched, LayerRange range) {
  const std::size_t end = std::min(range.end, stack.layers.size());
  const std::size_t begin = std::min(range.begin, end);
  bool ok = hatched.size() == end - begin;
  for (std::size_t k = 0; ok && k < hatched.size(); ++k) ok = hatched[k].index == stack.layers[begin + k].index;
  if (!ok) throw std::invalid_argument("hatched layers do not match the layer range");
  return {begin, end};
}

Frame hatched_frame(const slice::LayerStack& stack, const std::vector<hatch::HatchedLayer>& hatched, LayerRange range) {
  range = hatched_range(stack, hatched, range);
  constexpr double inf = std::numeric_limits<double>::infinity();
  double x0 = inf, y0 = inf, x1 = -inf, y1 = -inf;
  const auto add = [&](const std::array<double, 2>& p) {
    x0 = std::min(x0, p[0]);
    y0 = std::min(y0, p[1]);
    x1 = std::max(x1, p[0]);
    y1 = std::max(y1, p[1]);
  };
  for (std::size_t i = range.begin; i < range.end; ++i) {
    for (const auto& loop : stack.layers[i].loops) {
      for (const auto& p : loop.points) add(p.xy);
    }
  }
  for (const auto& layer : hatched) {
    for (const auto& loop : layer.displaced) {
      for (const auto& p : loop.points) add(p);
    }
    for (const auto& r : layer.regions) {
      for (const auto& p : r.outer) add(p);  // holes lie inside
    }
  }
  return page::frame_around(x0, y0, x1, y1);
}

std::string hatched_layer_svg(const hatch::HatchedLayer& layer, const slice::Layer* slice_layer, const Frame& frame) {
  const double size = std::max(frame.x_max - frame.x_min, frame.y_max - frame.y_min);
  char label[160];
  std::snprintf(label, sizeof label, "layer %zu (%s), z = %.3f mm (%.3f to %.3f)", layer.index, colour_name(layer.colour),
                layer.z, layer.z_bottom, layer.z_top);
  std::string out = page::svg_begin(frame, label);
  // The resolved regions, filled in the filament's colour; evenodd leaves the holes open.
  out += layer.colour == hatch::Colour::black ? "<g class=\"regions\" fill=\"rgb(0,0,0)\""
                                              : "<g class=\"regions\" fill=\"rgb(255,255,255)\"";
  out += " fill-rule=\"evenodd\" stroke=\"none\">\n";
  for (const auto& r : layer.regions) {
    out += "<path d=\"";
    put_ring_path(out, r.outer);
    for (const auto& hole : r.holes) {
      out += ' ';
      put_ring_path(out, hole);
    }
    out += "\"/>\n";
  }
  out += "</g>\n";
  // 1 px lines at 800 px: the offsets (a tenth of a mm) show when zoomed in.
  const double line = size / 800, dot = size / 200;
  if (slice_layer) {
    out += "<g class=\"slice\" fill=\"none\" stroke=\"rgb(255,150,0)\" stroke-linejoin=\"round\" stroke-width=\"";
    put_width(out, line);
    out += "\">\n";
    for (const auto& loop : slice_layer->loops) {
      if (loop.points.size() >= 2) put_polygon(out, loop.points, [](const slice::OutlinePoint& p) { return p.xy; });
    }
    out += "</g>\n";
  }
  out += "<g class=\"displaced\" fill=\"none\" stroke=\"rgb(230,30,30)\" stroke-linejoin=\"round\" stroke-width=\"";
  put_width(out, line);
  out += "\" stroke-dasharray=\"";
  put_width(out, dot);
  out += ' ';
  put_width(out, dot);
  out += "\">\n";
  for (const auto& loop : layer.displaced) {
    if (loop.points.size() >= 2) put_polygon(out, loop.points, [](const hatch::Vec2& p) { return p; });
  }
  out += "</g>\n</svg>\n";
  return out;
}

std::string hatched_html(const slice::LayerStack& stack, const std::vector<hatch::HatchedLayer>& hatched,
                         LayerRange range, const std::string& title) {
  range = hatched_range(stack, hatched, range);
  const Frame frame = hatched_frame(stack, hatched, range);
  std::vector<page::PageLayer> layers;
  layers.reserve(hatched.size());
  for (std::size_t k = 0; k < hatched.size(); ++k) {
    const slice::Layer& s = stack.layers[range.begin + k];
    layers.push_back({hatched[k].index, layer_label(hatched[k], s), hatched_layer_svg(hatched[k], &s, frame)});
  }
  page::PageExtras extras;
  extras.style = "header label{white-space:nowrap}\nheader label input{flex:none}\nbody.no-displaced .displaced{display:none}\n";
  extras.header = "<label><input type=\"checkbox\" id=\"displaced\" checked> loops before resolution</label>";
  extras.script =
      "const displaced = document.getElementById('displaced');\n"
      "function show_displaced() { document.body.classList.toggle('no-displaced', !displaced.checked); }\n"
      "displaced.addEventListener('change', show_displaced);\n"
      "show_displaced();\n";
  return page::layer_page("hatched outlines", title, layers, extras);
}

}  // namespace hatch3d::preview
