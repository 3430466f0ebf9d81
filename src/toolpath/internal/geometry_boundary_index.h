// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to the toolpath stage: the boundary edges of a set of regions in a uniform grid, for
// the many segment and point queries of line joining and travel planning (layers have 10^4 to
// 10^5 boundary vertices and thousands of queries; a scan of every edge per query is too slow).
//
// Cells are visited conservatively (ranges widened by far more than their rounding), so
// rounding cannot hide an edge; every yes/no answer about an edge is then decided by
// the geometry kernel's exact predicates (polygon.h). Only contact positions (parameters, points)
// are rounded. Const queries may run concurrently.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "hatch/hatch.h"
#include "toolpath/toolpath.h"

namespace hatch3d::toolpath::geometry {

// Where a query segment a-b meets a boundary edge.
struct Contact {
  double t = 0;  // parameter along a-b, in [0, 1] (rounded)
  Vec2 point{};  // a + t (b - a), or the exact vertex / endpoint when the contact is one
  std::uint32_t ring = 0, edge = 0;  // the edge: ring index, edge i runs ring[i] -> ring[i + 1]
};

struct Location {
  int region = -1;           // the region whose interior holds the point (or whose boundary is nearest)
  bool on_boundary = false;  // within the tolerance of a boundary edge
  std::uint32_t ring = 0, edge = 0;  // on the boundary: the nearest edge
};

// A read-only view of consecutive elements (C++17 has no std::span): the index's rings live in
// one array.
template <class T>
class Span {
 public:
  Span(const T* data, std::size_t size) : data_(data), size_(size) {}
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  const T& front() const { return data_[0]; }
  const T& back() const { return data_[size_ - 1]; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }

 private:
  const T* data_;
  std::size_t size_;
};

class BoundaryIndex {
 public:
  explicit BoundaryIndex(const std::vector<polygon::Region>& regions);

  // Whether the closed segment a-b shares a point with any boundary edge (exact).
  bool meets(const Vec2& a, const Vec2& b) const;
  // The boundary edges whose boxes meet the box [lo, hi] (every edge that can meet a segment
  // inside it; some more than once), into `out` (cleared first).
  void edges_near(const Vec2& lo, const Vec2& hi, std::vector<std::array<Vec2, 2>>& out) const;
  // Every contact of a-b with the boundary: one per edge crossed or touched, the two ends of a
  // collinear overlap; unsorted.
  std::vector<Contact> contacts(const Vec2& a, const Vec2& b) const;
  // The region holding p (exact even-odd ray cast with holes, by the kernel's orientation); within `tol` of an edge: on the
  // boundary, with that edge's region.
  Location locate(const Vec2& p, double tol) const;
  // Whether a-b lies in the closed regions: every piece between its contacts with the boundary
  // lies inside or on the boundary. Pieces shorter than `tol` are not judged, so ends that lie
  // on the boundary up to rounding do not count as leaving it.
  bool segment_within(const Vec2& a, const Vec2& b, double tol) const;

  // The rings of the regions with two points or more, in order (each outer ring, then its holes).
  std::size_t ring_count() const { return ring_start_.size() - 1; }
  Span<Vec2> ring(std::size_t r) const {
    return {points_.data() + ring_start_[r], ring_start_[r + 1] - ring_start_[r] - 1};
  }
  int ring_region(std::size_t r) const { return ring_region_[r]; }
  // Arc length along ring r from its first point to point i (i = size: the whole ring).
  Span<double> ring_arc(std::size_t r) const;

 private:
  template <class F>
  void for_each_edge(F&& visit) const;
  template <class F>
  void for_each_cell(const Vec2& a, const Vec2& b, double margin, F&& visit) const;
  // A distance far above the rounding of cell indices and of y along a segment (~1e-16 of the
  // coordinates) and far below any feature: widening every visit by it makes visits conservative.
  // Inline: every visit and query asks.
  double rounding_slack(const Vec2& a, const Vec2& b) const {
    const double scale = std::max(std::max(box_scale_, std::fabs(a[0])),
                                  std::max(std::max(std::fabs(a[1]), std::fabs(b[0])), std::fabs(b[1])));
    return 1e-10 * scale;
  }
  long cell_x(double x) const;
  long cell_y(double y) const;
  // On the boundary at edge k (a flat index, see points_).
  Location edge_location(std::uint32_t k) const {
    const std::uint32_t r = ring_of_[k];
    return {ring_region_[r], true, r, k - ring_start_[r]};
  }

  // Every ring's points, each ring closed by a copy of its first point, so that edge k (a flat
  // index) runs points_[k] -> points_[k + 1] with no wrap-around: one array instead of a copy
  // per ring plus edges repeating their end points. Ring r is points_[ring_start_[r]] up to its
  // closing copy at ring_start_[r + 1] - 1; ring_of_ gives the ring of a flat index without a
  // search in the queries. Degenerate edges (a == b) are in no cell or row list.
  std::vector<Vec2> points_;
  std::vector<std::uint32_t> ring_of_;
  std::vector<std::uint32_t> ring_start_{0};
  mutable std::vector<double> ring_arc_;  // parallel to points_; made by the first ring_arc call
  mutable std::once_flag arcs_once_;
  std::vector<int> ring_region_;
  std::vector<bool> ring_is_outer_;
  bool has_edges_ = false;
  double x0_ = 0, y0_ = 0, x1_ = 0, y1_ = 0, cell_ = 1;
  double box_scale_ = 0;  // the largest coordinate or extent of the box: rounding_slack's scale
  long nx_ = 0, ny_ = 0;
  // Edges by flat index, each list in edge order (ring order, then point order).
  std::vector<std::uint32_t> cell_start_, cell_edges_;  // per cell (row-major): edges whose path visits it
  std::vector<std::uint32_t> row_start_, row_edges_;    // per row: edges whose y-range reaches it
};

// Whether `outer` (indexed by outer_index, built from it) holds `inner` with no point of their
// boundaries in common, decided exactly: then inner - outer is empty. False when either set is
// empty, when the boundaries meet anywhere (even where outer would still cover: undecided), or
// when inner reaches outside. One pass over inner's edges against the index.
bool covers_apart(const BoundaryIndex& outer_index, const std::vector<polygon::Region>& outer,
                  const std::vector<polygon::Region>& inner);

// What covers_apart measures of `inner` alone, made once where one inner set is tested against
// many outer ones (a layer's inner area against every layer of its skin context).
struct InnerRuns {
  static constexpr std::size_t kRun = 8;  // edges per run
  struct Run {
    Vec2 lo, hi;                        // the box of the run's edges
    const std::vector<Vec2>* ring;      // in inner
    std::uint32_t first = 0, last = 0;  // edges first .. last - 1 of the ring
  };
  Vec2 lo{}, hi{};  // the box of inner's outer rings
  std::vector<Run> runs;
};
// `inner`'s runs; it must outlive them (they point into its rings).
InnerRuns inner_runs(const std::vector<polygon::Region>& inner);
// The same answer as covers_apart(outer_index, outer, inner), with `runs` = inner_runs(inner).
bool covers_apart(const BoundaryIndex& outer_index, const std::vector<polygon::Region>& outer,
                  const std::vector<polygon::Region>& inner, const InnerRuns& runs);

}  // namespace hatch3d::toolpath::geometry
