// SPDX-License-Identifier: GPL-3.0-or-later
// Input: beads, a camera, the filaments' colours. Output: their render (picture, albedo luminance
// and white share, coverage, normals, depth).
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
//
// Sag (style.sag): a bead that overhangs the layer below hangs down over it. Each side of a bead
// is sampled at the ends of every piece drawn, and every 0.1 mm along a piece whose ends differ
// (and at every step of a cap or joint whose ends differ; a bead's ends once, shared by the
// pieces, caps and joints that meet there): the overhang o is
// the distance in xy from the side's edge point (half a width out from the path) to the union of
// the footprints (capsules of half their width) of the beads one layer height below, found in a
// per-layer grid; that side of the cross-section then hangs s = min(o / A, h) lower (DESIGN.md
// eq. 1's linear model, A = style.sag_ratio): its lower quarter moves down by s and a vertical
// strip of height s joins it to the upper quarter at the widest point, a curtain in front of the
// top of the layer below. Beads with no layer one height below (the first layer, a bead that is
// not level) do not sag; a bead over nothing within A h sags a full h.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <vector>

#include "internal/raster.h"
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

// A point of a cross-section: (sideways, up) from its centre, and its outward normal there;
// `hangs` +1 (-1) when it moves down with the sag of the +s (-s) side.
struct ProfilePoint {
  double s, z, ns, nz;
  int hangs = 0;
};

// ---------------------------------------------------------------------------------------------
// Sag

constexpr double kSagStepMm = 0.1;     // sag samples along a bead at most this far apart
constexpr double kSagDeadZoneMm = 0.002;  // overhangs below this (G-code rounds to 1 um) are none
constexpr double kLevelTolMm = 1e-6;   // z values this close are one layer

bool valid_bead(const Bead& b) {
  if (!(b.width > 0) || !(b.height > 0) || !std::isfinite(b.width) || !std::isfinite(b.height)) return false;
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(b.from[a]) || !std::isfinite(b.to[a])) return false;
  return true;
}

// Squared distance in xy from (x, y) to the segment of bead b.
double distance2_to(const Bead& b, double x, double y) {
  const double ux = b.to[0] - b.from[0], uy = b.to[1] - b.from[1];
  const double px = x - b.from[0], py = y - b.from[1];
  const double uu = ux * ux + uy * uy;
  double t = uu > 0 ? (px * ux + py * uy) / uu : 0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = px - t * ux, dy = py - t * uy;
  return dx * dx + dy * dy;
}

