add_library(hatch3d_core INTERFACE)
target_include_directories(hatch3d_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
