// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/mesh: the importers and the steps of load_mesh. Each importer fills a
// TexturedMesh "soup": triangles in file order, positions as the file gives them (not yet
// welded, scaled or placed), per-corner UVs, materials and textures with resolved paths.
#pragma once
#include <array>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace hatch3d::mesh::detail {

// Records the wall time since the previous mark under a step's name in MeshReport::timings_s.
// With a progress callback, also says which step comes next and how far the job is.
class StepTimer {
 public:
  StepTimer(MeshReport& report, ProgressCallback progress = {})
      : report_(report), progress_(std::move(progress)), last_(std::chrono::steady_clock::now()) {}
  // `step` just ended; `next` starts, `fraction` of the whole being done.
  void mark(const char* step, const char* next = nullptr, double fraction = 0) {
    const auto now = std::chrono::steady_clock::now();
    report_.timings_s.emplace_back(step, std::chrono::duration<double>(now - last_).count());
    last_ = now;
    if (progress_ && next) progress_(next, fraction);
  }

 private:
  MeshReport& report_;
  ProgressCallback progress_;
  std::chrono::steady_clock::time_point last_;
};

// The file's own unit and up axis, when the format fixes them (glTF: metres, Y up).
struct FileConventions {
  Unit unit = Unit::mm;
  UpAxis up = UpAxis::z;
};

// OBJ through our own reader (chunks parsed in parallel, as one pass would read them), MTL
// through tinyobjloader (double precision, exact corner indices).
FileConventions import_obj(const std::string& path, TexturedMesh& out);
// OFF through our own reader (ASCII [ST][C][N]OFF: double coordinates, comments, vertex and face colours).
FileConventions import_off(const std::string& path, TexturedMesh& out);
// Everything else through assimp (glTF 2.0, PLY, STL, 3MF, COLLADA, ...). In hatch3d_mesh, a
// call into the plugin hatch3d_assimp.so (import_assimp_plugin.cpp), which holds the importer
// itself (import_assimp.cpp) and assimp; throws what the importer throws there.
FileConventions import_assimp(const std::string& path, TexturedMesh& out);

// A 4 x 4 matrix by rows, applied to column vectors (p' = M p), as assimp's aiMatrix4x4.
using Matrix4 = std::array<std::array<double, 4>, 4>;

// One aiNode of assimp 5.2's glTF 1.0 importer: the node's id (the aiNode's name), its number
// of children, and its local matrix as the spec composes it.
struct Gltf1Node {
  std::string id;
  std::size_t children = 0;
  Matrix4 local{};
};

// The nodes of a glTF 1.0 file (`binary`: a .glb) in the order assimp 5.2 makes aiNodes of them
// (depth first, parent first; a synthetic "ROOT" above several scene nodes), with their local
// matrices T·R·S per the spec (assimp composes R·S·T). Nothing when the file is not glTF 1.0 or
// its JSON does not parse. Throws InputError for malformed transforms or node references, cycles.
std::optional<std::vector<Gltf1Node>> read_gltf1_nodes(const std::string& path, bool binary);

// Appends the triangles of a polygon as corner positions 0..n-1: ear clipping in the plane its
// Newell normal faces most; a polygon that overlaps itself gets its remaining corners clipped
// in order; one with more than kMaxEarClippingCorners corners becomes a fan.
// Returns the number of triangles written (n - 2 for n >= 3).
constexpr std::size_t kMaxEarClippingCorners = 2000;
std::size_t triangulate_polygon(const std::vector<Vec3>& corners,
                                std::vector<std::array<std::uint32_t, 3>>& out);

// Finds a texture file named in a material: relative to `base_dir`, with backslashes read as
// separators, and case-insensitively when the exact name is absent. Empty if not found.
std::string resolve_texture_path(const std::string& base_dir, const std::string& name);

// Throws InputError when a coordinate is NaN or infinite (reports the first one).
void require_finite_positions(const TexturedMesh& mesh);

// Converts to mm, turns Y-up into Z-up, then centres and drops onto the plate as asked.
void place(TexturedMesh& mesh, const FileConventions& file, const LoadOptions& options);

// Exact welding: identical coordinates become one vertex; unreferenced vertices are dropped.
// Returns how many vertices were merged away.
std::size_t weld_exact(TexturedMesh& mesh);

// Keeps the triangles whose `keep` flag is set, with all their per-triangle data, in order;
// mesh.opposite_corner, which no longer fits them, is emptied.
void keep_triangles(TexturedMesh& mesh, const std::vector<std::uint8_t>& keep);

// Removes triangles with a repeated vertex, keeps one of identical triangles and removes
// both of each back-to-back pair (they cancel under the winding rule). Says what it did.
void remove_degenerate_and_duplicate_triangles(TexturedMesh& mesh, bool repair);

// Counts zero-area triangles with three distinct, exactly collinear corners and, if `repair`,
// removes them, splitting the neighbour across the long edge at the middle corner so the
// surface stays closed. Returns how many remain.
std::size_t remove_collinear_triangles(TexturedMesh& mesh, bool repair);

// True when every directed edge is used once, its reverse at most once, and the faces around
// each vertex form one fan: then the soup already is an oriented polygon mesh, and `pairing`
// (if given) receives its opposite corners, as opposite_corners gives them.
bool is_oriented_manifold(const TexturedMesh& mesh, std::vector<std::uint32_t>* pairing = nullptr);

// Makes the soup one consistently oriented polygon mesh (CGAL's orient_polygon_soup, unless
// is_oriented_manifold says it already is one); non-manifold vertices are split into copies.
// Counts non-manifold edges and vertices. Throws InputError if no mesh can be made. When the
// soup already was a mesh, mesh.opposite_corner is its pairing (else it is left empty).
void orient_soup(TexturedMesh& mesh);

// Checks the polygon mesh orient_soup made (borders, objects, self-intersections: a
// Surface_mesh is built only for that check; orientation, volume) and, if options.repair,
// repairs it: inside-out closed objects are turned outward. Fills mesh.report and
// mesh.opposite_corner (reusing the one orient_soup left, when there is one).
void check_and_repair(TexturedMesh& mesh, const LoadOptions& options);

}  // namespace hatch3d::mesh::detail
