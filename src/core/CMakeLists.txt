add_library(hatch3d_core STATIC atomic_file.cpp colour.cpp setting_table.cpp setting_table.h)
target_include_directories(hatch3d_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hatch3d_core PRIVATE hatch3d_warnings)
