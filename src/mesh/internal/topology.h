// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/mesh: the borders and connected components of a polygon mesh, for
// check_and_repair.
#pragma once
#include <cstdint>
#include <vector>

#include "mesh/mesh.h"

namespace hatch3d::mesh::detail {

struct Topology {
  std::size_t border_halfedges = 0, border_cycles = 0, components = 0;
  std::vector<std::uint32_t> component;       // per triangle, numbered in the order of their lowest triangles
  std::vector<std::uint8_t> component_open;   // per component: it has a border
};

// Input: a polygon mesh with its opposite_corner filled (at most one border fan per vertex,
// as orient_soup and remove_collinear_triangles leave it). Output: its Topology; the same on
// any number of threads. Throws std::logic_error if a vertex has two border fans or a border
// does not close.
Topology topology(const TexturedMesh& mesh);

}  // namespace hatch3d::mesh::detail
