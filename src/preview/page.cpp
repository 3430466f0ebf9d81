// SPDX-License-Identifier: GPL-3.0-or-later
#include "internal/page.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/atomic_file.h"
#include "core/error.h"

namespace hatch3d::preview::page {

void put_mm(std::string& out, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  if (std::string(buf) == "-0.000") std::snprintf(buf, sizeof buf, "0.000");
  out += buf;
}

void put_width(std::string& out, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  out += buf;
}

void put_xy(std::string& out, const std::array<double, 2>& p, bool first) {
  if (!first) out += ' ';
  put_mm(out, p[0]);
  out += ',';
  put_mm(out, -p[1]);
}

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

Frame frame_around(double x0, double y0, double x1, double y1) {
  if (!(x0 <= x1 && y0 <= y1)) return {};  // nothing to show: a unit frame around the origin
  // A margin keeps thick strokes on the border inside the picture; the floor keeps a single
  // point or a thin sliver from giving a zero-sized view box.
  const double margin = 0.03 * std::max(x1 - x0, y1 - y0) + 0.5;
  return {x0 - margin, y0 - margin, x1 + margin, y1 + margin};
}

std::string svg_begin(const Frame& frame, const std::string& label) {
  const double w = frame.x_max - frame.x_min, h = frame.y_max - frame.y_min;
  const double size = std::max(w, h);
  // The longest side 800 px wide on its own; pages scale it with CSS.
  const double px = 800.0 / size;
  std::string out;
  out.reserve(4096);
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"";
  put_mm(out, frame.x_min);
  out += ' ';
  put_mm(out, -frame.y_max);
  out += ' ';
  put_mm(out, w);
  out += ' ';
  put_mm(out, h);
  out += "\" width=\"" + std::to_string(std::lround(w * px)) + "\" height=\"" + std::to_string(std::lround(h * px)) + "\">\n";
  out += "<title>" + label + "</title>\n";
  out += "<rect x=\"";
  put_mm(out, frame.x_min);
  out += "\" y=\"";
  put_mm(out, -frame.y_max);
  out += "\" width=\"";
  put_mm(out, w);
  out += "\" height=\"";
  put_mm(out, h);
  out += "\" fill=\"rgb(40,90,170)\"/>\n";
  // The label in px units scaled into mm: renderers hint tiny font sizes badly.
  out += "<text transform=\"translate(";
  put_mm(out, frame.x_min + size / 60);
  out += ' ';
  put_mm(out, -frame.y_max + size / 40);
  out += ") scale(";
  put_width(out, size / 800);
  out += ")\" font-family=\"sans-serif\" font-size=\"18\" fill=\"white\">" + label + "</text>\n";
  return out;
}

// Plain HTML and a few lines of script, nothing fetched: the page works from a file:// URL, offline,
// and can be mailed or attached as it is. Only the chosen layer is displayed; the rest are hidden.
std::string layer_page(const std::string& kind, const std::string& title, const std::vector<PageLayer>& layers,
                       const PageExtras& extras) {
  const std::string t = escape_html(title);
  std::size_t size = 8192;
  for (const auto& layer : layers) size += layer.svg.size() + layer.label.size() + 64;
  std::string out;
  out.reserve(size);
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<title>hatch3d " + kind + ": " + t + "</title>\n";
  out += "<style>\n"
         "body{margin:0;font-family:sans-serif;background:#202020;color:#eee}\n"
         "header{display:flex;gap:12px;align-items:center;padding:8px 12px;height:40px;box-sizing:border-box}\n"
         "header input{flex:1}\n"
         "header{position:relative;z-index:1;background:#202020}\n"
         "body{overflow:hidden}\nmain{touch-action:none;cursor:grab;overflow:visible}\n"
         ".layer svg{display:block;margin:auto;width:auto;height:calc(100vh - 48px);max-width:100vw}\n" +
         extras.style + "</style>\n</head>\n<body>\n";
  out += "<header><span>" + t + "</span><span title=\"wheel or + - to zoom, drag or arrows to pan, 0 to reset, "
         "Page Up / Page Down or [ ] for the layer\">&#8982;</span><input type=\"range\" id=\"slider\" min=\"0\" max=\"" +
         std::to_string(layers.empty() ? 0 : layers.size() - 1) + "\" value=\"0\" step=\"1\"><span id=\"label\"></span>" +
         extras.header + "</header>\n";
  out += "<main>\n";
  for (std::size_t i = 0; i < layers.size(); ++i) {
    out += "<div class=\"layer\" data-index=\"" + std::to_string(layers[i].index) + "\" data-label=\"" +
           escape_html(layers[i].label) + "\"" + (i == 0 ? "" : " hidden") + ">\n";
    out += layers[i].svg;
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
         // Zoom and pan, one view for every layer (so that a layer change keeps the place looked
         // at): the wheel zooms about the cursor, a drag pans, + and - zoom, the arrows pan, 0
         // resets, Page Up / Page Down (or [ and ]) change the layer. 0.1 mm offsets need about x20.
         "const main = document.querySelector('main');\n"
         "const view = {s: 1, x: 0, y: 0};\n"
         "function apply() {\n"
         "  main.style.transformOrigin = '0 0';\n"
         "  main.style.transform = `translate(${view.x}px, ${view.y}px) scale(${view.s})`;\n"
         "  main.dataset.zoom = view.s.toFixed(3);\n"
         "}\n"
         "function zoom(f, cx, cy) {\n"
         "  const s = Math.min(200, Math.max(1, view.s * f));\n"
         "  view.x = cx - (cx - view.x) * s / view.s;\n"
         "  view.y = cy - (cy - view.y) * s / view.s;\n"
         "  view.s = s;\n"
         "  if (s === 1) view.x = view.y = 0;\n"
         "  apply();\n"
         "}\n"

         "main.addEventListener('wheel', (e) => {\n"
         "  e.preventDefault();\n"
         "  const r = main.parentElement.getBoundingClientRect();\n"
         "  zoom(Math.exp(-e.deltaY / 300), e.clientX - r.left, e.clientY - r.top - main.offsetTop);\n"
         "}, {passive: false});\n"
         "let drag = null;\n"
         "main.addEventListener('pointerdown', (e) => { drag = {x: e.clientX - view.x, y: e.clientY - view.y}; });\n"
         "window.addEventListener('pointermove', (e) => {\n"
         "  if (!drag) return;\n"
         "  view.x = e.clientX - drag.x; view.y = e.clientY - drag.y; apply();\n"
         "});\n"
         "window.addEventListener('pointerup', () => { drag = null; });\n"
         "function step(d) {\n"
         "  const i = Math.min(layers.length - 1, Math.max(0, Number(slider.value) + d));\n"
         "  slider.value = i;\n"
         "  slider.dispatchEvent(new Event('input'));\n"
         "}\n"
         "window.addEventListener('keydown', (e) => {\n"
         "  if (e.target === slider && (e.key.startsWith('Arrow') || e.key.startsWith('Page'))) return;\n"
         "  const c = {x: innerWidth / 2, y: innerHeight / 2};\n"
         "  const moves = {ArrowLeft: [60, 0], ArrowRight: [-60, 0], ArrowUp: [0, 60], ArrowDown: [0, -60]};\n"
         "  if (e.key === '+' || e.key === '=') zoom(1.25, c.x, c.y);\n"
         "  else if (e.key === '-') zoom(0.8, c.x, c.y);\n"
         "  else if (e.key === '0') { view.s = 1; view.x = view.y = 0; apply(); }\n"
         "  else if (moves[e.key]) { view.x += moves[e.key][0]; view.y += moves[e.key][1]; apply(); }\n"
         "  else if (e.key === 'PageUp' || e.key === ']') step(1);\n"
         "  else if (e.key === 'PageDown' || e.key === '[') step(-1);\n"
         "  else return;\n"
         "  e.preventDefault();\n"
         "});\n"
         "apply();\n" +
         extras.script + "</script>\n</body>\n</html>\n";
  return out;
}

void prepare_folder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw InputError(dir, "exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir, "cannot create the folder: " + ec.message());
}

void write_text(const std::string& path, const std::string& text) {
  write_file_atomically(path, [&text](std::ostream& out) { out.write(text.data(), static_cast<std::streamsize>(text.size())); });
}

}  // namespace hatch3d::preview::page
