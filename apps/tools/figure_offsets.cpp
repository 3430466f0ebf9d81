// SPDX-License-Identifier: GPL-3.0-or-later
// Figure 7 of the paper (Kuipers et al. 2017), drawn from the project's own engine: the variable
// offset of a hand-made polygon. Each segment has its own lightness L and so its own offset
// (eq. 1 of DESIGN.md on a white layer, C + a (2L - 1), with C and a exaggerated so that the
// offsets show at the polygon's size); hatch::displace_loop samples and displaces it (corners by
// eq. 3, inward corners shortcut, sharp outward corners bevelled at b = 1.1) and
// polygon::resolve_positive_winding keeps the region of positive winding number.
//
//   hatch3d_figure_offsets -o OUT.svg
//
// Writes OUT.svg and prints one JSON object on stdout (the counts the caption quotes). The
// picture follows the paper's colours: input polygon orange, sample points yellow, their offsets
// blue, corner offsets green, what the rules omit red (dropped samples, the bevelled tip, the
// stretch of a segment a shortcut passes), the displaced loop black, the resolved region grey.
// Which corner is a shortcut and which a bevel is worked out here from the public eq. 3
// (hatch::corner_offset) by the rules DESIGN.md states, and checked against the counts the
// engine reports: the tool fails (exit 1) rather than draw something the engine did not do.
// Deterministic: numbers are written with fixed precision, nothing depends on time or address.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "hatch/hatch.h"
#include "polygon/polygon.h"
#include "slice/slice.h"

namespace {

using hatch3d::hatch::Vec2;

// The polygon (mm, counter-clockwise): a block with a narrow slot (its offsets overlap: the
// resolution removes the crossing) and a sharp spike between two reflex corners.
const std::vector<Vec2> kPolygon = {
    {0, 0}, {20, 0}, {20, 9}, {13, 9}, {13, 4}, {11.8, 4}, {11.8, 9}, {8, 9}, {6, 17}, {4, 9}, {0, 9},
};
// Lightness of each segment (segment i runs from point i to point i + 1).
const std::vector<double> kLightness = {0.50, 0.15, 0.85, 0.75, 0.60, 0.90, 0.30, 0.95, 0.05, 0.40, 0.70};

constexpr double kScale = 40;   // px per mm
constexpr double kMargin = 60;  // px around the drawing
constexpr double kLegend = 150;  // px below it

struct Frame {
  double x0 = 0, y1 = 0;  // mm: left and top of the drawing
  double px(double x) const { return kMargin + (x - x0) * kScale; }
  double py(double y) const { return kMargin + (y1 - y) * kScale; }
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  if (s == "-0.00") s = "0.00";
  return s;
}

std::string pts(const Frame& f, const std::vector<Vec2>& p) {
  std::string s;
  for (std::size_t i = 0; i < p.size(); ++i) s += (i ? " " : "") + num(f.px(p[i][0])) + "," + num(f.py(p[i][1]));
  return s;
}

Vec2 add(const Vec2& a, const Vec2& b) { return {a[0] + b[0], a[1] + b[1]}; }
Vec2 sub(const Vec2& a, const Vec2& b) { return {a[0] - b[0], a[1] - b[1]}; }
Vec2 mul(const Vec2& a, double k) { return {a[0] * k, a[1] * k}; }
double dot(const Vec2& a, const Vec2& b) { return a[0] * b[0] + a[1] * b[1]; }
double len(const Vec2& a) { return std::hypot(a[0], a[1]); }

struct Svg {
  Frame f;
  std::ostringstream body;
  void line(const Vec2& a, const Vec2& b, const char* colour, double width, const char* dash = nullptr) {
    body << "<line x1=\"" << num(f.px(a[0])) << "\" y1=\"" << num(f.py(a[1])) << "\" x2=\"" << num(f.px(b[0]))
         << "\" y2=\"" << num(f.py(b[1])) << "\" stroke=\"" << colour << "\" stroke-width=\"" << num(width) << "\"";
    if (dash) body << " stroke-dasharray=\"" << dash << "\"";
    body << " stroke-linecap=\"round\"/>\n";
  }
  void circle(const Vec2& c, double r, const char* fill, const char* stroke) {
    body << "<circle cx=\"" << num(f.px(c[0])) << "\" cy=\"" << num(f.py(c[1])) << "\" r=\"" << num(r) << "\" fill=\""
         << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"1\"/>\n";
  }
  void text_px(double x, double y, const std::string& t, double size = 16, const char* anchor = "start",
               const char* colour = "#000000") {
    body << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" font-family=\"sans-serif\" font-size=\"" << num(size)
         << "\" text-anchor=\"" << anchor << "\" fill=\"" << colour << "\">" << t << "</text>\n";
  }
  void text(const Vec2& p, const std::string& t, double size = 16, const char* anchor = "start",
            const char* colour = "#000000") {
    text_px(f.px(p[0]), f.py(p[1]), t, size, anchor, colour);
  }
};

std::string grey_hex(double lightness) {
  // sRGB grey of CIE lightness L* = 100 L (as the project reads tones).
  const double l = 100 * lightness;
  const double y = l > 8 ? std::pow((l + 16) / 116, 3) : l / 903.3;
  const double s = y <= 0.0031308 ? 12.92 * y : 1.055 * std::pow(y, 1 / 2.4) - 0.055;
  const int v = static_cast<int>(std::lround(255 * std::min(1.0, std::max(0.0, s))));
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", v, v, v);
  return buf;
}

int fail(const std::string& message) {
  std::cerr << "error: hatch3d_figure_offsets: " << message << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hatch3d;
  std::string out;
  for (int i = 1; i < argc; ++i) {
    if ((!std::strcmp(argv[i], "-o") || !std::strcmp(argv[i], "--output")) && i + 1 < argc) {
      out = argv[++i];
    } else if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help")) {
      std::cout << "hatch3d_figure_offsets -o OUT.svg: figure 7 (variable offset, shortcut and bevelled corners)\n";
      return 0;
    } else {
      return fail(std::string("unknown argument ") + argv[i] + " (usage: hatch3d_figure_offsets -o OUT.svg)");
    }
  }
  if (out.empty()) return fail("missing -o OUT.svg");

