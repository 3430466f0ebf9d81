// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 1, textured mesh input: load a mesh file into one welded, triangulated, validated
// TexturedMesh in millimetres, standing on the build plate.
//
// Input: a file path (OBJ+MTL, glTF 2.0 .gltf/.glb, PLY, STL, 3MF, OFF and whatever else
// assimp reads; assimp is in a plugin, hatch3d_assimp.so, loaded on first use) and LoadOptions.
// Output: TexturedMesh (plain arrays, no CGAL types) plus a MeshReport. Throws
// hatch3d::InputError for files that cannot be used.
//
// The CGAL Surface_mesh view of the same data (halfedge UVs, face materials) is built by
// mesh/surface_mesh.h for the stages that walk the surface.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "core/progress.h"

namespace hatch3d::mesh {

using Vec2 = std::array<double, 2>;
using Vec3 = std::array<double, 3>;
using Rgba = std::array<double, 4>;  // 0..1 components, sRGB-encoded (as in images), alpha linear

// An image a material refers to: a file on disk, or bytes embedded in the mesh file (.glb).
struct TextureRef {
  std::string name;                  // as written in the file (for messages)
  std::string path;                  // resolved path on disk; empty if embedded
  std::vector<unsigned char> bytes;  // encoded image (PNG, JPEG...) when embedded
  std::string format_hint;           // e.g. "png", "jpg" for embedded data; may be empty
  bool exists = false;               // the file was found (or the bytes are present)
};

struct Material {
  std::string name;
  Rgba base_color{1.0, 1.0, 1.0, 1.0};    // OBJ Kd, glTF baseColorFactor, assimp diffuse
  int texture = -1;                       // index into TexturedMesh::textures, -1 if none
  // Multiplies the texture's colours: glTF's baseColorFactor does, by the spec. OBJ's Kd
  // does not here: exporters write Kd 0.8 beside map_Kd, which would darken every texel.
  Rgba texture_tint{1.0, 1.0, 1.0, 1.0};
};

enum class Unit { automatic, mm, cm, m, in };
// The file's axis that points up; it is turned to +Z (a proper rotation: faces keep their sides).
enum class UpAxis { automatic, x, neg_x, y, neg_y, z, neg_z };

struct LoadOptions {
  Unit unit = Unit::automatic;  // automatic: metres for glTF (the spec says so), else mm
  double scale = 1.0;           // applied after the unit conversion
  UpAxis up = UpAxis::automatic;  // automatic: Y for glTF, COLLADA, AC3D (their specs say so), else Z
  // Then turned about the model's centre by rotate_deg[0] about X, then [1] about Y, then [2]
  // about Z (degrees, right-handed; multiples of 90 exact).
  std::array<double, 3> rotate_deg{0, 0, 0};
  // Instead of `scale`: the factor that makes the longest side (fit_mm) or the height (height_mm)
  // that many mm, after the turns; 0: not used. At most one of scale != 1, fit_mm, height_mm.
  double fit_mm = 0, height_mm = 0;
  bool place_on_plate = true;   // translate so that min z = 0
  bool center = true;           // translate so that the bounding box is centred on x = y = 0
  bool repair = true;           // remove degenerate and duplicate faces, orient outward
  bool check_self_intersections = true;  // costs O(n log n) box intersection; off for speed
  // An image for the faces with UVs and no texture (use_texture, blamed on "--texture"); empty: none.
  std::string texture;
  // Last, the whole mesh moved by this in x and y (move_on_plate): its place when several models
  // share the plate.
  Vec2 plate_offset_mm{0, 0};
  ProgressCallback progress;             // told the step names as loading proceeds
};

// What the validation found, after repairs (counts refer to the mesh as returned).
struct MeshReport {
  std::string format;          // "obj", "gltf", "glb", "ply", "stl", ... (from the importer)
  std::size_t file_vertices = 0;   // vertex records in the file (before welding)
  std::size_t file_faces = 0;      // face records in the file (polygons, before triangulation)
  std::size_t file_triangles = 0;  // triangles after triangulating the file's polygons
  Unit unit = Unit::mm;            // the unit the file was read in
  UpAxis up = UpAxis::z;           // the file's up axis (turned to Z)
  std::array<double, 3> rotate_deg{0, 0, 0};  // then the turns about X, Y, Z
  double scale_to_mm = 1.0;        // factor applied to the file's coordinates (unit, and scale, fit or height)
  Vec3 translation_mm{};           // then added to place the model (centre, plate)
  std::size_t triangles_removed = 0;  // by repairs (degenerate, duplicate, needle)
  std::size_t triangles_added = 0;    // by repairs (needle neighbours split in two)
  std::size_t parts = 0;           // meshes/shapes the file declares (OBJ groups, glTF primitives)
  std::size_t objects = 0;         // connected components of the welded surface
  std::size_t closed_objects = 0;
  std::size_t border_edges = 0;    // edges with one face
  std::size_t borders = 0;         // closed border cycles (holes)
  std::size_t non_manifold_edges = 0;     // edges with three or more faces (in the welded soup)
  std::size_t non_manifold_vertices = 0;  // vertices whose faces do not form one fan
  std::size_t degenerate_faces = 0;       // zero-area triangles (exactly collinear corners)
  std::optional<bool> self_intersecting;  // empty when not checked
  std::size_t self_intersecting_pairs = 0;
  bool closed = false;                // every edge has two faces
  bool manifold = false;              // no non-manifold edge or vertex
  bool outward = false;               // every closed object bounds its volume positively
  std::optional<double> volume_mm3;   // empty when some object is open
  std::array<Vec3, 2> bbox_mm{};      // min, max after units and placement
  std::vector<std::pair<std::string, double>> timings_s;  // wall seconds per loading step
  std::vector<std::string> repairs;   // what was changed, one sentence each
  std::vector<std::string> warnings;  // what was odd but usable
};

// A welded, triangulated surface. Vertex i is positions[i]; triangle t has corners
// triangles[t][0..2] (counter-clockwise seen from outside after orientation). Per-corner data
// (UVs) are stored per triangle corner, so UV seams do not split vertices.
struct TexturedMesh {
  std::string source_path;
  std::vector<Vec3> positions;                       // mm
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::array<Vec2, 3>> corner_uv;        // one per triangle; meaningful if has_uv
  std::vector<std::uint8_t> has_uv;                  // per triangle: 1 if the file gave UVs
  std::vector<std::int32_t> triangle_material;       // per triangle: index into materials, -1 none
  std::vector<std::int32_t> triangle_part;           // per triangle: the file's part it came from
  // Adjacency: corner k = 3t + c names the edge (halfedge) from corner c to corner c + 1 of
  // triangle t; opposite_corner[k] is the corner naming the same edge in the neighbouring
  // triangle (run the other way), kBorder on a border. Filled by load_mesh.
  std::vector<std::uint32_t> opposite_corner;
  std::vector<Rgba> vertex_colors;                   // per vertex, empty if the file has none;
                                                     // NaN for vertices of parts without any
  std::vector<Material> materials;
  std::vector<TextureRef> textures;
  MeshReport report;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
  std::size_t uv_triangle_count() const;
};

constexpr std::uint32_t kBorder = 0xFFFFFFFFu;

// The opposite_corner array of a mesh whose triangles form a valid polygon mesh (as load_mesh
// returns them). Throws std::logic_error if an edge is used twice in one direction.
std::vector<std::uint32_t> opposite_corners(const TexturedMesh& mesh);

// Loads, welds, triangulates, places and validates `path`. Throws InputError.
TexturedMesh load_mesh(const std::string& path, const LoadOptions& options = {});

// Whether load_mesh reads files with this extension (with or without its dot, in any case):
// "obj" and "off" by our own readers, every other as assimp's importers claim it ("stl", "ply",
// "glb", "dae", ...; asked through the plugin hatch3d_assimp.so, loaded by the first question).
// False for an empty extension, and for all but obj and off when the plugin cannot be loaded
// (load_mesh then refuses those files too).
bool reads_extension(const std::string& extension);

// Gives every face that has UVs but no textured material the image at `image_path` (a new
// material, white, with that texture); returns how many faces. Throws InputError(origin, reason)
// when the file is missing or the mesh has no UVs.
std::size_t use_texture(TexturedMesh& mesh, const std::string& image_path, const std::string& origin);

// Moves every vertex by (offset, 0), and the report's box and translation with it.
void move_on_plate(TexturedMesh& mesh, const Vec2& offset);

// Several meshes as one, in order: each part's vertices, triangles (indices renumbered), UVs,
// materials and textures, its file parts numbered after the parts before it; vertex colours NaN
// for a part without any when another has them. The report sums the counts and joins the boxes;
// each part's warnings, repairs and timings stay in its own report (the merged one has none),
// and the merged mesh's source_path joins the parts' with " + ".
TexturedMesh merge_meshes(std::vector<TexturedMesh> parts);

// What shapes a loaded mesh, as one line of text that parse_placement reads back to the same
// options (each number the shortest text that reads back to it, so the mesh comes out bit for
// bit the same):
// "unit=auto up=auto rotate=0,0,0 scale=1 fit=0 height=0 center=1 plate=1 repair=1 at=0,0
// texture=PATH" (the texture last: the rest of the line; empty: none). The G-code records it,
// so that preview reloads the mesh as slice placed it.
std::string placement_text(const LoadOptions& options);
// Fills those fields of `options` from such a line; throws InputError(where, reason).
void parse_placement(const std::string& text, LoadOptions& options, const std::string& where);

// Parses "mm", "cm", "m", "in", "auto" / "y", "z", "auto"; throws InputError(setting, reason).
Unit parse_unit(const std::string& text);
UpAxis parse_up_axis(const std::string& text);
const char* to_string(Unit unit);
const char* to_string(UpAxis up);

}  // namespace hatch3d::mesh
