// SPDX-License-Identifier: GPL-3.0-or-later
// Input: beads, a camera, colours. Output: their render (picture, albedo lightness, coverage,
// normals, depth).
//
// A bead is its eq. 5 cross-section swept along the segment: a stadium (flat top and bottom of
// the layer height, semicircular sides) or, narrower than the layer, a circle resting on the
// layer below. Where a bead continues the one before it (same point, tool, height and nearly
// the same width) the gap on the outside of the turn is filled by the cross-section turned about
// the vertical through the joint, so walls show no cracks; free ends get a half turn (a round
// cap). Tessellation follows the pixel size: chords stay within a quarter pixel of the true
// outline, so a 0.1 mm layer at 300 dpi takes two chords per semicircle. Vertex normals are
// those of the true surface, interpolated. Beads are drawn in pieces of at most 8 pixels, nearest
// first, and a piece whose box is already covered by nearer surface is skipped: of the million
// beads of a print most are infill, inner walls and the far side.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <vector>

#include "render/raster.h"
#include "render/render.h"

namespace hatch3d::render {
namespace {

using detail::Band;
using detail::SampleGrid;
using detail::ScreenPoint;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTolerancePx = 0.25;

struct Vertex {
  Vec3 p{};
  Vec3 n{};
  ScreenPoint s;
};

// A point of a cross-section: (sideways, up) from its centre, and its outward normal there.
struct ProfilePoint {
  double s, z, ns, nz;
};

// Chords per semicircle of radius r px for the tolerance; even, so that a vertex lies at the
// widest point: beads laid side by side at their width then touch along a line and leave no
// crack between their chords for the eye (or the occlusion test) to look through.
int arc_steps(double r_px) {
  if (r_px <= kTolerancePx) return 2;
  const double step = 2 * std::acos(1 - kTolerancePx / r_px);
  const int n = std::clamp(static_cast<int>(std::ceil(kPi / step)), 2, 12);
  return n + (n & 1);
}

// Steps of a turn by `angle` about the vertical for a cross-section reaching r px out.
int turn_steps(double angle, double r_px) {
  const double step = r_px <= kTolerancePx ? kPi / 2 : std::max(kPi / 32, 2 * std::acos(1 - kTolerancePx / r_px));
  return std::clamp(static_cast<int>(std::ceil(std::abs(angle) / step - 1e-9)), 1, 64);
}

struct Section {
  double centre_below_top = 0;  // the cross-section's centre lies this far below the nozzle path
  std::vector<ProfilePoint> full;  // closed polygon
  std::vector<ProfilePoint> half;  // the +s half, from the top centre to the bottom centre
  double reach = 0;                // half the width, mm
};

Section section(double width, double height, double px_per_mm) {
  Section sec;
  double c, r;
  if (width >= height) {
    r = height / 2, c = width / 2 - r;
    sec.centre_below_top = height / 2;
  } else {
    r = width / 2, c = 0;
    sec.centre_below_top = height - r;  // resting on the layer below
  }
  sec.reach = c + r;
  const int n = arc_steps(r * px_per_mm);
  sec.full.reserve(2 * n + 2);
  for (int k = 0; k <= n; ++k) {
    const double t = kPi / 2 - kPi * k / n;
    sec.full.push_back({c + r * std::cos(t), r * std::sin(t), std::cos(t), std::sin(t)});
  }
  for (int k = 0; k <= n; ++k) {
    const double t = -kPi / 2 - kPi * k / n;
    sec.full.push_back({-c + r * std::cos(t), r * std::sin(t), std::cos(t), std::sin(t)});
  }
  sec.half.reserve(n + 3);
  sec.half.push_back({0, r, 0, 1});
  for (int k = 0; k <= n; ++k) sec.half.push_back(sec.full[static_cast<std::size_t>(k)]);
  sec.half.push_back({0, -r, 0, -1});
  return sec;
}

// Point `i` of `n` + 1 along a bead.
Vec3 along(const Bead& b, std::uint32_t i, std::uint32_t n) {
  if (i == 0) return b.from;
  if (i == n) return b.to;
  const double t = static_cast<double>(i) / n;
  return {b.from[0] + t * (b.to[0] - b.from[0]), b.from[1] + t * (b.to[1] - b.from[1]), b.from[2] + t * (b.to[2] - b.from[2])};
}

constexpr double kPiecePx = 8;  // longest piece of a bead drawn at once, pixels

struct Piece {
  float nearest;  // conservative: no point of the piece is nearer
  std::uint32_t bead, index, count;
};

// A piece's box in pixels (conservative) and its nearest depth.
struct Extent {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  float nearest = 0;
};

Extent extent_of(const Bead& b, std::uint32_t i, std::uint32_t n, const SampleGrid& grid, double ppm) {
  const ScreenPoint p = grid.project(along(b, i, n)), q = grid.project(along(b, i + 1, n));
  const double reach = b.width / 2 + b.height;  // every point of the bead lies this close to its path
  const double r = reach * ppm + 1;
  Extent e;
  e.x0 = std::min(p.x, q.x) - r, e.x1 = std::max(p.x, q.x) + r;
  e.y0 = std::min(p.y, q.y) - r, e.y1 = std::max(p.y, q.y) + r;
  e.nearest = static_cast<float>(std::max(p.depth, q.depth) + reach);
  return e;
}

enum Code : std::uint8_t { kNone = 0, kBlack = 1, kWhite = 2, kOther = 3 };

struct Drawer {
  const std::vector<Bead>& beads;
  const BeadStyle& style;
  const SampleGrid& grid;
  Vec3 eye;
  double ppm;
  double join_width;  // widths closer than this join
  Band band;
  std::vector<std::array<float, 3>> normal;  // per sample
  std::vector<std::uint8_t> code;            // per sample
  std::vector<Vertex> va, vb;                // scratch

