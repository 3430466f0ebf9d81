// SPDX-License-Identifier: GPL-3.0-or-later
// The one translation unit of src/mesh that instantiates CGAL's Polygon_mesh_processing.
// Orientation is decided by CGAL on the soup and, for nested closed objects, on a Surface_mesh
// of them; the decision is then applied to our per-corner arrays, so UVs always stay with their
// corners. Borders and objects come from the corner adjacency itself.
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include "core/error.h"
#include "internal/import.h"
#include "internal/surface_mesh.h"
#include "internal/topology.h"

namespace hatch3d::mesh::detail {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Face = SurfaceMesh::Face_index;
using Halfedge = SurfaceMesh::Halfedge_index;

struct OrientationVisitor : PMP::Default_orientation_visitor {
  std::set<std::pair<std::size_t, std::size_t>>* non_manifold_edges = nullptr;
  std::set<std::size_t>* non_manifold_vertices = nullptr;
  std::map<std::size_t, std::size_t>* copy_of = nullptr;
  void non_manifold_edge(std::size_t a, std::size_t b, std::size_t) {
    non_manifold_edges->insert({std::min(a, b), std::max(a, b)});
  }
  void non_manifold_vertex(std::size_t v, std::size_t) { non_manifold_vertices->insert(v); }
  void duplicated_vertex(std::size_t original, std::size_t copy) { (*copy_of)[copy] = original; }
};

// Sum of signed tetrahedra volumes per component (coordinates are centred near the origin).
std::vector<double> signed_volumes(const TexturedMesh& mesh, const std::vector<std::uint32_t>& component,
                                   std::size_t components) {
  std::vector<double> volume(components, 0.0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3& a = mesh.positions[mesh.triangles[t][0]];
    const Vec3& b = mesh.positions[mesh.triangles[t][1]];
    const Vec3& c = mesh.positions[mesh.triangles[t][2]];
    volume[component[t]] += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                             a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
  }
  return volume;
}

void flip_triangle(TexturedMesh& mesh, std::size_t t) {
  std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
  std::swap(mesh.corner_uv[t][1], mesh.corner_uv[t][2]);
}

}  // namespace

void orient_soup(TexturedMesh& mesh) {
  MeshReport& r = mesh.report;
  mesh.opposite_corner.clear();
  if (is_oriented_manifold(mesh, &mesh.opposite_corner)) {  // its pairing spares check_and_repair a second sort
    r.non_manifold_edges = r.non_manifold_vertices = 0;
    return;
  }
  std::vector<Kernel::Point_3> points;
  points.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions) points.emplace_back(p[0], p[1], p[2]);
  std::vector<std::array<std::size_t, 3>> polygons(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    polygons[t] = {mesh.triangles[t][0], mesh.triangles[t][1], mesh.triangles[t][2]};
  }
  std::set<std::pair<std::size_t, std::size_t>> nm_edges;
  std::set<std::size_t> nm_vertices;
  std::map<std::size_t, std::size_t> copy_of;
  OrientationVisitor visitor;
  visitor.non_manifold_edges = &nm_edges;
  visitor.non_manifold_vertices = &nm_vertices;
  visitor.copy_of = &copy_of;
  PMP::orient_polygon_soup(points, polygons, CGAL::parameters::visitor(visitor));
  r.non_manifold_edges = nm_edges.size();
  r.non_manifold_vertices = nm_vertices.size();

  const std::size_t original_count = mesh.positions.size();
  auto original_of = [&copy_of, original_count](std::size_t v) {
    while (v >= original_count) v = copy_of.at(v);
    return v;
  };
  for (std::size_t v = original_count; v < points.size(); ++v) {
    mesh.positions.push_back(mesh.positions[original_of(v)]);
    if (!mesh.vertex_colors.empty()) mesh.vertex_colors.push_back(mesh.vertex_colors[original_of(v)]);
  }
  std::size_t reversed = 0;
  for (std::size_t t = 0; t < polygons.size(); ++t) {
    const auto old = mesh.triangles[t];
    const auto old_uv = mesh.corner_uv[t];
    std::array<std::uint32_t, 3> now{};
    std::array<Vec2, 3> uv{};
    for (int c = 0; c < 3; ++c) {
      now[c] = static_cast<std::uint32_t>(polygons[t][c]);
      const std::size_t o = original_of(polygons[t][c]);
      const int k = o == old[0] ? 0 : (o == old[1] ? 1 : 2);
      uv[c] = old_uv[k];
    }
    const std::size_t o0 = original_of(now[0]), o1 = original_of(now[1]);
    const bool same = (o0 == old[0] && o1 == old[1]) || (o0 == old[1] && o1 == old[2]) || (o0 == old[2] && o1 == old[0]);
    if (!same) ++reversed;
    mesh.triangles[t] = now;
    mesh.corner_uv[t] = uv;
  }
  if (points.size() > original_count) {
    r.repairs.push_back("split " + std::to_string(nm_vertices.size()) + " non-manifold vertices into " +
                        std::to_string(points.size() - original_count) + " copies so that every edge has at most two faces");
  }
  if (reversed > 0) {
    r.repairs.push_back("reversed " + std::to_string(reversed) + " triangles to orient their neighbourhoods consistently");
  }
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
    throw InputError(mesh.source_path, "the faces cannot be made into a polygon mesh");
  }
}

