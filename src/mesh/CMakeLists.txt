add_library(hatch3d_mesh STATIC
  load_mesh.cpp
  import_obj.cpp
  import_assimp.cpp
  read_gltf1_nodes.cpp
  import_off.cpp
  triangulate_polygon.cpp
  resolve_texture_path.cpp
  place.cpp
  weld_exact.cpp
  remove_degenerate_and_duplicate_triangles.cpp
  remove_collinear_triangles.cpp
  is_oriented_manifold.cpp
  check_and_repair.cpp
  topology.cpp
  build_surface_mesh.cpp
  opposite_corners.cpp
  sorted_edge_uses.cpp
  vertex_corners.cpp
  pair_opposite_corners.cpp
  advise_huge_pages.cpp
  use_texture.cpp
  move_on_plate.cpp
  merge_meshes.cpp
  placement_text.cpp)
hatch3d_public_headers(hatch3d_mesh mesh mesh.h)
include(CGAL_TBB_support)
target_link_libraries(hatch3d_mesh
  PUBLIC hatch3d_core CGAL::CGAL
  PRIVATE tinyobjloader::tinyobjloader_double assimp::assimp CGAL::TBB_support hatch3d_warnings)
