add_library(hatch3d_slice STATIC settings_table.cpp slice_mesh.cpp floating_chains.cpp layer_planes.cpp)
hatch3d_public_headers(hatch3d_slice slice slice.h)
include(CGAL_TBB_support)
target_link_libraries(hatch3d_slice
  PUBLIC hatch3d_mesh hatch3d_core
  PRIVATE hatch3d_polygon
  PRIVATE CGAL::CGAL TBB::tbb hatch3d_warnings)