  bool shown(std::size_t k) const {
    const Bead& b = beads[k];
    if (!style.show_support && b.role != BeadRole::part) return false;
    if (!(b.width > 0) || !(b.height > 0) || !std::isfinite(b.width) || !std::isfinite(b.height)) return false;
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(b.from[a]) || !std::isfinite(b.to[a])) return false;
    return b.from[0] != b.to[0] || b.from[1] != b.to[1];
  }

  // Whether bead k continues bead k - 1 without a gap to fill other than the turn.
  bool joins(std::size_t k) const {
    if (k == 0 || k >= beads.size() || !shown(k - 1) || !shown(k)) return false;
    const Bead& a = beads[k - 1];
    const Bead& b = beads[k];
    return a.to == b.from && a.tool == b.tool && a.role == b.role && a.height == b.height &&
           std::abs(a.width - b.width) <= join_width;
  }

  Code code_of(int tool) const {
    if (tool == style.black_tool) return kBlack;
    if (tool == style.white_tool) return kWhite;
    return kOther;
  }

  Vertex vertex(const Vec3& p, const Vec3& n) const { return {p, n, grid.project(p)}; }

  void triangle(const Vertex& a, const Vertex& b, const Vertex& c, Code what) {
    // Front-facing by the geometry (orthographic: the sign of the projected area); which side is
    // outside by the surface normals, which the tessellation keeps within a few tens of degrees.
    const Vec3 g = detail::cross(detail::sub(b.p, a.p), detail::sub(c.p, a.p));
    const Vec3 ns{a.n[0] + b.n[0] + c.n[0], a.n[1] + b.n[1] + c.n[1], a.n[2] + b.n[2] + c.n[2]};
    const double outward = detail::dot(g, ns);
    if (outward == 0 || detail::dot(g, eye) * outward <= 0) return;
    detail::raster_triangle(a.s, b.s, c.s, grid, band, [&](std::size_t at, double b0, double b1, double b2) {
      normal[at] = {static_cast<float>(b0 * a.n[0] + b1 * b.n[0] + b2 * c.n[0]),
                    static_cast<float>(b0 * a.n[1] + b1 * b.n[1] + b2 * c.n[1]),
                    static_cast<float>(b0 * a.n[2] + b1 * b.n[2] + b2 * c.n[2])};
      code[at] = what;
    });
  }

  void quad(const Vertex& a0, const Vertex& a1, const Vertex& b1, const Vertex& b0, Code what) {
    triangle(a0, a1, b1, what);
    triangle(a0, b1, b0, what);
  }

  // The half cross-section turned about the vertical through `p` from direction angle `from` by
  // `sweep` radians.
  void revolve(const Vec3& p, const Section& sec, double from, double sweep, Code what) {
    const int steps = turn_steps(sweep, sec.reach * ppm);
    const std::size_t m = sec.half.size();
    va.clear();
    for (int j = 0; j <= steps; ++j) {
      const double angle = from + sweep * j / steps;
      const double ca = std::cos(angle), sa = std::sin(angle);
      for (const ProfilePoint& q : sec.half) {
        va.push_back(vertex({p[0] + q.s * ca, p[1] + q.s * sa, p[2] - sec.centre_below_top + q.z},
                            {q.ns * ca, q.ns * sa, q.nz}));
      }
    }
    for (int j = 0; j < steps; ++j) {
      const Vertex* r0 = &va[static_cast<std::size_t>(j) * m];
      const Vertex* r1 = r0 + m;
      for (std::size_t i = 0; i + 1 < m; ++i) quad(r0[i], r1[i], r1[i + 1], r0[i + 1], what);
    }
  }