  hatch::HatchSettings settings;
  settings.sampling_mm = 0.5;
  settings.static_offset_mm = 0.8;  // C (the paper's print: 0.1 mm; exaggerated to show)
  const double h = 0.1;
  settings.sag_ratio = 9;           // a = A h / 2 = 0.45 mm (the paper's print: A = 1.6, a = 0.08 mm)
  settings.bevel_ratio = 1.1;       // b, as in the paper's figure 7c
  hatch::validate(settings);
  const hatch::Colour colour = hatch::Colour::white;
  const std::size_t n = kPolygon.size();
  std::vector<double> offset(n);
  for (std::size_t i = 0; i < n; ++i) offset[i] = hatch::vertical_offset(kLightness[i], h, colour, settings);

  slice::Loop loop;
  for (const Vec2& p : kPolygon) {
    slice::OutlinePoint q;
    q.xy = p;
    loop.points.push_back(q);
    loop.segments.emplace_back();
  }
  const hatch::OffsetAt offset_at = [&offset](std::size_t segment, double) { return offset[segment]; };
  hatch::DisplaceStats stats;
  const hatch::DisplacedLoop displaced = hatch::displace_loop(loop, offset_at, settings, stats);
  if (displaced.points.size() < 3) return fail("the engine returned no displaced loop");

  polygon::Ring ring{displaced.points, displaced.segment};
  polygon::ResolveStats resolve_stats;
  const std::vector<polygon::Ring> resolved = polygon::resolve_positive_winding({ring}, &resolve_stats);

