// SPDX-License-Identifier: GPL-3.0-or-later
// The variable offset of one outline (DESIGN.md, "Sample points along outline segments every
// 0.1 mm, displaced along the outward normal of their segment", and the corner rules of eq. 3).
// Collinearity of a corner is decided exactly (the geometry kernel's orientation; with the
// floating-point baseline of studies, in double with a tolerance); everything else is a
// construction in double. (Constant offsets are polygon::offset, with the same corner rules
// but for inward corners that swallow a segment, which it joins through the corner.)
#include <algorithm>
#include <cmath>

#include "polygon/polygon.h"
#include "hatch/hatch.h"

namespace hatch3d::hatch {
namespace {

// A miter longer than this many times the larger offset is a nearly straight corner (an angle
// within about 6 degrees of straight for equal offsets).
constexpr double kMaxMiter = 10.0;

// mm: far below the machine's 1 um, far above the rounding of coordinates of a few metres.
constexpr double kMergeDistance = 1e-6;

struct Segment {
  Vec2 from, direction, normal;  // unit direction; outward (right-hand) unit normal
  double length = 0;
  double drop_start = 0, drop_end = 0;  // lengths at either end whose samples a shortcut drops
};

void note_offset(DisplaceStats& stats, double d) {
  stats.min_offset = stats.offsets_seen == 0 ? d : std::min(stats.min_offset, d);
  stats.max_offset = stats.offsets_seen == 0 ? d : std::max(stats.max_offset, d);
  ++stats.offsets_seen;
}

// The engine on a plain ring: segment i runs from points[i] to points[i + 1].
DisplacedLoop displace_ring(const std::vector<Vec2>& input, const OffsetAt& offset_of_input, const HatchSettings& settings,
                            DisplaceStats& stats) {
  DisplacedLoop out;
  // Points closer than a nanometre merge (into the later one's segment): the resolution leaves
  // such pieces where it rounds a crossing, and their direction is rounding noise, no geometry
  // to offset along. `source[j]` is the input segment whose offset point j's segment takes.
  std::vector<Vec2> points;
  std::vector<std::size_t> source;
  points.reserve(input.size()), source.reserve(input.size());
  for (std::size_t k = 0; k < input.size(); ++k) {
    if (!points.empty() && polygon::closer_than(points.back(), input[k], kMergeDistance)) {
      source.back() = k;
      continue;
    }
    points.push_back(input[k]);
    source.push_back(k);
  }
  while (points.size() > 1 && polygon::closer_than(points.front(), points.back(), kMergeDistance)) {
    points.pop_back();
    source.pop_back();
  }
  const std::size_t n = points.size();
  if (n < 3) return out;
  const OffsetAt offset = [&source, &offset_of_input](std::size_t i, double t) { return offset_of_input(source[i], t); };
  std::vector<std::uint32_t> local;  // per output point: its segment here (source[] of it is out.segment)
  std::vector<Segment> seg(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = points[i];
    const Vec2& b = points[(i + 1) % n];
    Segment& s = seg[i];
    s.from = a;
    s.length = std::hypot(b[0] - a[0], b[1] - a[1]);
    if (s.length > 0) s.direction = {(b[0] - a[0]) / s.length, (b[1] - a[1]) / s.length};
    s.normal = {s.direction[1], -s.direction[0]};
  }
  // Corners: eq. 3 with the offsets of both segments at the vertex.
  // Each vertex's corner points (one or two), vertex by vertex in one array: corner i is
  // corners[corner_begin[i] .. corner_begin[i + 1]).
  std::vector<Vec2> corners;
  corners.reserve(n + n / 4);
  std::vector<std::uint32_t> corner_begin(n + 1);
  const double bevel_run = std::sqrt(settings.bevel_ratio * settings.bevel_ratio - 1);
  for (std::size_t i = 0; i < n; ++i) {
    corner_begin[i] = static_cast<std::uint32_t>(corners.size());
    const std::size_t p = (i + n - 1) % n;
    const Vec2& a = points[p];
    const Vec2& b = points[i];
    const Vec2& c = points[(i + 1) % n];
    const double d_in = offset(p, 1.0), d_out = offset(i, 0.0);
    note_offset(stats, d_in);
    note_offset(stats, d_out);
    const bool collinear = seg[p].length == 0 || seg[i].length == 0 ||
                           (settings.arithmetic == Arithmetic::exact
                                ? polygon::orientation(a, b, c) == 0
                                : floating_orientation(a, b, c) == 0);
    const CornerShift parts = collinear ? CornerShift{} : corner_shift(seg[p].normal, seg[i].normal, d_in, d_out);
    const double largest = std::max(std::abs(d_in), std::abs(d_out));
    const double miter = std::hypot(parts.miter[0], parts.miter[1]);
    const double slide = std::hypot(parts.slide[0], parts.slide[1]);
    // Eq. 3 holds while the moved corner stays on its own two segments. Where the offsets differ
    // at a nearly straight corner it slides along the outline like 2 h / angle (to infinity on a
    // straight one, and with rounding noise on one straight up to rounding): beyond the shorter
    // segment, or beyond kMaxMiter offsets, the corner takes the mean offset on its bisector.
    if (!collinear && !(miter <= kMaxMiter * largest && slide <= kMaxMiter * largest &&
                        slide <= std::min(seg[p].length, seg[i].length))) {
      if (miter <= kMaxMiter * largest) {
        corners.push_back({b[0] + parts.miter[0], b[1] + parts.miter[1]});
        ++stats.mean_offset_corners;
        continue;
      }
    }
    const Vec2 shift{parts.miter[0] + parts.slide[0], parts.miter[1] + parts.slide[1]};
    const double reach = std::hypot(shift[0], shift[1]);
    // Folding back (or nearly), eq. 3's miter grows without bound (oracles/eq3_near_collinear.tsv):
    // there, as for exactly collinear neighbours, the two normal offsets are averaged.
    const bool nearly_straight = !collinear && !(reach <= kMaxMiter * largest);
    if (collinear || nearly_straight) {
      // Straight on (or folding back): the average of the two normal offsets, along the normal
      // of the longer segment (a short one folding back has no say in where the outline is).
      const Vec2& nrm = seg[i].length >= seg[p].length ? seg[i].normal : seg[p].normal;
      const double d = 0.5 * (d_in + d_out);
      corners.push_back({b[0] + d * nrm[0], b[1] + d * nrm[1]});
      continue;
    }
    // Along BA and BC (unit vectors -direction_in and direction_out).
    const double back = -(shift[0] * seg[p].direction[0] + shift[1] * seg[p].direction[1]);
    const double ahead = shift[0] * seg[i].direction[0] + shift[1] * seg[i].direction[1];
    if (back > 0 || ahead > 0) {
      // Inward (shortcut) corner: samples that the moved corner passes are dropped, not moved.
      seg[p].drop_end = std::max(seg[p].drop_end, back);
      seg[i].drop_start = std::max(seg[i].drop_start, ahead);
      ++stats.shortcut_corners;
      corners.push_back({b[0] + shift[0], b[1] + shift[1]});
    } else if (reach > settings.bevel_ratio * std::abs(d_in) && reach > settings.bevel_ratio * std::abs(d_out)) {
      // Sharp outward corner: cut where the miter would leave b times either offset.
      const Segment& in = seg[p];
      const Segment& outgoing = seg[i];
      corners.push_back({b[0] + d_in * in.normal[0] + std::abs(d_in) * bevel_run * in.direction[0],
                         b[1] + d_in * in.normal[1] + std::abs(d_in) * bevel_run * in.direction[1]});
      corners.push_back({b[0] + d_out * outgoing.normal[0] - std::abs(d_out) * bevel_run * outgoing.direction[0],
                         b[1] + d_out * outgoing.normal[1] - std::abs(d_out) * bevel_run * outgoing.direction[1]});
      ++stats.bevelled_corners;
    } else {
      corners.push_back({b[0] + shift[0], b[1] + shift[1]});
    }
  }
  // Samples every sampling_mm along the whole outline, the leftover carried across vertices.
  corner_begin[n] = static_cast<std::uint32_t>(corners.size());
  const double step = settings.sampling_mm;
  double perimeter = 0;
  for (const Segment& s : seg) perimeter += s.length;
  const std::size_t expected = corners.size() + static_cast<std::size_t>(std::min(perimeter / step, 1e7)) + 1;
  out.points.reserve(expected), out.segment.reserve(expected), local.reserve(expected);
  double next = step;  // arc length of the next sample, measured from the current vertex
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = corner_begin[i]; k < corner_begin[i + 1]; ++k) {
      const Vec2& q = corners[k];
      out.points.push_back(q);
      out.segment.push_back(static_cast<std::uint32_t>(source[i]));
      local.push_back(static_cast<std::uint32_t>(i));
    }
    const Segment& s = seg[i];
    for (; next < s.length; next += step) {
      if (next < s.drop_start || next > s.length - s.drop_end) {
        ++stats.dropped_samples;
        continue;
      }
      const double t = next / s.length;
      const double d = offset(i, t);
      note_offset(stats, d);
      ++stats.samples;
      out.points.push_back({s.from[0] + next * s.direction[0] + d * s.normal[0],
                            s.from[1] + next * s.direction[1] + d * s.normal[1]});
      out.segment.push_back(static_cast<std::uint32_t>(source[i]));
      local.push_back(static_cast<std::uint32_t>(i));
    }
    next -= s.length;
  }
  // An inset deeper than the outline is wide turns the whole ring over: a scaled point
  // reflection keeps its orientation, so the winding rule alone would keep it. Every edge then
  // runs against the segment it came from; such a ring bounds nothing.
  std::size_t forward = 0, backward = 0;
  for (std::size_t j = 0; j < out.points.size(); ++j) {
    const std::size_t k = (j + 1) % out.points.size();
    const std::uint32_t i = local[j];  // the edge from point j runs along segment i's offset
    const double along = (out.points[k][0] - out.points[j][0]) * seg[i].direction[0] +
                         (out.points[k][1] - out.points[j][1]) * seg[i].direction[1];
    (along > 0 ? forward : backward) += along != 0 ? 1 : 0;
  }
  if (forward == 0 && backward > 0) {
    ++stats.collapsed_loops;
    return {};
  }
  return out;
}

}  // namespace

DisplacedLoop displace_loop(const slice::Loop& loop, const OffsetAt& offset, const HatchSettings& settings,
                            DisplaceStats& stats) {
  std::vector<Vec2> points;
  points.reserve(loop.points.size());
  for (const auto& p : loop.points) points.push_back(p.xy);
  return displace_ring(points, offset, settings, stats);
}

}  // namespace hatch3d::hatch
