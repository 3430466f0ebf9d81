add_library(hatch3d_hatch STATIC settings_table.cpp offsets.cpp displace_loop.cpp hatch_layers.cpp)
hatch3d_public_headers(hatch3d_hatch hatch hatch.h)
target_link_libraries(hatch3d_hatch
  PUBLIC hatch3d_slice hatch3d_polygon hatch3d_core
  PRIVATE TBB::tbb hatch3d_warnings)