  // Corners by the rules of DESIGN.md, from the public eq. 3.
  struct Corner {
    Vec2 shift{};
    double back = 0, ahead = 0;  // along BA and BC
    bool shortcut = false, bevel = false;
  };
  std::vector<Vec2> dir(n), normal(n);
  std::vector<double> length(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 d = sub(kPolygon[(i + 1) % n], kPolygon[i]);
    length[i] = len(d);
    dir[i] = mul(d, 1 / length[i]);
    normal[i] = {dir[i][1], -dir[i][0]};
  }
  std::vector<Corner> corner(n);
  std::vector<double> drop_start(n, 0), drop_end(n, 0);
  std::size_t shortcuts = 0, bevels = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t p = (i + n - 1) % n;
    Corner& c = corner[i];
    c.shift = hatch::corner_offset(kPolygon[p], kPolygon[i], kPolygon[(i + 1) % n], offset[p], offset[i]);
    c.back = -dot(c.shift, dir[p]);
    c.ahead = dot(c.shift, dir[i]);
    if (c.back > 0 || c.ahead > 0) {
      c.shortcut = true;
      ++shortcuts;
      drop_end[p] = std::max(drop_end[p], c.back);
      drop_start[i] = std::max(drop_start[i], c.ahead);
    } else if (len(c.shift) > settings.bevel_ratio * std::abs(offset[p]) &&
               len(c.shift) > settings.bevel_ratio * std::abs(offset[i])) {
      c.bevel = true;
      ++bevels;
    }
  }
  // Samples: every sampling_mm along the outline, the leftover carried across vertices.
  struct Sample {
    Vec2 at{}, moved{};
    bool dropped = false;
  };
  std::vector<Sample> samples;
  double next = settings.sampling_mm;
  for (std::size_t i = 0; i < n; ++i) {
    for (; next < length[i]; next += settings.sampling_mm) {
      Sample s;
      s.at = add(kPolygon[i], mul(dir[i], next));
      s.moved = add(s.at, mul(normal[i], offset[i]));
      s.dropped = next < drop_start[i] || next > length[i] - drop_end[i];
      samples.push_back(s);
    }
    next -= length[i];
  }
  std::size_t dropped = 0;
  for (const Sample& s : samples) dropped += s.dropped ? 1 : 0;
  if (stats.shortcut_corners != shortcuts || stats.bevelled_corners != bevels || stats.dropped_samples != dropped ||
      stats.samples != samples.size() - dropped || stats.mean_offset_corners != 0) {
    std::ostringstream m;
    m << "the engine's counts (shortcuts " << stats.shortcut_corners << ", bevels " << stats.bevelled_corners
      << ", dropped " << stats.dropped_samples << ", samples " << stats.samples << ", mean-offset corners "
      << stats.mean_offset_corners << ") differ from the figure's (" << shortcuts << ", " << bevels << ", " << dropped
      << ", " << samples.size() - dropped << ", 0)";
    return fail(m.str());
  }

  // Frame: the polygon, its offsets and the bevelled tips.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  auto grow = [&](const Vec2& p) {
    x0 = std::min(x0, p[0]);
    x1 = std::max(x1, p[0]);
    y0 = std::min(y0, p[1]);
    y1 = std::max(y1, p[1]);
  };
  for (std::size_t i = 0; i < n; ++i) {
    grow(kPolygon[i]);
    grow(add(kPolygon[i], corner[i].shift));
  }
  for (const Vec2& p : displaced.points) grow(p);
  Svg svg;
  svg.f.x0 = x0;
  svg.f.y1 = y1;
  const double width = 2 * kMargin + (x1 - x0) * kScale;
  const double height = 2 * kMargin + (y1 - y0) * kScale + kLegend;

  // Resolved region (grey), input polygon (orange, its segments' lightness written beside them).
  for (const polygon::Ring& r : resolved) {
    const bool hole = polygon::signed_area(r) < 0;
    svg.body << "<polygon points=\"" << pts(svg.f, r.points) << "\" fill=\"" << (hole ? "#ffffff" : "#d4d4d4")
             << "\" stroke=\"none\"/>\n";
  }
  for (std::size_t i = 0; i < n; ++i) svg.line(kPolygon[i], kPolygon[(i + 1) % n], "#e8891c", 3);
  // Offsets of the samples (blue), the samples (yellow; red where a shortcut drops them).
  for (const Sample& s : samples) {
    if (!s.dropped) svg.line(s.at, s.moved, "#2060d0", 1.5);
  }
  // Corners: eq. 3's offset (green); what a shortcut passes and a bevel cuts off (red).
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t p = (i + n - 1) % n;
    const Corner& c = corner[i];
    const Vec2& b = kPolygon[i];
    const Vec2 moved = add(b, c.shift);
    if (c.bevel) {
      const double run = std::sqrt(settings.bevel_ratio * settings.bevel_ratio - 1);
      const Vec2 e1 = add(add(b, mul(normal[p], offset[p])), mul(dir[p], std::abs(offset[p]) * run));
      const Vec2 e2 = add(add(b, mul(normal[i], offset[i])), mul(dir[i], -std::abs(offset[i]) * run));
      svg.line(e1, moved, "#d02020", 2, "6,4");
      svg.line(e2, moved, "#d02020", 2, "6,4");
      svg.line(b, moved, "#d02020", 1.5, "3,3");
      svg.line(b, e1, "#109030", 2.5);
      svg.line(b, e2, "#109030", 2.5);
    } else {
      svg.line(b, moved, "#109030", 2.5);
    }
    if (c.shortcut) {
      if (c.back > 0) svg.line(b, add(b, mul(dir[p], -std::min(c.back, length[p]))), "#d02020", 5);
      if (c.ahead > 0) svg.line(b, add(b, mul(dir[i], std::min(c.ahead, length[i]))), "#d02020", 5);
    }
  }
  for (const Sample& s : samples) svg.circle(s.at, 3.2, s.dropped ? "#d02020" : "#f2d21b", "#5a4a00");
  // The displaced loop (black), and the corner points on it.
  svg.body << "<polygon points=\"" << pts(svg.f, displaced.points)
           << "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1.6\" stroke-linejoin=\"round\"/>\n";
  for (std::size_t i = 0; i < n; ++i) svg.circle(kPolygon[i], 4, "#e8891c", "#000000");
  // Labels: each segment's L inside the polygon, the corner types beside the corners.
  for (std::size_t i = 0; i < n; ++i) {
    if (length[i] < 2) continue;  // the slot's bottom: no room
    // Inside the polygon, except beside the spike's two sides (too close together): outside.
    const bool outside = i == 7 || i == 8;
    const Vec2 mid = add(mul(add(kPolygon[i], kPolygon[(i + 1) % n]), 0.5),
                         mul(normal[i], outside ? offset[i] + 0.5 : -0.9));
    double x = svg.f.px(mid[0]) - 30;
    if (outside && normal[i][0] < 0) x -= 36;
    const double y = svg.f.py(mid[1]);
    svg.body << "<rect x=\"" << num(x) << "\" y=\"" << num(y - 7) << "\" width=\"14\" height=\"14\" fill=\""
             << grey_hex(kLightness[i]) << "\" stroke=\"#603000\" stroke-width=\"0.8\"/>\n";
    svg.text_px(x + 18, y + 5, "L=" + num(kLightness[i]).substr(0, 4), 13, "start", "#603000");
  }
  bool shortcut_labelled = false, bevel_labelled = false;
  for (std::size_t i = 0; i < n; ++i) {
    const Corner& c = corner[i];
    const Vec2 at = add(kPolygon[i], c.shift);
    if (c.bevel && !bevel_labelled && len(c.shift) > 2) {  // the spike
      svg.text(add(at, {0.5, 0}), "bevelled corner (b = 1.1)", 16, "start", "#d02020");
      bevel_labelled = true;
    }
    if (c.shortcut && !shortcut_labelled && i == 9) {  // the spike's left reflex corner
      svg.text(add(kPolygon[i], {-0.4, 1.4}), "shortcut corner", 16, "end", "#d02020");
      shortcut_labelled = true;
    }
  }
  svg.text({12.4, 2.8}, "slot: the offsets cross;", 15, "middle", "#000000");
  svg.text({12.4, 2.1}, "the region of winding > 0 is kept", 15, "middle", "#000000");

  // Legend.
  const double ly = kMargin + (y1 - y0) * kScale + 50;
  struct Item {
    const char* colour;
    const char* text;
  };
  const Item items[] = {{"#e8891c", "input polygon (L per segment)"}, {"#f2d21b", "sample points"},
                        {"#2060d0", "offsets of samples"},           {"#109030", "corner offsets (eq. 3)"},
                        {"#d02020", "omitted (dropped samples, cut tip)"}, {"#000000", "displaced loop"},
                        {"#d4d4d4", "resolved region (positive winding)"}};
  for (std::size_t k = 0; k < sizeof items / sizeof items[0]; ++k) {
    const double x = kMargin + (k % 2) * (width / 2 - kMargin / 2), y = ly + (k / 2) * 24;
    svg.body << "<rect x=\"" << num(x) << "\" y=\"" << num(y - 12) << "\" width=\"26\" height=\"14\" fill=\""
             << items[k].colour << "\" stroke=\"#000000\" stroke-width=\"0.8\"/>\n";
    svg.text_px(x + 34, y, items[k].text, 15);
  }

  std::ostringstream doc;
  doc << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\"" << num(height)
      << "\" viewBox=\"0 0 " << num(width) << " " << num(height) << "\">\n"
      << "<title>Variable offset of a polygon: sample points, offsets, a shortcut and a bevelled corner</title>\n"
      << "<rect x=\"0\" y=\"0\" width=\"" << num(width) << "\" height=\"" << num(height) << "\" fill=\"#ffffff\"/>\n"
      << svg.body.str() << "</svg>\n";
  {
    const std::string tmp = out + ".tmp";
    std::ofstream file(tmp, std::ios::binary);
    file << doc.str();
    file.close();
    if (!file) return fail("cannot write " + out);
    if (std::rename(tmp.c_str(), out.c_str()) != 0) return fail("cannot write " + out);
  }
  double area = 0;
  for (const polygon::Ring& r : resolved) area += polygon::signed_area(r);
  std::cout << "{\"segments\": " << n << ", \"samples\": " << samples.size() << ", \"kept_samples\": " << stats.samples
            << ", \"dropped_samples\": " << stats.dropped_samples << ", \"shortcut_corners\": " << stats.shortcut_corners
            << ", \"bevelled_corners\": " << stats.bevelled_corners << ", \"displaced_points\": "
            << displaced.points.size() << ", \"crossings\": " << resolve_stats.crossings
            << ", \"resolved_rings\": " << resolved.size() << ", \"resolved_area_mm2\": " << num(area)
            << ", \"sampling_mm\": " << num(settings.sampling_mm) << ", \"static_offset_mm\": "
            << num(settings.static_offset_mm) << ", \"amplitude_mm\": " << num(0.5 * settings.sag_ratio * h)
            << ", \"bevel_ratio\": " << num(settings.bevel_ratio) << ", \"min_offset_mm\": " << num(stats.min_offset)
            << ", \"max_offset_mm\": " << num(stats.max_offset) << "}\n";
  return 0;
}
