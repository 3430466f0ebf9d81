// SPDX-License-Identifier: GPL-3.0-or-later
// The floating-point baseline slicer: triangle by triangle with a tolerance, then segments
// joined by the proximity of their ends (as slicers that snap or hash endpoints do). Nothing
// here is exact on purpose; studies measure what that costs against the face walk.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "core/arithmetic.h"
#include "internal/floating_chains.h"

namespace hatch3d::slice::detail {
namespace {

struct Cut {
  OutlinePoint from, to;
  OutlineSegment segment;
};

mesh::Vec2 corner_uv(const mesh::TexturedMesh& m, std::uint32_t f, int c, double t) {
  const auto& uv = m.corner_uv[f];
  const mesh::Vec2& a = uv[c];
  const mesh::Vec2& b = uv[(c + 1) % 3];
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
}

// Where the plane crosses the edge from corner c to corner c + 1 of face f, computed from that
// corner (the face on the other side computes it from its own end).
OutlinePoint edge_crossing(const mesh::TexturedMesh& m, std::uint32_t f, int c, const double* d) {
  const mesh::Vec3& p = m.positions[m.triangles[f][c]];
  const mesh::Vec3& q = m.positions[m.triangles[f][(c + 1) % 3]];
  const double t = d[c] / (d[c] - d[(c + 1) % 3]);
  OutlinePoint point;
  point.xy = {p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])};
  point.halfedge = 3 * f + static_cast<std::uint32_t>(c);
  point.t = t;
  return point;
}

OutlinePoint corner_point(const mesh::TexturedMesh& m, std::uint32_t f, int c) {
  const mesh::Vec3& p = m.positions[m.triangles[f][c]];
  OutlinePoint point;
  point.xy = {p[0], p[1]};
  point.halfedge = 3 * f + static_cast<std::uint32_t>(c);
  point.vertex = m.triangles[f][c];
  return point;
}

// The face's segment from where the outline enters it (above -> below in corner order) to where
// it leaves, if it has one of non-zero length.
bool cut_face(const mesh::TexturedMesh& m, std::uint32_t f, double z, Cut& cut) {
  double d[3];
  int side[3], on = 0, up = 0, down = 0;
  for (int c = 0; c < 3; ++c) {
    d[c] = m.positions[m.triangles[f][c]][2] - z;
    side[c] = d[c] > kFloatingEpsilonMm ? 1 : (d[c] < -kFloatingEpsilonMm ? -1 : 0);
    on += side[c] == 0;
    up += side[c] == 1;
    down += side[c] == -1;
  }
  double t_from = 0, t_to = 0;
  int c_from = -1, c_to = -1;
  if (on == 2 && up == 1) {  // an edge in the plane, the face above it: the edge itself
    for (int c = 0; c < 3; ++c) {
      if (side[c] == 0 && side[(c + 1) % 3] == 0) {
        cut.from = corner_point(m, f, c);
        cut.to = corner_point(m, f, (c + 1) % 3);
        c_from = c_to = c;
        t_to = 1;
      }
    }
  } else {
    if (up == 0 || down == 0) return false;  // touching, or not reaching the plane
    for (int c = 0; c < 3; ++c) {
      const int before = side[(c + 2) % 3], self = side[c], after = side[(c + 1) % 3];
      if (self == 1 && after == -1) {
        cut.from = edge_crossing(m, f, c, d);
        c_from = c, t_from = cut.from.t;
      } else if (self == -1 && after == 1) {
        cut.to = edge_crossing(m, f, c, d);
        c_to = c, t_to = cut.to.t;
      } else if (self == 0 && before == 1 && after == -1) {
        cut.from = corner_point(m, f, c);
        c_from = c, t_from = 0;
      } else if (self == 0 && before == -1 && after == 1) {
        cut.to = corner_point(m, f, c);
        c_to = c, t_to = 0;
      }
    }
  }
  if (c_from < 0 || c_to < 0 || cut.from.xy == cut.to.xy) return false;
  cut.segment.triangle = f;
  cut.segment.has_uv = m.has_uv[f] != 0;
  cut.segment.uv_begin = corner_uv(m, f, c_from, t_from);
  cut.segment.uv_end = corner_uv(m, f, c_to, t_to);
  cut.segment.normal = unit_normal(m, f);
  return true;
}

