// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 3, slicing: the closed outlines of every layer, each point knowing the mesh edge it
// lies on and each segment the face it lies in, with that face's UVs and normal.
//
// Input: a TexturedMesh from load_mesh (welded, oriented, a valid polygon mesh) and
// SliceOptions. Output: a LayerStack of plain values; hatching and toolpaths never look at the mesh
// again (skins read the texture through texture::VerticalProbe).
// Exact where topology is decided: a vertex is above a plane when z >= plane (a comparison of
// doubles, an infinitesimal downward shift of the plane), so every crossing lies inside an
// edge or at a vertex on the plane, and loops are chained by mesh adjacency, never by
// snapping endpoints. Coordinates of crossing points are computed once per edge, in double.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/arithmetic.h"
#include "core/progress.h"
#include "core/setting_table.h"
#include "mesh/mesh.h"

namespace hatch3d::slice {

using Vec2 = std::array<double, 2>;
using Vec3 = std::array<double, 3>;

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

struct SliceOptions {
  double first_layer_height = 0.1;  // mm, the first layer's top above the plate
  double layer_height = 0.1;        // mm, every later layer
  double plane_position = 0.5;      // where each layer's plane lies: 0 its bottom, 1 its top
  double max_gap_mm = 0.5;          // open outlines whose ends lie closer are joined
  // exact: the face walk above; floating_point: the studies' baseline, each triangle cut on its
  // own with a tolerance, segments joined by their ends' proximity, every layer's outlines then
  // resolved by the floating-point resolution (core/arithmetic.h).
  Arithmetic arithmetic = Arithmetic::exact;
  ProgressCallback progress;
};

// Where a slicing plane crosses the mesh: on the edge of `halfedge`, the corner 3t + c that
// names triangle t's edge from its corner c to corner c + 1 (see TexturedMesh::opposite_corner),
// at parameter t from that edge's start to its end. With `vertex` set the mesh vertex itself
// lies on the plane (t is then 0 or 1). Where outlines of overlapping shells cross (after their
// positive-winding union) a point lies inside a face, on no edge: halfedge is kNone.
struct OutlinePoint {
  Vec2 xy{};
  std::uint32_t halfedge = kNone;
  double t = 0;
  std::uint32_t vertex = kNone;
};

// The piece of outline from point i to point i + 1 (of a closed loop: i + 1 modulo its size).
struct OutlineSegment {
  std::uint32_t triangle = kNone;  // TexturedMesh triangle; kNone for a segment that closes a gap
  Vec2 uv_begin{}, uv_end{};       // UVs at both ends, interpolated in that triangle
  Vec3 normal{};                   // the triangle's unit normal (outward)
  bool has_uv = false;
};

// A closed outline with its provenance. Not the geometry kernel's plain ring (polygon.h):
// each point names the mesh edge and parameter it lies at, each segment its face, UVs and
// normal, which the hatch stage reads; the kernel gets a loop's points as a plain ring.
struct Loop {
  std::vector<OutlinePoint> points;
  std::vector<OutlineSegment> segments;  // as many as points
  double area = 0;                       // signed: counter-clockwise (outer) positive
  bool closed_gap = false;               // an open mesh's ends joined across a small gap
};

// An outer loop (counter-clockwise) with the holes (clockwise) directly inside it. A layer's
// loops are the boundary of the region where the winding number of the sliced outlines is
// positive: overlapping shells and self-intersecting meshes give one clean region.
struct Polygon {
  std::size_t outer = 0;           // index into Layer::loops
  std::vector<std::size_t> holes;  // indices into Layer::loops
};

struct OpenOutline {
  std::size_t points = 0;
  double gap_mm = 0;  // distance between its two ends
};

struct Layer {
  std::size_t index = 0;
  double z_bottom = 0, z_top = 0, z = 0;  // the layer's extent and its slicing plane
  std::vector<Loop> loops;
  std::vector<Polygon> polygons;
  std::vector<OpenOutline> skipped;  // open outlines that could not be closed
  bool resolved = false;             // outlines crossed: replaced by their positive-winding union
};

// An open outline left out of a layer (its ends further apart than max_gap).
struct SkippedOutline {
  std::size_t layer = 0;
  double z = 0;
  std::size_t points = 0;
  double gap_mm = 0;
};

struct SliceReport {
  std::size_t layers = 0;
  std::size_t loops = 0;
  std::size_t points = 0;
  std::size_t closed_gaps = 0;      // open outlines joined across a gap below max_gap_mm
  std::size_t skipped_open = 0;     // open outlines left out
  std::size_t vertices_on_planes = 0;  // crossings exactly at a mesh vertex
  std::size_t resolved_layers = 0;     // layers whose outlines crossed and were united
  std::vector<std::string> diagnostics;  // one line per skipped outline, the first 100
  std::vector<SkippedOutline> skipped;   // every skipped outline
  std::vector<std::pair<std::string, double>> timings_s;
};

// What a person needs to read of a report: one line per kind of problem, with its count, where
// and the worst case (the skipped outlines: how many, on how many layers, the widest gap);
// `report.skipped` keeps the whole list.
std::vector<std::string> warning_summary(const SliceReport& report);

struct LayerStack {
  std::vector<Layer> layers;
  SliceReport report;
};

// Slices the mesh into layers from z = 0 up to its top. Throws InputError("--layer-height", ...)
// and the like for absurd options.
LayerStack slice_mesh(const mesh::TexturedMesh& mesh, const SliceOptions& options = {});

// Slices a range of layers at a time, for pipelines that keep only a window of layers in memory.
// The constructor does what all ranges share (planes, face normals, the faces of each layer) and
// throws InputError for absurd options; slice(begin, end) gives layers [begin, end), the same as
// slice_mesh's, in parallel. Keeps a reference to `mesh`, which must outlive it.
class Slicer {
 public:
  Slicer(const mesh::TexturedMesh& mesh, const SliceOptions& options);
  ~Slicer();
  Slicer(const Slicer&) = delete;
  Slicer& operator=(const Slicer&) = delete;
  std::size_t layer_count() const;
  const std::vector<Layer>& planes() const;  // every layer's index and extent, without outlines
  std::vector<Layer> slice(std::size_t begin, std::size_t end) const;
  const std::vector<std::pair<std::string, double>>& timings_s() const;  // of the shared steps

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Adds a sliced layer's counts and diagnostics to a report.
void add_to_report(const Layer& layer, SliceReport& report);

// The layers' planes and extents for a mesh top at `z_max` (the same rule slice_mesh uses).
std::vector<Layer> layer_planes(double z_max, const SliceOptions& options);

// The slicing settings, declared once (settings_table.cpp): keys, ranges, meanings.
const settings::Table<SliceOptions>& settings_table();

}  // namespace hatch3d::slice
