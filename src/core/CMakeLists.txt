add_library(hatch3d_core STATIC atomic_file.cpp colour.cpp json_file.cpp plugin.cpp setting_table.cpp)
hatch3d_public_headers(hatch3d_core core arithmetic.h atomic_file.h colour.h error.h json_file.h plugin.h progress.h setting_table.h)
target_link_libraries(hatch3d_core PUBLIC nlohmann_json::nlohmann_json PRIVATE hatch3d_warnings)
target_link_libraries(hatch3d_core PRIVATE ${CMAKE_DL_LIBS})