namespace {

// Which triangles CGAL's nesting-aware orientation reverses, on the closed objects alone (the
// only ones that bound a volume): an inner shell of a hollow part faces inward, others outward.
std::vector<std::uint8_t> nesting_flips(const TexturedMesh& mesh, const std::vector<std::uint32_t>& component,
                                        const std::vector<std::uint8_t>& component_open) {
  TexturedMesh closed;
  std::vector<std::size_t> original;
  // Only the vertices of closed objects: CGAL's volume classification expects no isolated ones.
  std::vector<std::uint32_t> index(mesh.positions.size(), UINT32_MAX);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (component_open[component[t]]) continue;
    original.push_back(t);
    std::array<std::uint32_t, 3> v{};
    for (int c = 0; c < 3; ++c) {
      std::uint32_t& i = index[mesh.triangles[t][c]];
      if (i == UINT32_MAX) {
        i = static_cast<std::uint32_t>(closed.positions.size());
        closed.positions.push_back(mesh.positions[mesh.triangles[t][c]]);
      }
      v[c] = i;
    }
    closed.triangles.push_back(v);
    closed.corner_uv.push_back({});
    closed.has_uv.push_back(0);
    closed.triangle_material.push_back(-1);
  }
  SurfaceMesh sm = build_surface_mesh(closed);
  SurfaceMesh oriented = sm;
  PMP::orient_to_bound_a_volume(oriented);
  std::vector<std::uint8_t> flip(mesh.triangles.size(), 0);
  for (Face f : sm.faces()) {
    // Same face index and corners: reversed if the corner after target(h) differs.
    const Halfedge h = sm.halfedge(f);
    const auto a = sm.target(h), b = sm.target(sm.next(h));
    Halfedge k = oriented.halfedge(f);
    while (oriented.target(k) != a) k = oriented.next(k);
    flip[original[f]] = oriented.target(oriented.next(k)) != b ? 1 : 0;
  }
  return flip;
}

}  // namespace

void check_and_repair(TexturedMesh& mesh, const LoadOptions& options) {
  MeshReport& r = mesh.report;
  StepTimer timer(r, options.progress);
  if (mesh.opposite_corner.empty()) mesh.opposite_corner = opposite_corners(mesh);
  Topology topo = topology(mesh);
  timer.mark("components", options.check_self_intersections ? "self-intersections" : "orienting", 0.70);
  r.border_edges = topo.border_halfedges;
  r.borders = topo.border_cycles;
  r.closed = topo.border_halfedges == 0;
  r.manifold = r.non_manifold_edges == 0 && r.non_manifold_vertices == 0;
  const std::size_t components = topo.components;
  const std::vector<std::uint32_t>& component = topo.component;
  const std::vector<std::uint8_t>& component_open = topo.component_open;
  r.objects = components;
  r.closed_objects = static_cast<std::size_t>(std::count(component_open.begin(), component_open.end(), 0));

  if (options.check_self_intersections) {
    const SurfaceMesh sm = build_surface_mesh(mesh);
    std::vector<std::pair<Face, Face>> pairs;
    PMP::self_intersections<CGAL::Parallel_if_available_tag>(sm.faces(), sm, std::back_inserter(pairs));
    r.self_intersecting_pairs = pairs.size();
    r.self_intersecting = !pairs.empty();
    timer.mark("self-intersections", "orienting", 0.95);
  }

  // Orientation: a closed object is outward when it bounds its volume positively. With two or
  // more closed objects nesting matters (a cavity's shell faces inward): CGAL decides it.
  std::vector<double> volume = signed_volumes(mesh, component, components);
  std::vector<std::uint8_t> flip(mesh.triangles.size(), 0);
  if (r.closed_objects >= 2) {
    flip = nesting_flips(mesh, component, component_open);
  } else {
    for (std::size_t t = 0; t < flip.size(); ++t) flip[t] = !component_open[component[t]] && volume[component[t]] < 0 ? 1 : 0;
  }
  const std::size_t to_flip = static_cast<std::size_t>(std::count(flip.begin(), flip.end(), 1));
  std::set<std::size_t> flipped_objects;
  for (std::size_t t = 0; t < flip.size(); ++t)
    if (flip[t]) flipped_objects.insert(component[t]);
  if (to_flip > 0 && options.repair) {
    for (std::size_t t = 0; t < flip.size(); ++t)
      if (flip[t]) flip_triangle(mesh, t);
    r.repairs.push_back("reversed " + std::to_string(to_flip) + " triangles of " + std::to_string(flipped_objects.size()) +
                        " inside-out objects so that they face outward");
    volume = signed_volumes(mesh, component, components);
    mesh.opposite_corner = opposite_corners(mesh);  // a flip renames the triangle's corners
  }
  timer.mark("orientation", "done", 1.0);
  r.outward = r.closed_objects > 0 && (to_flip == 0 || options.repair);
  if (r.closed) {
    double total = 0;
    for (double v : volume) total += v;
    r.volume_mm3 = total;
  } else {
    r.volume_mm3.reset();
  }
}

}  // namespace hatch3d::mesh::detail
