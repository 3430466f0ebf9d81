add_library(hatch3d_gcode STATIC settings_table.cpp comments.cpp write_gcode.cpp emit_body.cpp plan_moves.cpp header.cpp start_end_code.cpp
  validate.cpp text.cpp thumbnails.cpp)
hatch3d_public_headers(hatch3d_gcode gcode gcode.h)
target_link_libraries(hatch3d_gcode PUBLIC hatch3d_toolpath hatch3d_core PRIVATE hatch3d_warnings)
# For the header; the date honours SOURCE_DATE_EPOCH, so a rebuild of the same source matches.
string(TIMESTAMP HATCH3D_GCODE_BUILD_DATE "%Y-%m-%d" UTC)
target_compile_definitions(hatch3d_gcode PRIVATE HATCH3D_VERSION="${PROJECT_VERSION}"
  HATCH3D_BUILD_DATE="${HATCH3D_GCODE_BUILD_DATE}")
