// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "preview/outlines.h"
#include "internal/page.h"

namespace hatch3d::preview {
namespace {

// Grey levels a polyline can take: merging equal neighbours keeps files small (a photo texture
// varies a little everywhere), and 32 steps (3 % lightness) are enough to check tones by eye.
// Level 0 is black, 31 white.
constexpr int kLevels = 32;
constexpr int kGap = -1;

int level_of(double tone) {
  if (!(tone >= 0.0)) tone = 0.0;  // NaN as well: a wrong tone shows as black, not as a crash
  if (tone > 1.0) tone = 1.0;
  return static_cast<int>(std::lround(tone * (kLevels - 1)));
}

using page::put_mm;
using page::put_width;
using page::put_xy;

// A stretch of outline drawn in one grey: a whole segment, or a piece of a long one.
struct Piece {
  slice::Vec2 start;
  int key = 0;          // grey level, or kGap
  bool vertex = false;  // starts at a point of the loop (pieces inside a segment are collinear)
};

// Long segments (a cube's face crossed by two segments) cross texture detail: they are sampled
// in pieces about `step` long, each at its middle. Pieces that end up in the same grey merge
// again, so a flat-coloured long segment still costs two points.
std::vector<Piece> pieces_of(const slice::Loop& loop, std::size_t n, const SegmentTone& tone, double step) {
  std::vector<Piece> pieces;
  pieces.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = loop.segments[i];
    const auto& a = loop.points[i].xy;
    const auto& b = loop.points[(i + 1) % n].xy;
    if (s.triangle == slice::kNone) {
      pieces.push_back({a, kGap, true});
      continue;
    }
    const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
    const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(length / step)), 1, 256);
    for (std::size_t j = 0; j < k; ++j) {
      const double t0 = double(j) / double(k);
      const slice::Vec2 p{a[0] + t0 * (b[0] - a[0]), a[1] + t0 * (b[1] - a[1])};
      pieces.push_back({j == 0 ? a : p, level_of(tone(s, (double(j) + 0.5) / double(k))), j == 0});
    }
  }
  return pieces;
}

// Pieces first .. first + count - 1 (modulo their number) as one polyline: its start, the loop's
// points inside it, and the start of the piece after it.
void put_run(std::string& out, const std::vector<Piece>& pieces, std::size_t first, std::size_t count, double dash) {
  const std::size_t n = pieces.size();
  const int key = pieces[first].key;
  if (key == kGap) {
    out += "<polyline stroke=\"rgb(255,0,0)\" stroke-dasharray=\"";
    put_width(out, dash);
    out += ' ';
    put_width(out, 0.6 * dash);
    out += '"';
  } else {
    const int v = static_cast<int>(std::lround(key * 255.0 / (kLevels - 1)));
    out += "<polyline stroke=\"rgb(" + std::to_string(v) + "," + std::to_string(v) + "," + std::to_string(v) + ")\"";
  }
  out += " points=\"";
  put_xy(out, pieces[first].start, true);
  for (std::size_t k = 1; k < count; ++k) {
    const Piece& p = pieces[(first + k) % n];
    if (p.vertex) put_xy(out, p.start, false);
  }
  put_xy(out, pieces[(first + count) % n].start, false);
  out += "\"/>\n";
}

// One polyline per run of pieces with the same grey; a run may cross the loop's point 0, so
// drawing starts at a change of grey.
void put_loop(std::string& out, const slice::Loop& loop, const SegmentTone& tone, double step, double dash) {
  const std::size_t n = std::min(loop.points.size(), loop.segments.size());
  if (n < 2) return;
  const std::vector<Piece> pieces = pieces_of(loop, n, tone, step);
  const std::size_t m = pieces.size();
  std::size_t start = m;
  for (std::size_t i = 0; i < m && start == m; ++i) {
    if (pieces[i].key != pieces[(i + m - 1) % m].key) start = i;
  }
  if (start == m) {
    put_run(out, pieces, 0, m, dash);  // one grey all round, back to point 0
    return;
  }
  for (std::size_t done = 0; done < m;) {
    const std::size_t first = (start + done) % m;
    std::size_t count = 1;
    while (done + count < m && pieces[(first + count) % m].key == pieces[first].key) ++count;
    put_run(out, pieces, first, count, dash);
    done += count;
  }
}

}  // namespace

std::string layer_svg(const slice::Layer& layer, const Frame& frame, const SegmentTone& tone) {
  const double w = frame.x_max - frame.x_min, h = frame.y_max - frame.y_min;
  const double size = std::max(w, h);
  char label[160];
  std::snprintf(label, sizeof label, "layer %zu, z = %.3f mm (%.3f to %.3f)", layer.index, layer.z, layer.z_bottom,
                layer.z_top);
  std::string out = page::svg_begin(frame, label);
  // Which loops are holes: the slicer's nesting says; a loop in no polygon goes by its sign.
  std::vector<int> role(layer.loops.size(), 0);  // 0 unknown, 1 outer, 2 hole
  for (const auto& poly : layer.polygons) {
    if (poly.outer < role.size()) role[poly.outer] = 1;
    for (std::size_t hole : poly.holes) {
      if (hole < role.size()) role[hole] = 2;
    }
  }
  // Pieces of 8 px at 800 px: texture detail shows, file size stays moderate.
  const double outer_width = size / 160, hole_width = size / 450, dash = size / 80, step = size / 100;
  out += "<g fill=\"none\" stroke-linejoin=\"round\" stroke-linecap=\"round\">\n";
  for (std::size_t i = 0; i < layer.loops.size(); ++i) {
    const auto& loop = layer.loops[i];
    const bool hole = role[i] == 2 || (role[i] == 0 && loop.area < 0);
    out += hole ? "<g class=\"hole\" stroke-width=\"" : "<g class=\"outer\" stroke-width=\"";
    put_width(out, hole ? hole_width : outer_width);
    out += "\">\n";
    put_loop(out, loop, tone, step, dash);
    out += "</g>\n";
  }
  out += "</g>\n</svg>\n";
  return out;
}

}  // namespace hatch3d::preview
