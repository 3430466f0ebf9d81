// SPDX-License-Identifier: GPL-3.0-or-later
// Where the prime tower stands: clear of the part, on the bed.
//
// Every layer's outlines lie on the mesh's triangles, so seen from above they lie inside the
// triangles' shadows: a tower that keeps clear of every triangle's shadow keeps clear of the part
// on every layer (and of each island separately, so a tower may stand between parts). An ooze
// shield rings each layer's convex hull at its distance (and leans out from the shield above
// within the same distance of the part's hull), so with a shield the tower keeps clear of the
// hull of all the vertices, grown by the shield's distance and a line width. The gap kept is
// skirt_distance, the gap the skirt keeps from the parts.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "internal/setting_checks.h"
#include "pipeline/pipeline.h"
#include "polygon/polygon.h"

namespace hatch3d::pipeline {
namespace {

using detail::bed_range;
using detail::blame;
using detail::num;
using polygon::Vec2;

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length2 = dx * dx + dy * dy;
  double t = length2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

// The distance between two convex polygons (or a point or segment, for a footprint with fewer than
// three corners): 0 when they overlap or touch, decided exactly (segments meeting, a corner inside
// the other); else the least distance from a corner of one to an edge of the other, a construction
// in double (a clearance in mm, not a topological decision).
double distance_between(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  // A segment has one edge, a point one of length 0.
  const auto edges = [](const std::vector<Vec2>& ring) { return ring.size() == 2 ? std::size_t{1} : ring.size(); };
  for (std::size_t i = 0; i < edges(a); ++i) {
    for (std::size_t j = 0; j < edges(b); ++j) {
      if (polygon::segments_meet(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return 0;
    }
  }
  if (a.size() >= 3 && !b.empty() && polygon::locate(a, b[0]) != polygon::Location::outside) return 0;
  if (b.size() >= 3 && !a.empty() && polygon::locate(b, a[0]) != polygon::Location::outside) return 0;
  double d = std::numeric_limits<double>::infinity();
  const auto from_corners = [&](const std::vector<Vec2>& corners, const std::vector<Vec2>& ring) {
    for (const Vec2& p : corners) {
      for (std::size_t j = 0; j < edges(ring); ++j) d = std::min(d, distance_to_segment(p, ring[j], ring[(j + 1) % ring.size()]));
    }
  };
  from_corners(a, b);
  from_corners(b, a);
  return d;
}

std::vector<Vec2> square(const Vec2& centre, double half) {
  return {{centre[0] - half, centre[1] - half},
          {centre[0] + half, centre[1] - half},
          {centre[0] + half, centre[1] + half},
          {centre[0] - half, centre[1] + half}};
}

struct Candidate {
  Vec2 on_bed;
  const char* where;
};

}  // namespace

double prime_tower_clearance(const toolpath::ToolpathSettings& t) {
  return t.skirt_distance + (t.ooze_shield ? t.ooze_shield_distance + t.line_width : 0);
}

std::vector<Vec2> part_footprint(const mesh::TexturedMesh& mesh) {
  std::vector<Vec2> points;
  points.reserve(mesh.positions.size());
  for (const auto& p : mesh.positions) points.push_back({p[0], p[1]});
  return toolpath::convex_hull(points);
}

namespace {

// The least distance, up to `enough` (a distance at least that is reported as `enough`), from the
// square to the part seen from above: each triangle's shadow whose box comes that close.
double distance_to_shadows(const mesh::TexturedMesh& mesh, const std::vector<Vec2>& sq, double enough) {
  const double x0 = sq[0][0] - enough, x1 = sq[2][0] + enough, y0 = sq[0][1] - enough, y1 = sq[2][1] + enough;
  double d = enough;
  std::vector<Vec2> shadow(3);
  for (const auto& t : mesh.triangles) {
    double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
    for (int c = 0; c < 3; ++c) {
      const auto& p = mesh.positions[t[static_cast<std::size_t>(c)]];
      shadow[static_cast<std::size_t>(c)] = {p[0], p[1]};
      lo_x = std::min(lo_x, p[0]), hi_x = std::max(hi_x, p[0]), lo_y = std::min(lo_y, p[1]), hi_y = std::max(hi_y, p[1]);
    }
    if (hi_x < x0 || lo_x > x1 || hi_y < y0 || lo_y > y1) continue;
    d = std::min(d, distance_between(shadow, sq));
    if (d == 0) break;
  }
  return d;
}

}  // namespace

TowerPlacement place_prime_tower(PrintSetup& setup, const mesh::TexturedMesh& mesh, const std::string& path) {
  toolpath::ToolpathSettings& t = setup.planning;
  const settings::Settings& s = setup.settings;
  const Vec2 origin{setup.printer.origin_x, setup.printer.origin_y};
  const std::array<double, 2> asked = prime_tower_on_bed(s);
  TowerPlacement placed{{asked[0], asked[1]}, "given", false};
  if (!t.prime_tower) return placed;
  // The hull only where a shield needs it (it costs a sort of every vertex).
  const std::vector<Vec2> footprint = t.ooze_shield ? part_footprint(mesh) : std::vector<Vec2>{};
  const double half = t.prime_tower_size / 2, clearance = prime_tower_clearance(t);
  // Compared in the layers' frame, where the part's vertices are.
  const auto gap_at = [&](const Vec2& on_bed) {
    const std::vector<Vec2> tower = square({on_bed[0] - origin[0], on_bed[1] - origin[1]}, half);
    return t.ooze_shield ? distance_between(footprint, tower) : distance_to_shadows(mesh, tower, clearance);
  };
  const auto set = [&](const Vec2& on_bed) {
    t.prime_tower_x = on_bed[0] - origin[0];
    t.prime_tower_y = on_bed[1] - origin[1];
  };
  const bool automatic = !s.number_or_auto("prime_tower_x") && !s.number_or_auto("prime_tower_y");
  if (!automatic) {
    const double gap = gap_at(placed.on_bed);
    if (gap < clearance) {
      std::ostringstream reason;
      reason << "the prime tower centred at (" << num(placed.on_bed[0]) << ", " << num(placed.on_bed[1])
             << ") on the bed comes " << (gap == 0 ? std::string("into the part") : "within " + num(std::round(gap * 10) / 10) + " mm of the part")
             << ", which needs " << num(clearance) << " mm (skirt_distance" << (t.ooze_shield ? " and the ooze shield" : "")
             << "); set prime_tower_x and prime_tower_y to auto to place it clear";
      throw InputError(blame(s, {"prime_tower_x", "prime_tower_y", "object_x", "object_y"}), reason.str());
    }
    return placed;
  }

  // The corners first (the usual place, far from the part's centre), 25 mm in as by default, then
  // as close to the edge as the skirt around the tower allows; then the middles of the edges.
  const detail::BedRange bed = bed_range(s);
  const double skirt = t.skirt_loops > 0 ? t.skirt_distance + t.skirt_loops * t.line_width : 0;
  const double tight = half + skirt + 1;
  std::vector<Candidate> candidates;
  for (const double inset : {25.0, tight}) {
    candidates.push_back({{bed.max_x - inset, bed.max_y - inset}, "back right"});
    candidates.push_back({{bed.min_x + inset, bed.max_y - inset}, "back left"});
    candidates.push_back({{bed.max_x - inset, bed.min_y + inset}, "front right"});
    candidates.push_back({{bed.min_x + inset, bed.min_y + inset}, "front left"});
  }
  const double mid_x = (bed.min_x + bed.max_x) / 2, mid_y = (bed.min_y + bed.max_y) / 2;
  candidates.push_back({{mid_x, bed.max_y - tight}, "back"});
  candidates.push_back({{bed.max_x - tight, mid_y}, "right"});
  candidates.push_back({{bed.min_x + tight, mid_y}, "left"});
  candidates.push_back({{mid_x, bed.min_y + tight}, "front"});
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Candidate& c = candidates[k];
    const bool on_bed = c.on_bed[0] - half >= bed.min_x && c.on_bed[0] + half <= bed.max_x &&
                        c.on_bed[1] - half >= bed.min_y && c.on_bed[1] + half <= bed.max_y;
    if (!on_bed || gap_at(c.on_bed) < clearance) continue;
    set(c.on_bed);
    return {c.on_bed, c.where, k != 0};
  }
  const auto& [lo, hi] = mesh.report.bbox_mm;  // the part's box, layers' frame
  const double lo_x = lo[0] + origin[0], hi_x = hi[0] + origin[0], lo_y = lo[1] + origin[1], hi_y = hi[1] + origin[1];
  std::ostringstream reason;
  reason << "no room on the bed for the " << num(t.prime_tower_size) << " mm prime tower " << num(clearance)
         << " mm clear of the part (x " << num(std::round(lo_x)) << ".." << num(std::round(hi_x)) << ", y "
         << num(std::round(lo_y)) << ".." << num(std::round(hi_y)) << " mm on the bed): scale the part down, move it "
         << "(object_x, object_y), use a smaller prime_tower_size, or set prime_tower=false";
  throw InputError(path, reason.str());
}

}  // namespace hatch3d::pipeline