struct CellHash {
  std::size_t operator()(const std::pair<std::int64_t, std::int64_t>& c) const {
    return std::hash<std::uint64_t>()(static_cast<std::uint64_t>(c.first) * 0x9E3779B97F4A7C15ULL ^
                                      static_cast<std::uint64_t>(c.second));
  }
};

}  // namespace

Vec3 unit_normal(const mesh::TexturedMesh& m, std::uint32_t t) {
  const auto& a = m.positions[m.triangles[t][0]];
  const auto& b = m.positions[m.triangles[t][1]];
  const auto& e = m.positions[m.triangles[t][2]];
  const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{e[0] - a[0], e[1] - a[1], e[2] - a[2]};
  Vec3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (length > 0) n = {n[0] / length, n[1] / length, n[2] / length};
  return n;
}

void floating_chains(const mesh::TexturedMesh& m, const std::uint32_t* faces, std::size_t face_count, double z,
                     std::vector<Chain>& closed, std::vector<Chain>& open) {
  std::vector<Cut> cuts;
  for (std::size_t i = 0; i < face_count; ++i) {
    Cut cut;
    if (cut_face(m, faces[i], z, cut)) cuts.push_back(cut);
  }
  // Segment starts hashed on a grid of the join tolerance; an end joins the nearest unclaimed
  // start within it (the 3 x 3 cells around the end), lowest index on ties.
  const double tolerance = kFloatingEpsilonMm;
  auto cell = [tolerance](const Vec2& p) {
    // Clamped so that coordinates beyond ~9,000 km still give an integer (one crowded cell).
    auto index = [tolerance](double x) {
      return static_cast<std::int64_t>(std::clamp(std::floor(x / tolerance), -9e18, 9e18));
    };
    return std::make_pair(index(p[0]), index(p[1]));
  };
  std::unordered_map<std::pair<std::int64_t, std::int64_t>, std::vector<std::uint32_t>, CellHash> starts;
  for (std::uint32_t i = 0; i < cuts.size(); ++i) starts[cell(cuts[i].from.xy)].push_back(i);
  constexpr std::uint32_t kNoNext = kNone;
  std::vector<std::uint32_t> successor(cuts.size(), kNoNext);
  std::vector<std::uint8_t> claimed(cuts.size(), 0);
  for (std::uint32_t i = 0; i < cuts.size(); ++i) {
    const Vec2& end = cuts[i].to.xy;
    const auto [cx, cy] = cell(end);
    std::uint32_t best = kNoNext;
    double best_distance = tolerance;
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto found = starts.find({cx + dx, cy + dy});
        if (found == starts.end()) continue;
        for (const std::uint32_t j : found->second) {
          if (j == i || claimed[j]) continue;
          const double distance = std::hypot(cuts[j].from.xy[0] - end[0], cuts[j].from.xy[1] - end[1]);
          if (distance < best_distance || (distance == best_distance && j < best)) {
            best = j;
            best_distance = distance;
          }
        }
      }
    }
    if (best != kNoNext) {
      successor[i] = best;
      claimed[best] = 1;
    }
  }
  std::vector<std::uint8_t> visited(cuts.size(), 0);
  // Each start is claimed at most once, so chains from unclaimed starts end where nothing
  // joins on, and everything else lies on cycles.
  auto follow = [&](std::uint32_t first) {
    Chain chain;
    std::uint32_t i = first;
    while (true) {
      visited[i] = 1;
      chain.points.push_back(cuts[i].from);
      chain.segments.push_back(cuts[i].segment);
      const std::uint32_t next = successor[i];
      if (next == first) {
        chain.closed = true;
        return chain;
      }
      if (next == kNoNext || visited[next]) {
        chain.points.push_back(cuts[i].to);
        return chain;
      }
      i = next;
    }
  };
  // Open chains start at segments nothing joins onto; what is left are cycles.
  for (std::uint32_t i = 0; i < cuts.size(); ++i) {
    if (claimed[i]) continue;
    Chain chain = follow(i);
    if (chain.points.size() >= 2) open.push_back(std::move(chain));
  }
  for (std::uint32_t i = 0; i < cuts.size(); ++i) {
    if (visited[i]) continue;
    Chain chain = follow(i);
    if (chain.closed && chain.points.size() >= 3) closed.push_back(std::move(chain));
  }
}

}  // namespace hatch3d::slice::detail
