// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cstdio>
#include <string>

#include "preview/outlines.h"

namespace hatch3d::preview {
namespace {

std::string escape_html(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string layer_label(const slice::Layer& layer) {
  double area = 0;
  std::size_t points = 0, gaps = 0;
  for (const auto& loop : layer.loops) {
    area += loop.area;
    points += loop.points.size();
    gaps += loop.closed_gap ? 1 : 0;
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "layer %zu: z = %.3f mm, %zu loops, %zu points, %.3f mm\u00b2", layer.index, layer.z,
                layer.loops.size(), points, area);
  std::string label = buf;
  if (gaps) label += ", " + std::to_string(gaps) + " gaps closed";
  if (!layer.skipped.empty()) label += ", " + std::to_string(layer.skipped.size()) + " open outlines skipped";
  return label;
}

}  // namespace

// Plain HTML and a few lines of script, nothing fetched: the page works from a file:// URL, offline,
// and can be mailed or attached as it is. Only the chosen layer is displayed; the rest are hidden.
std::string outlines_html(const slice::LayerStack& stack, LayerRange range, const SegmentTone& tone,
                          const std::string& title) {
  const std::size_t end = std::min(range.end, stack.layers.size());
  const std::size_t begin = std::min(range.begin, end);
  const Frame frame = picture_frame(stack, {begin, end});
  const std::string t = escape_html(title);
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<title>hatch3d outlines: " + t + "</title>\n";
  out += "<style>\n"
         "body{margin:0;font-family:sans-serif;background:#202020;color:#eee}\n"
         "header{display:flex;gap:12px;align-items:center;padding:8px 12px;height:40px;box-sizing:border-box}\n"
         "header input{flex:1}\n"
         ".layer svg{display:block;margin:auto;width:auto;height:calc(100vh - 48px);max-width:100vw}\n"
         "</style>\n</head>\n<body>\n";
  out += "<header><span>" + t + "</span><input type=\"range\" id=\"slider\" min=\"0\" max=\"" +
         std::to_string(end > begin ? end - begin - 1 : 0) + "\" value=\"0\" step=\"1\"><span id=\"label\"></span></header>\n";
  out += "<main>\n";
  for (std::size_t i = begin; i < end; ++i) {
    const auto& layer = stack.layers[i];
    out += "<div class=\"layer\" data-index=\"" + std::to_string(layer.index) + "\" data-label=\"" +
           escape_html(layer_label(layer)) + "\"" + (i == begin ? "" : " hidden") + ">\n";
    out += layer_svg(layer, frame, tone);
    out += "</div>\n";
  }
  out += "</main>\n";
  // The address names the layer shown (outlines.html#120), so a note can point at one.
  out += "<script>\n"
         "const layers = document.querySelectorAll('.layer');\n"
         "const slider = document.getElementById('slider');\n"
         "const label = document.getElementById('label');\n"
         "function show(i) {\n"
         "  layers.forEach((l, k) => { l.hidden = k !== i; });\n"
         "  label.textContent = layers.length ? layers[i].dataset.label : 'no layers';\n"
         "}\n"
         "function from_address() {\n"
         "  const m = /^#(\\d+)$/.exec(location.hash);\n"
         "  const i = m && layers.length ? Number(m[1]) - Number(layers[0].dataset.index) : -1;\n"
         "  if (i >= 0 && i < layers.length) slider.value = i;\n"
         "  show(Number(slider.value));\n"
         "}\n"
         "slider.addEventListener('input', () => {\n"
         "  show(Number(slider.value));\n"
         "  if (layers.length) history.replaceState(null, '', '#' + layers[Number(slider.value)].dataset.index);\n"
         "});\n"
         "window.addEventListener('hashchange', from_address);\n"
         "from_address();\n"
         "</script>\n</body>\n</html>\n";
  return out;
}

}  // namespace hatch3d::preview
