// SPDX-License-Identifier: GPL-3.0-or-later
// The CGAL view of a TexturedMesh, for the stages that walk the surface (slice) and for
// validation. Include only from implementation files: it pulls in CGAL's templates.
//
// Input: a TexturedMesh as returned by load_mesh (a valid polygon mesh: load_mesh guarantees it).
// Output: a Surface_mesh with vertex i = positions[i] and face t = triangles[t], and properties
//   "h:uv"       Vec2 per halfedge: the UV of target(h) in face(h) (per corner, so seams stay)
//   "f:material" std::int32_t per face, "f:has_uv" std::uint8_t per face
//   "v:color"    Rgba per vertex, only when the mesh has vertex colours.
#pragma once
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "mesh/mesh.h"

namespace hatch3d::mesh {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

// Throws std::logic_error if the triangles are not a valid polygon mesh (not from load_mesh).
SurfaceMesh build_surface_mesh(const TexturedMesh& mesh);

}  // namespace hatch3d::mesh