// The beads of every layer in a uniform grid of the xy plane, and for every bead the layer one
// height below it.
class SagModel {
 public:
  SagModel(const std::vector<Bead>& beads, double ratio) : beads_(beads), ratio_(ratio) {
    // Layers: the distinct z of the level beads.
    std::vector<double> zs;
    for (const Bead& b : beads)
      if (valid_bead(b) && b.from[2] == b.to[2]) zs.push_back(b.from[2]);
    std::sort(zs.begin(), zs.end());
    for (const double z : zs)
      if (z_.empty() || z - z_.back() > kLevelTolMm) z_.push_back(z);
    const std::size_t n = beads.size();
    std::vector<std::int32_t>& layer = layer_;
    layer.assign(n, -1);
    below_.assign(n, -1);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t k) {
      const Bead& b = beads[k];
      if (!valid_bead(b) || b.from[2] != b.to[2]) return;
      layer[k] = layer_of(b.from[2]);
      // The layer one height below, within a quarter of it.
      const double want = b.from[2] - b.height, tol = 0.25 * b.height;
      auto it = std::lower_bound(z_.begin(), z_.end(), want - tol);
      double best = tol;
      for (; it != z_.end() && *it <= want + tol; ++it) {
        if (std::abs(*it - want) <= best) best = std::abs(*it - want), below_[k] = static_cast<std::int32_t>(it - z_.begin());
      }
    });
    // Members of each layer, in bead order.
    std::vector<std::uint32_t> start(z_.size() + 1, 0), members;
    for (std::size_t k = 0; k < n; ++k)
      if (layer[k] >= 0) ++start[static_cast<std::size_t>(layer[k]) + 1];
    for (std::size_t l = 0; l < z_.size(); ++l) start[l + 1] += start[l];
    members.resize(start.back());
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t k = 0; k < n; ++k)
        if (layer[k] >= 0) members[fill[static_cast<std::size_t>(layer[k])]++] = static_cast<std::uint32_t>(k);
    }
    grids_.resize(z_.size());
    tbb::parallel_for(std::size_t{0}, z_.size(), [&](std::size_t l) {
      build(grids_[l], &members[start[l]], start[l + 1] - start[l]);
    });
  }

  // The last beads that supported a point (tried first: that saves the search where the answer
  // is 0 and does not change the answer).
  struct Hints {
    std::array<std::uint32_t, 4> bead{~0u, ~0u, ~0u, ~0u};
    unsigned next = 0;
  };

  // How far bead k hangs down at the edge point (x, y) of one of its sides.
  double sag(std::size_t k, double x, double y, Hints& hints) const {
    const std::int32_t l = below_[k];
    if (l < 0) return 0;
    const Grid& g = grids_[static_cast<std::size_t>(l)];
    const double h = beads_[k].height;
    const double full = ratio_ * h;  // the overhang that sags a whole layer
    if (g.nx == 0) return h;
    const double reach = full + g.half_width + g.cell / 4 + 1e-9;
    const int i0 = std::max(0, static_cast<int>(std::floor((x - reach - g.x0) / g.cell)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((x + reach - g.x0) / g.cell)));
    const int j0 = std::max(0, static_cast<int>(std::floor((y - reach - g.y0) / g.cell)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((y + reach - g.y0) / g.cell)));
    const auto supports = [&](const Bead& b) {
      const double r = b.width / 2 + kSagDeadZoneMm;
      return distance2_to(b, x, y) <= r * r;
    };
    for (const std::uint32_t hint : hints.bead)
      if (hint < beads_.size() && layer_[hint] == l && supports(beads_[hint])) return 0;
    double best = std::numeric_limits<double>::infinity();
    // The point's own cell first (its support is most likely there), then the others nearer than
    // the best found so far allows.
    const int ci = std::clamp(static_cast<int>(std::floor((x - g.x0) / g.cell)), i0, i1);
    const int cj = std::clamp(static_cast<int>(std::floor((y - g.y0) / g.cell)), j0, j1);
    if (i0 > i1 || j0 > j1) return h;
    for (int pass = 0; pass < 2; ++pass) {
    for (int j = pass ? j0 : cj; j <= (pass ? j1 : cj); ++j) {
      for (int i = pass ? i0 : ci; i <= (pass ? i1 : ci); ++i) {
        if (pass && i == ci && j == cj) continue;
        if (pass && best < std::numeric_limits<double>::infinity()) {
          // The cell's box is farther than any bead in it could beat the best.
          const double bx = std::max({0.0, g.x0 + i * g.cell - x, x - (g.x0 + (i + 1) * g.cell)});
          const double by = std::max({0.0, g.y0 + j * g.cell - y, y - (g.y0 + (j + 1) * g.cell)});
          const double lim = best + g.half_width + g.cell / 4;
          if (bx * bx + by * by >= lim * lim) continue;
        }
        const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(i);
        for (std::uint32_t e = g.start[c]; e < g.start[c + 1]; ++e) {
          const Bead& b = beads_[g.items[e]];
          const double r = b.width / 2;
          const double d2 = distance2_to(b, x, y);
          if (d2 <= (r + kSagDeadZoneMm) * (r + kSagDeadZoneMm)) {
            hints.bead[hints.next++ % hints.bead.size()] = g.items[e];
            return 0;
          }
          if (!(best < std::numeric_limits<double>::infinity()) || d2 < (best + r) * (best + r)) {
            best = std::min(best, std::sqrt(d2) - r);
          }
        }
      }
    }
    }
    return std::min(best / ratio_, h);
  }

 private:
  struct Grid {
    double x0 = 0, y0 = 0, cell = 1;
    int nx = 0, ny = 0;
    double half_width = 0;
    std::vector<std::uint32_t> start, items;  // per cell (row-major): its beads
  };

  std::int32_t layer_of(double z) const {
    const auto it = std::upper_bound(z_.begin(), z_.end(), z);
    return static_cast<std::int32_t>(it - z_.begin()) - 1;
  }

  // The cells bead b passes through: points every half a cell along it (so every point of the
  // segment lies within a quarter cell of a listed cell), each cell once in a row.
  template <class F>
  static void walk(const Grid& g, const Bead& b, F&& f) {
    const double dx = b.to[0] - b.from[0], dy = b.to[1] - b.from[1];
    const int steps = static_cast<int>(std::min(1e6, std::ceil(std::hypot(dx, dy) / (g.cell / 2))));
    std::size_t last = std::numeric_limits<std::size_t>::max();
    for (int s = 0; s <= steps; ++s) {
      const double t = steps > 0 ? static_cast<double>(s) / steps : 0;
      const int i = std::clamp(static_cast<int>(std::floor((b.from[0] + t * dx - g.x0) / g.cell)), 0, g.nx - 1);
      const int j = std::clamp(static_cast<int>(std::floor((b.from[1] + t * dy - g.y0) / g.cell)), 0, g.ny - 1);
      const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(i);
      if (c != last) f(c), last = c;
    }
  }

  void build(Grid& g, const std::uint32_t* members, std::size_t count) const {
    if (count == 0) return;
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    for (std::size_t m = 0; m < count; ++m) {
      const Bead& b = beads_[members[m]];
      x0 = std::min({x0, b.from[0], b.to[0]}), x1 = std::max({x1, b.from[0], b.to[0]});
      y0 = std::min({y0, b.from[1], b.to[1]}), y1 = std::max({y1, b.from[1], b.to[1]});
      g.half_width = std::max(g.half_width, b.width / 2);
    }
    // Cells of 0.5 mm, coarser when that would make many more cells than beads.
    g.cell = 0.25;
    const double cells_wanted = 16.0 * static_cast<double>(count) + 4096;
    const double cells = ((x1 - x0) / g.cell + 1) * ((y1 - y0) / g.cell + 1);
    if (cells > cells_wanted) g.cell *= std::sqrt(cells / cells_wanted);
    g.x0 = x0, g.y0 = y0;
    g.nx = static_cast<int>(std::floor((x1 - x0) / g.cell)) + 1;
    g.ny = static_cast<int>(std::floor((y1 - y0) / g.cell)) + 1;
    const std::size_t nc = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
    g.start.assign(nc + 1, 0);
    for (std::size_t m = 0; m < count; ++m) walk(g, beads_[members[m]], [&](std::size_t c) { ++g.start[c + 1]; });
    for (std::size_t c = 0; c < nc; ++c) g.start[c + 1] += g.start[c];
    g.items.resize(g.start[nc]);
    std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
    for (std::size_t m = 0; m < count; ++m) {
      walk(g, beads_[members[m]], [&](std::size_t c) { g.items[fill[c]++] = members[m]; });
    }
  }

  const std::vector<Bead>& beads_;
  double ratio_;
  std::vector<double> z_;              // layers' z, increasing
  std::vector<std::int32_t> below_;    // per bead: the layer under it, -1 none
  std::vector<std::int32_t> layer_;    // per bead: its own layer, -1 none
  std::vector<Grid> grids_;            // per layer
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

