add_library(hatch3d_core STATIC advise_huge_pages.cpp atomic_file.cpp colour.cpp json_file.cpp plugin.cpp populate_pages.cpp
  setting_table.cpp)
hatch3d_public_headers(hatch3d_core core arithmetic.h atomic_file.h colour.h error.h json_file.h huge_pages.h plugin.h progress.h setting_table.h wait_on_unwind.h)
target_link_libraries(hatch3d_core PUBLIC nlohmann_json::nlohmann_json PRIVATE hatch3d_warnings)
target_link_libraries(hatch3d_core PRIVATE ${CMAKE_DL_LIBS} TBB::tbb)

# The executables' operator new (large blocks on huge pages, see large_blocks_new.cpp): an object
# library, so that every program linking it gets it whatever the link order.
add_library(hatch3d_large_blocks OBJECT large_blocks_new.cpp)
target_link_libraries(hatch3d_large_blocks PRIVATE hatch3d_core hatch3d_warnings)
