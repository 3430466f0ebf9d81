# assimp (with draco and minizip, which it links) in a plugin of its own, as OpenImageIO is kept
# in src/texture: loaded by the first file that neither of our readers (OBJ, OFF) takes; mapped
# at start-up they made every run's resident set 10.4 MB instead of 6.8. The few helpers the
# importer calls are compiled into it, so that it links no stage library; of the mesh and core
# stages it takes only their headers.
add_library(hatch3d_assimp MODULE assimp_plugin.cpp import_assimp.cpp read_gltf1_nodes.cpp triangulate_polygon.cpp
  resolve_texture_path.cpp ../core/advise_huge_pages.cpp internal/assimp_plugin_abi.h)
set_target_properties(hatch3d_assimp PROPERTIES PREFIX "" OUTPUT_NAME hatch3d_assimp
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/hatch3d CXX_VISIBILITY_PRESET hidden)
target_include_directories(hatch3d_assimp PRIVATE $<TARGET_PROPERTY:hatch3d_mesh,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:hatch3d_core,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(hatch3d_assimp PRIVATE assimp::assimp nlohmann_json::nlohmann_json hatch3d_warnings)

add_library(hatch3d_mesh STATIC
  load_mesh.cpp
  import_obj.cpp
  import_assimp_plugin.cpp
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
  use_texture.cpp
  move_on_plate.cpp
  merge_meshes.cpp
  placement_text.cpp
  internal/assimp_plugin_abi.h)
hatch3d_public_headers(hatch3d_mesh mesh mesh.h)
include(CGAL_TBB_support)
target_link_libraries(hatch3d_mesh
  PUBLIC hatch3d_core CGAL::CGAL
  PRIVATE tinyobjloader::tinyobjloader_double CGAL::TBB_support hatch3d_warnings)
target_compile_definitions(hatch3d_mesh PRIVATE HATCH3D_ASSIMP_PLUGIN_PATH="$<TARGET_FILE:hatch3d_assimp>")
add_dependencies(hatch3d_mesh hatch3d_assimp)