// With `sag`, the widest point of each side is doubled: the upper copy stays, the lower one and
// the lower quarter below it hang with that side's sag (a vertical strip between the copies).
Section section(double width, double height, double px_per_mm, bool sag) {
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
  sec.full.reserve(2 * n + 4);
  for (int k = 0; k <= n; ++k) {
    const double t = kPi / 2 - kPi * k / n;
    const ProfilePoint q{c + r * std::cos(t), r * std::sin(t), std::cos(t), std::sin(t), sag && 2 * k > n ? 1 : 0};
    sec.full.push_back(q);
    if (sag && 2 * k == n) sec.full.push_back({q.s, q.z, q.ns, q.nz, 1});
  }
  const std::size_t plus = sec.full.size();
  for (int k = 0; k <= n; ++k) {
    const double t = -kPi / 2 - kPi * k / n;
    const ProfilePoint q{-c + r * std::cos(t), r * std::sin(t), std::cos(t), std::sin(t), sag && 2 * k < n ? -1 : 0};
    if (sag && 2 * k == n) sec.full.push_back({q.s, q.z, q.ns, q.nz, -1});
    sec.full.push_back(q);
  }
  sec.half.reserve(plus + 2);
  sec.half.push_back({0, r, 0, 1});
  for (std::size_t k = 0; k < plus; ++k) sec.half.push_back(sec.full[k]);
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

// Point `i` of `n` + 1 from a to b (a and b themselves at the ends).
Vec3 between(const Vec3& a, const Vec3& b, std::uint32_t i, std::uint32_t n) {
  if (i == 0) return a;
  if (i == n) return b;
  const double t = static_cast<double>(i) / n;
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}

// A bead's cross-sections: the rigid one, and the hanging one, made only when first asked for.
struct BeadSections {
  BeadSections(const Bead& b, double px_per_mm)
      : bead(b), ppm(px_per_mm), rigid(section(b.width, b.height, px_per_mm, false)) {}

  // Where nothing hangs, the rigid cross-section (the same triangles less the empty strips).
  const Section& profile(bool hangs) {
    if (!hangs) return rigid;
    if (!hanging) hanging = section(bead.width, bead.height, ppm, true);
    return *hanging;
  }

  const Bead& bead;
  double ppm;
  Section rigid;
  std::optional<Section> hanging;
};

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

Extent extent_of(const Bead& b, std::uint32_t i, std::uint32_t n, const SampleGrid& grid, double ppm, bool sag) {
  const ScreenPoint p = grid.project(along(b, i, n)), q = grid.project(along(b, i + 1, n));
  // Every point of the bead lies this close to its path (hanging, at most a layer lower).
  const double reach = b.width / 2 + (sag ? 2 : 1) * b.height;
  const double r = reach * ppm + 1;
  Extent e;
  e.x0 = std::min(p.x, q.x) - r, e.x1 = std::max(p.x, q.x) + r;
  e.y0 = std::min(p.y, q.y) - r, e.y1 = std::max(p.y, q.y) + r;
  e.nearest = static_cast<float>(std::max(p.depth, q.depth) + reach);
  return e;
}

enum Code : std::uint8_t { kNone = 0, kDark = 1, kLight = 2, kOther = 3 };

struct Drawer {
  const std::vector<Bead>& beads;
  const BeadStyle& style;
  const SampleGrid& grid;
  Vec3 eye;
  double ppm;
  double join_width;  // widths closer than this join
  const SagModel* sag;  // null: rigid beads
  std::vector<std::atomic<float>>* ends;  // with sag: per bead, its hang at (from, to) x (+side, -side); NaN unknown
  Band band;
  std::vector<std::array<float, 3>> normal;  // per sample
  std::vector<std::uint8_t> code;            // per sample
  std::vector<Vertex> va, vb;                // scratch
  std::vector<double> hang_plus, hang_minus;  // scratch: sag along a piece
  SagModel::Hints hints;  // the sag model's

  bool shown(std::size_t k) const {
    const Bead& b = beads[k];
    if (!style.show_support && b.role != BeadRole::part) return false;
    if (!valid_bead(b)) return false;
    return b.from[0] != b.to[0] || b.from[1] != b.to[1];
  }

  // How far bead k hangs at the edge point `reach` out from p in direction (cx, cy).
  double hang(std::size_t k, const Vec3& p, double cx, double cy, double reach) {
    return sag ? sag->sag(k, p[0] + reach * cx, p[1] + reach * cy, hints) : 0;
  }

  // Bead k's hang at an end (0 from, 1 to) on its +side (sign 1) or -side: memoised, as the
  // pieces, caps and joints that meet there ask for it (a pure function: whichever band stores
  // it first stores the same value).
  double end_hang(std::size_t k, int end, int sign) {
    std::atomic<float>& m = (*ends)[4 * k + 2 * static_cast<std::size_t>(end) + (sign < 0)];
    const float known = m.load(std::memory_order_relaxed);
    if (!std::isnan(known)) return known;
    const Bead& b = beads[k];
    const double dx = b.to[0] - b.from[0], dy = b.to[1] - b.from[1];
    const double length = std::hypot(dx, dy);
    const double cx = -dy / length * sign, cy = dx / length * sign;
    const auto v = static_cast<float>(hang(k, end ? b.to : b.from, cx, cy, b.width / 2));
    m.store(v, std::memory_order_relaxed);
    return v;
  }

  static double drop(const ProfilePoint& q, double plus, double minus) {
    return q.hangs > 0 ? plus : q.hangs < 0 ? minus : 0;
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
    if (tool == style.dark_tool) return kDark;
    if (tool == style.light_tool) return kLight;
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
  // With sag: `first` and `last` are the hangs at the first and last angle (equal: the hang
  // all the way round).
  void revolve(std::size_t k, const Vec3& p, const Section& sec, double from, double sweep, Code what, double first = 0,
               double last = 0) {
    const int steps = turn_steps(sweep, sec.reach * ppm);
    const std::size_t m = sec.half.size();
    va.clear();
    for (int j = 0; j <= steps; ++j) {
      const double angle = from + sweep * j / steps;
      const double ca = std::cos(angle), sa = std::sin(angle);
      // As along a piece: sampled in between only where the two ends differ.
      const double s = !sag ? 0 : j == 0 || first == last ? first : j == steps ? last : hang(k, p, ca, sa, sec.reach);
      for (const ProfilePoint& q : sec.half) {
        va.push_back(vertex({p[0] + q.s * ca, p[1] + q.s * sa, p[2] - sec.centre_below_top + q.z - drop(q, s, 0)},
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
    BeadSections sections(bead, ppm);
    const double dx = bead.to[0] - bead.from[0], dy = bead.to[1] - bead.from[1];
    const double length = std::hypot(dx, dy);
    const double tx = dx / length, ty = dy / length;
    const Vec3 side{-ty, tx, 0};
    const Vec3 a = along(bead, piece, pieces), b = along(bead, piece + 1, pieces);
    const std::uint32_t steps = sample_piece_hang(k, piece, pieces, a, b, side, sections.rigid.reach);
    sweep_piece(a, b, steps, side, sections, what);
    const double side_angle = std::atan2(side[1], side[0]);
    // The start: a joint with the bead before, or a round cap through -t; the end: a round cap
    // unless the next bead joins this one.
    if (piece == 0) {
      if (joins(k)) {
        joint(k, tx, ty, sections, what);
      } else {
        cap(k, 0, side_angle, sections, what);
      }
    }
    if (piece + 1 == pieces && !joins(k + 1)) cap(k, 1, side_angle, sections, what);
  }

 private:
  // The hang of each side of the piece from a to b into hang_plus and hang_minus: at its ends,
  // and only where they differ every kSagStepMm in between. Returns the steps to sweep it in.
  std::uint32_t sample_piece_hang(std::size_t k, std::uint32_t piece, std::uint32_t pieces, const Vec3& a, const Vec3& b,
                                  const Vec3& side, double reach) {
    std::uint32_t steps = 1;
    hang_plus.assign(2, 0.0), hang_minus.assign(2, 0.0);
    if (sag) {
      // The piece's ends first; only where they differ is the piece sampled in between.
      const double piece_mm = std::hypot(b[0] - a[0], b[1] - a[1]);
      const auto n = static_cast<std::uint32_t>(std::clamp(std::ceil(piece_mm / kSagStepMm), 1.0, 64.0));
      hang_plus.resize(n + 1), hang_minus.resize(n + 1);
      for (const std::uint32_t i : {0u, n}) {
        const bool end = i == 0 ? piece == 0 : piece + 1 == pieces;
        const Vec3 p = between(a, b, i, n);
        hang_plus[i] = end ? end_hang(k, i != 0, 1) : hang(k, p, side[0], side[1], reach);
        hang_minus[i] = end ? end_hang(k, i != 0, -1) : hang(k, p, -side[0], -side[1], reach);
      }
      if (hang_plus[0] != hang_plus[n] || hang_minus[0] != hang_minus[n]) {
        for (std::uint32_t i = 1; i < n; ++i) {
          const Vec3 p = between(a, b, i, n);
          hang_plus[i] = hang(k, p, side[0], side[1], reach);
          hang_minus[i] = hang(k, p, -side[0], -side[1], reach);
        }
        steps = n;
      }
    }
    return steps;
  }

  // The piece's body: the cross-section swept from a to b in `steps`, each ring hanging by the
  // samples of sample_piece_hang (one step: by those at the ends).
  void sweep_piece(const Vec3& a, const Vec3& b, std::uint32_t steps, const Vec3& side, BeadSections& sections,
                   Code what) {
    const Section& sec = sections.rigid;
    const std::size_t last = hang_plus.size() - 1;
    const Section& swept = sections.profile(steps > 1 || hang_plus[0] != 0 || hang_minus[0] != 0 || hang_plus[last] != 0 ||
                                            hang_minus[last] != 0);
    const std::size_t m = swept.full.size();
    const auto ring = [&](std::vector<Vertex>& out, const Vec3& p, double plus, double minus) {
      out.clear();
      for (const ProfilePoint& q : swept.full) {
        const Vec3 n{q.ns * side[0], q.ns * side[1], q.nz};
        const Vec3 off{q.s * side[0], q.s * side[1], q.z - sec.centre_below_top - drop(q, plus, minus)};
        out.push_back(vertex({p[0] + off[0], p[1] + off[1], p[2] + off[2]}, n));
      }
    };
    ring(vb, a, hang_plus[0], hang_minus[0]);
    for (std::uint32_t s = 0; s < steps; ++s) {
      std::swap(va, vb);
      const std::uint32_t e = steps == 1 ? static_cast<std::uint32_t>(last) : s + 1;
      ring(vb, between(a, b, s + 1, steps), hang_plus[e], hang_minus[e]);
      for (std::size_t i = 0; i < m; ++i) {
        const std::size_t i1 = (i + 1) % m;
        quad(va[i], vb[i], vb[i1], va[i1], what);
      }
    }
  }

  // The joint where bead k continues bead k - 1 (t = (tx, ty) its direction).
  void joint(std::size_t k, double tx, double ty, BeadSections& sections, Code what) {
    const Bead& prev = beads[k - 1];
    const double px = prev.to[0] - prev.from[0], py = prev.to[1] - prev.from[1];
    const double turn = std::atan2(px * ty - py * tx, px * tx + py * ty);
    if (turn != 0) {
      // The gap is on the outside of the turn: the right (-side) of the previous direction
      // for a left turn, its left for a right turn; swept from there by the turn.
      const double prev_side = std::atan2(px, -py);  // angle of (-py, px)
      const int s = turn > 0 ? -1 : 1;
      const double h0 = sag ? end_hang(k - 1, 1, s) : 0, h1 = sag ? end_hang(k, 0, s) : 0;
      revolve(k, beads[k].from, sections.profile(h0 != 0 || h1 != 0), turn > 0 ? prev_side + kPi : prev_side, turn, what,
              h0, h1);
    }
  }

  // A round cap at a free end of bead k (0 from, 1 to): half a turn from the +side, through -t
  // at the start and +t at the end.
  void cap(std::size_t k, int end, double side_angle, BeadSections& sections, Code what) {
    const Bead& bead = beads[k];
    const double h0 = sag ? end_hang(k, end, 1) : 0, h1 = sag ? end_hang(k, end, -1) : 0;
    revolve(k, end ? bead.to : bead.from, sections.profile(h0 != 0 || h1 != 0), side_angle, end ? -kPi : kPi, what, h0,
            h1);
  }
};

}  // namespace

Render render_beads(const std::vector<Bead>& beads, const Camera& camera, const BeadStyle& style, const Shading& shading) {
  const SampleGrid grid(camera, shading.supersampling);
  Render out = detail::blank_render(camera);
  const bool sagging = style.sag && style.sag_ratio > 0 && std::isfinite(style.sag_ratio);
  std::optional<SagModel> sag_model;
  if (sagging) sag_model.emplace(beads, style.sag_ratio);
  const SagModel* sag = sag_model ? &*sag_model : nullptr;
  std::vector<std::atomic<float>> ends(sagging ? 4 * beads.size() : 0);
  tbb::parallel_for(std::size_t{0}, ends.size(),
                    [&](std::size_t i) { ends[i].store(std::numeric_limits<float>::quiet_NaN(), std::memory_order_relaxed); });
  const double ppm = camera.px_per_mm;
  const int band_count = (camera.height + detail::kBandRows - 1) / detail::kBandRows;
  std::vector<std::vector<std::uint32_t>> bands(static_cast<std::size_t>(band_count));
  // Nearest first: a piece whose whole box is already covered by nearer surface is skipped (the
  // infill, the inner walls and the far side of a print: most of it).
  std::vector<Piece> pieces;
  {
    Drawer probe{beads, style, grid, camera.toward_eye, ppm, 0.25 / ppm, sag, &ends, {}, {}, {}, {}, {}, {}, {}, {}};
    for (std::size_t k = 0; k < beads.size(); ++k) {
      if (!probe.shown(k)) continue;
      const Bead& b = beads[k];
      const double length = std::sqrt(detail::dot(detail::sub(b.to, b.from), detail::sub(b.to, b.from))) * ppm;
      const auto n = static_cast<std::uint32_t>(std::clamp(std::ceil(length / kPiecePx), 1.0, 1e6));
      for (std::uint32_t i = 0; i < n; ++i) {
        const Extent e = extent_of(b, i, n, grid, ppm, sagging);
        if (e.x1 < 0 || e.x0 > camera.width || e.y1 < 0 || e.y0 > camera.height) continue;
        pieces.push_back({e.nearest, static_cast<std::uint32_t>(k), i, n});
      }
    }
    std::stable_sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) { return a.nearest > b.nearest; });
    for (std::size_t p = 0; p < pieces.size(); ++p) {
      const Piece& pc = pieces[p];
      const Extent e = extent_of(beads[pc.bead], pc.index, pc.count, grid, ppm, sagging);
      detail::bin(bands, static_cast<std::uint32_t>(p), e.y0, e.y1, camera.height);
    }
  }

  // Colours in linear light, for the shading and the averaging over samples.
  const auto linear = [](const Rgb& c) {
    return std::array<double, 3>{detail::srgb_to_linear(c.r), detail::srgb_to_linear(c.g), detail::srgb_to_linear(c.b)};
  };
  const std::array<std::array<double, 3>, 4> colour = {linear(shading.background), linear(style.dark), linear(style.light),
                                                       linear(style.other)};
  // Per code: the albedo's luminance (averaged in linear light) and the white share.
  const double albedo[4] = {0, colour::relative_luminance(style.dark), colour::relative_luminance(style.light),
                            colour::relative_luminance(style.other)};
  const double share[4] = {0, 0, 1, 0.5};
  const Vec3 light = detail::light_direction(camera);
  const double ambient = std::clamp(shading.ambient, 0.0, 1.0);

  std::atomic<int> done{0};
  std::mutex progress_mutex;
  int reported = 0;
  tbb::parallel_for(0, band_count, [&](int b) {
    Drawer d{beads, style, grid, camera.toward_eye, ppm, 0.25 / ppm, sag, &ends, {}, {}, {}, {}, {}, {}, {}, {}};
    const int row0 = b * detail::kBandRows, row1 = std::min(camera.height, row0 + detail::kBandRows);
    detail::reset(d.band, grid, row0, row1);
    d.normal.assign(d.band.depth.size(), {0.0f, 0.0f, 0.0f});
    d.code.assign(d.band.depth.size(), kNone);
    for (const std::uint32_t p : bands[static_cast<std::size_t>(b)]) {
      const Piece& pc = pieces[p];
      const Extent e = extent_of(beads[pc.bead], pc.index, pc.count, grid, ppm, sagging);
      if (!detail::hidden(d.band, e.x0, e.x1, e.y0, e.y1, e.nearest)) d.draw(pc.bead, pc.index, pc.count);
    }
    // Resolve the samples into pixels.
    const int spp = d.band.spp;
    for (int j = row0; j < row1; ++j) {
      for (int i = 0; i < camera.width; ++i) {
        const std::size_t base = d.band.index(i, j, 0);
        int covered = 0;
        double y_sum = 0, share_sum = 0, rgb[3] = {0, 0, 0}, nsum[3] = {0, 0, 0};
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
            y_sum += albedo[c];
            share_sum += share[c];
            nearest = std::max(nearest, d.band.depth[at]);
          }
          for (int a = 0; a < 3; ++a) rgb[a] += colour[c][static_cast<std::size_t>(a)] * shade;
        }
        detail::store_pixel(out, i, j, spp, covered, y_sum, share_sum, nsum, nearest, rgb);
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
