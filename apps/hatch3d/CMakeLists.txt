add_executable(hatch3d main.cpp cmd_info.cpp cmd_slice_outlines.cpp cmd_hatch_outlines.cpp cmd_slice.cpp cmd_settings.cpp cmd_profiles.cpp cmd_preview.cpp cmd_study.cpp cmd_calibrate.cpp settings_options.cpp mesh_options.cpp plate.cpp slice_options.cpp progress_bar.cpp)
target_include_directories(hatch3d PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hatch3d PRIVATE hatch3d_large_blocks hatch3d_mesh hatch3d_texture hatch3d_tone hatch3d_slice hatch3d_hatch hatch3d_preview hatch3d_toolpath hatch3d_gcode hatch3d_render hatch3d_settings hatch3d_pipeline hatch3d_study hatch3d_calibrate TBB::tbb CLI11::CLI11 nlohmann_json::nlohmann_json hatch3d_warnings)
target_compile_definitions(hatch3d PRIVATE HATCH3D_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# hatch3d study reads its G-code back with printrun's gcoder (scripts/setup unpacks it there).
target_compile_definitions(hatch3d PRIVATE
  HATCH3D_PRINTRUN_DIR="${PROJECT_SOURCE_DIR}/.deps/printrun/usr/lib/python3/dist-packages")
