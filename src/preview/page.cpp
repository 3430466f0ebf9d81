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
         ".layer svg{display:block;margin:auto;width:auto;height:calc(100vh - 48px);max-width:100vw}\n" +
         extras.style + "</style>\n</head>\n<body>\n";
  out += "<header><span>" + t + "</span><input type=\"range\" id=\"slider\" min=\"0\" max=\"" +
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
         "from_address();\n" +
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
