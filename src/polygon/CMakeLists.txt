# The one translation unit with CGAL's Arrangement_2 over Epeck: slow to compile, so alone.
add_library(hatch3d_polygon STATIC resolve_positive_winding.cpp)
target_link_libraries(hatch3d_polygon PUBLIC hatch3d_core PRIVATE CGAL::CGAL hatch3d_warnings)
