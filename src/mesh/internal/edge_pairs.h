// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/mesh: the edges of a triangle soup as pairs of face corners, found by
// sorting (no hash map): the halfedge of corner k runs from corner k to corner k + 1.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace hatch3d::mesh::detail {

struct EdgeUse {
  std::uint64_t key;     // min << 33 | max << 1 | (from > to): uses of one edge sort together
  std::uint32_t corner;  // 3 * triangle + corner index of the edge's start
  bool operator<(const EdgeUse& o) const { return key < o.key || (key == o.key && corner < o.corner); }
  std::uint32_t from() const { return reversed() ? high() : low(); }
  std::uint32_t to() const { return reversed() ? low() : high(); }
  std::uint32_t low() const { return static_cast<std::uint32_t>(key >> 33); }
  std::uint32_t high() const { return static_cast<std::uint32_t>((key >> 1) & 0xFFFFFFFFull); }
  bool reversed() const { return (key & 1) != 0; }
  bool same_edge(const EdgeUse& o) const { return (key >> 1) == (o.key >> 1); }
};

// Input: triangles (vertex indices; fewer than 2^32 / 3 of them).
// Output: all 3n corner edges, sorted by key and then corner, so that the uses of one
// undirected edge are adjacent, the forward (low -> high) uses first. On every core (a bucket
// sort by the lower vertex); the order is the same on any number of threads.
std::vector<EdgeUse> sorted_edge_uses(const std::vector<std::array<std::uint32_t, 3>>& triangles);

// The corners of every vertex (the halfedges leaving it), sorted by the vertex they run to:
// the other end of an edge is found by a binary search in that vertex's few corners.
struct VertexCorners {
  std::vector<std::uint32_t> begin;  // vertex v's corners are entries [begin[v], begin[v + 1])
  std::vector<std::uint64_t> entry;  // to << 32 | corner, increasing within each vertex
  std::uint32_t to(std::size_t i) const { return static_cast<std::uint32_t>(entry[i] >> 32); }
  std::uint32_t corner(std::size_t i) const { return static_cast<std::uint32_t>(entry[i]); }
  std::size_t vertex_count() const { return begin.size() - 1; }
};

// Input: triangles (vertex indices; fewer than 2^32 / 3 of them). Output: their VertexCorners
// for vertices 0 .. the highest index. On every core (a bucket sort by vertex); the same on
// any number of threads.
VertexCorners vertex_corners(const std::vector<std::array<std::uint32_t, 3>>& triangles);

// Input: the VertexCorners of a soup of n triangles. Output: `opposite` (3n corners) pairs the
// two corners of every edge used once in each direction; kBorder for an edge used once.
// Returns false, with `opposite` incomplete, if some edge is used twice in one direction (and
// so by three or more faces, or twice the same way). On every core; the pairing does not
// depend on the threads (each corner is written by the task of its own vertex).
bool pair_opposite_corners(const VertexCorners& corners, std::vector<std::uint32_t>& opposite);

}  // namespace hatch3d::mesh::detail
