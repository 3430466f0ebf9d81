# The registry of every setting (the stages' tables put together), profiles and --set.
add_library(hatch3d_settings STATIC settings.cpp settings_list.cpp)
hatch3d_public_headers(hatch3d_settings settings settings.h)
target_link_libraries(hatch3d_settings
  PUBLIC hatch3d_core
  PRIVATE hatch3d_gcode hatch3d_toolpath hatch3d_hatch hatch3d_slice hatch3d_texture hatch3d_tone
    nlohmann_json::nlohmann_json hatch3d_warnings)
