# Stage 7, the print job: settings into each stage's struct, tones on outlines, the windowed
# slice -> hatch -> plan loop that `slice`, `preview` and `study` share.
add_library(hatch3d_pipeline STATIC profiles.cpp stage_settings.cpp print_setup.cpp place_prime_tower.cpp outline_tone.cpp
  plan_layers.cpp arrange_parts.cpp)
hatch3d_public_headers(hatch3d_pipeline pipeline pipeline.h)
target_link_libraries(hatch3d_pipeline
  PUBLIC hatch3d_settings hatch3d_gcode hatch3d_toolpath hatch3d_hatch hatch3d_slice hatch3d_texture hatch3d_tone
    hatch3d_mesh hatch3d_core
  PRIVATE TBB::tbb hatch3d_warnings)
target_compile_definitions(hatch3d_pipeline PRIVATE HATCH3D_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