  // Piece `piece` of `pieces` of bead k (long beads are drawn in pieces of a few pixels, so that
  // every triangle's box stays small and each piece can be found hidden on its own).
  void draw(std::size_t k, std::uint32_t piece, std::uint32_t pieces) {
    const Bead& bead = beads[k];
    const Code what = code_of(bead.tool);
    const Section sec = section(bead.width, bead.height, ppm);
    const double dx = bead.to[0] - bead.from[0], dy = bead.to[1] - bead.from[1];
    const double length = std::hypot(dx, dy);
    const double tx = dx / length, ty = dy / length;
    const Vec3 side{-ty, tx, 0};
    const Vec3 a = along(bead, piece, pieces), b = along(bead, piece + 1, pieces);
    // The sweep.
    va.clear(), vb.clear();
    for (const ProfilePoint& q : sec.full) {
      const Vec3 n{q.ns * side[0], q.ns * side[1], q.nz};
      const Vec3 off{q.s * side[0], q.s * side[1], q.z - sec.centre_below_top};
      va.push_back(vertex({a[0] + off[0], a[1] + off[1], a[2] + off[2]}, n));
      vb.push_back(vertex({b[0] + off[0], b[1] + off[1], b[2] + off[2]}, n));
    }
    const std::size_t m = sec.full.size();
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t i1 = (i + 1) % m;
      quad(va[i], vb[i], vb[i1], va[i1], what);
    }
    const double side_angle = std::atan2(side[1], side[0]);
    // The start: a joint with the bead before, or a round cap through -t.
    if (piece == 0) {
      if (joins(k)) {
        const Bead& prev = beads[k - 1];
        const double px = prev.to[0] - prev.from[0], py = prev.to[1] - prev.from[1];
        const double turn = std::atan2(px * ty - py * tx, px * tx + py * ty);
        if (turn != 0) {
          // The gap is on the outside of the turn: the right (-side) of the previous direction
          // for a left turn, its left for a right turn; swept from there by the turn.
          const double prev_side = std::atan2(px, -py);  // angle of (-py, px)
          revolve(bead.from, sec, turn > 0 ? prev_side + kPi : prev_side, turn, what);
        }
      } else {
        revolve(bead.from, sec, side_angle, kPi, what);
      }
    }
    if (piece + 1 == pieces && !joins(k + 1)) revolve(bead.to, sec, side_angle, -kPi, what);
  }
};

}  // namespace

