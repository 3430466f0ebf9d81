add_library(hatch3d_toolpath STATIC settings_table.cpp toolpath.cpp plan_toolpaths.cpp skin_areas.cpp clip_lines.cpp
  connect_lines.cpp order_paths.cpp crosses_boundary.cpp ooze_shield.cpp simplify_path.cpp
  geometry_boundary_index.cpp geometry_comb.cpp geometry_covers.cpp)
hatch3d_public_headers(hatch3d_toolpath toolpath toolpath.h)
target_link_libraries(hatch3d_toolpath
  PUBLIC hatch3d_hatch hatch3d_polygon hatch3d_core
  PRIVATE CGAL::CGAL TBB::tbb hatch3d_warnings)
