# The geometry kernel (exact predicates, winding, location, nesting), region arithmetic and
# constant offsets, the exact positive-winding resolution (box filter, exact predicates, a
# planar graph of the rings that meet: no Arrangement_2) and an exact boundary check. CGAL
# stays inside these translation units: polygon.h has none of it.
add_library(hatch3d_polygon STATIC kernel.cpp regions.cpp resolve_positive_winding.cpp boundary_problem.cpp)
hatch3d_public_headers(hatch3d_polygon polygon polygon.h)
target_link_libraries(hatch3d_polygon PUBLIC hatch3d_core PRIVATE CGAL::CGAL hatch3d_warnings)