Render render_beads(const std::vector<Bead>& beads, const Camera& camera, const BeadStyle& style, const Shading& shading) {
  const SampleGrid grid(camera, shading.supersampling);
  Render out = detail::blank_render(camera);
  const double ppm = camera.px_per_mm;
  const int band_count = (camera.height + detail::kBandRows - 1) / detail::kBandRows;
  std::vector<std::vector<std::uint32_t>> bands(static_cast<std::size_t>(band_count));
  // Nearest first: a piece whose whole box is already covered by nearer surface is skipped (the
  // infill, the inner walls and the far side of a print: most of it).
  std::vector<Piece> pieces;
  {
    Drawer probe{beads, style, grid, camera.toward_eye, ppm, 0.25 / ppm, {}, {}, {}, {}, {}};
    for (std::size_t k = 0; k < beads.size(); ++k) {
      if (!probe.shown(k)) continue;
      const Bead& b = beads[k];
      const double length = std::sqrt(detail::dot(detail::sub(b.to, b.from), detail::sub(b.to, b.from))) * ppm;
      const auto n = static_cast<std::uint32_t>(std::clamp(std::ceil(length / kPiecePx), 1.0, 1e6));
      for (std::uint32_t i = 0; i < n; ++i) {
        const Extent e = extent_of(b, i, n, grid, ppm);
        if (e.x1 < 0 || e.x0 > camera.width || e.y1 < 0 || e.y0 > camera.height) continue;
        pieces.push_back({e.nearest, static_cast<std::uint32_t>(k), i, n});
      }
    }
    std::stable_sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) { return a.nearest > b.nearest; });
    for (std::size_t p = 0; p < pieces.size(); ++p) {
      const Piece& pc = pieces[p];
      const Extent e = extent_of(beads[pc.bead], pc.index, pc.count, grid, ppm);
      detail::bin(bands, static_cast<std::uint32_t>(p), e.y0, e.y1, camera.height);
    }
  }

  // Colours in linear light, for the shading and the averaging over samples.
  const auto linear = [](const Rgb& c) {
    return std::array<double, 3>{detail::srgb_to_linear(c.r), detail::srgb_to_linear(c.g), detail::srgb_to_linear(c.b)};
  };
  const std::array<std::array<double, 3>, 4> colour = {linear(shading.background), linear(style.black), linear(style.white),
                                                       linear(style.other)};
  const float albedo[4] = {0.0f, 0.0f, 1.0f, 0.5f};
  const Vec3 light = detail::light_direction(camera);
  const double ambient = std::clamp(shading.ambient, 0.0, 1.0);

  std::atomic<int> done{0};
  std::mutex progress_mutex;
  int reported = 0;
  tbb::parallel_for(0, band_count, [&](int b) {
    Drawer d{beads, style, grid, camera.toward_eye, ppm, 0.25 / ppm, {}, {}, {}, {}, {}};
    const int row0 = b * detail::kBandRows, row1 = std::min(camera.height, row0 + detail::kBandRows);
    detail::reset(d.band, grid, row0, row1);
    d.normal.assign(d.band.depth.size(), {0.0f, 0.0f, 0.0f});
    d.code.assign(d.band.depth.size(), kNone);
    for (const std::uint32_t p : bands[static_cast<std::size_t>(b)]) {
      const Piece& pc = pieces[p];
      const Extent e = extent_of(beads[pc.bead], pc.index, pc.count, grid, ppm);
      if (!detail::hidden(d.band, e.x0, e.x1, e.y0, e.y1, e.nearest)) d.draw(pc.bead, pc.index, pc.count);
    }
    // Resolve the samples into pixels.
    const int spp = d.band.spp;
    for (int j = row0; j < row1; ++j) {
      for (int i = 0; i < camera.width; ++i) {
        const std::size_t base = d.band.index(i, j, 0);
        int covered = 0;
        double light_sum = 0, rgb[3] = {0, 0, 0}, nsum[3] = {0, 0, 0};
        float nearest = -std::numeric_limits<float>::infinity();
        for (int k = 0; k < spp; ++k) {
          const std::size_t at = base + static_cast<std::size_t>(k);
          const std::uint8_t c = d.code[at];
          double shade = 1;
          if (c != kNone) {
            const auto& n = d.normal[at];
            const double len = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
            const double u[3] = {len > 0 ? n[0] / len : 0, len > 0 ? n[1] / len : 0, len > 0 ? n[2] / len : 0};
            for (int a = 0; a < 3; ++a) nsum[a] += u[a];
            shade = ambient + (1 - ambient) * std::max(0.0, u[0] * light[0] + u[1] * light[1] + u[2] * light[2]);
            ++covered;
            light_sum += albedo[c];
            nearest = std::max(nearest, d.band.depth[at]);
          }
          for (int a = 0; a < 3; ++a) rgb[a] += colour[c][static_cast<std::size_t>(a)] * shade;
        }
        const std::size_t p = static_cast<std::size_t>(j) * static_cast<std::size_t>(camera.width) + static_cast<std::size_t>(i);
        out.coverage[p] = static_cast<float>(covered) / static_cast<float>(spp);
        if (covered > 0) {
          out.lightness[p] = static_cast<float>(light_sum / covered);
          const double len = std::sqrt(nsum[0] * nsum[0] + nsum[1] * nsum[1] + nsum[2] * nsum[2]);
          if (len > 0) out.normal[p] = {float(nsum[0] / len), float(nsum[1] / len), float(nsum[2] / len)};
          out.depth[p] = nearest;
        }
        for (int a = 0; a < 3; ++a) out.rgb[3 * p + static_cast<std::size_t>(a)] = detail::to_byte(detail::linear_to_srgb(rgb[a] / spp));
      }
    }
    const int finished = ++done;
    if (shading.progress) {
      // Bands finish in any order: tell only news, so that the bar never goes back.
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (finished > reported) {
        reported = finished;
        shading.progress("rendering", static_cast<double>(finished) / band_count);
      }
    }
  });
  return out;
}

}  // namespace hatch3d::render
