# GoogleTest suite. Real inputs are read from ../shared/data beside the project (as CI lays it).
get_filename_component(HATCH3D_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
include(GoogleTest)

# hatch3d_test(NAME SOURCES... LIBS ...): one test executable, its tests registered with ctest.
function(hatch3d_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES} test_paths.h)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main hatch3d_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    HATCH3D_SHARED_DATA_DIR="${HATCH3D_SHARED_DATA_DIR}"
    HATCH3D_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    HATCH3D_CLI="$<TARGET_FILE:hatch3d>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

hatch3d_test(test_mesh SOURCES test_mesh_load.cpp test_mesh_validate.cpp test_mesh_off.cpp obj_text.h
  LIBS hatch3d_mesh nlohmann_json::nlohmann_json assimp::assimp)
# assimp in its plugin: this executable links no assimp of its own, so its maps show when the
# mesh stage loads it.
hatch3d_test(test_mesh_plugin SOURCES test_mesh_plugin.cpp LIBS hatch3d_mesh)
target_compile_definitions(test_mesh_plugin PRIVATE HATCH3D_ASSIMP_PLUGIN_FILE="$<TARGET_FILE:hatch3d_assimp>")
# White-box: the mesh stage's side of the plugin alone (no hatch3d_mesh, so no compiled-in path to
# the plugin), in a folder with no lib/hatch3d near it: what a user sees when it cannot be loaded.
hatch3d_test(test_mesh_no_plugin SOURCES test_mesh_no_plugin.cpp ${PROJECT_SOURCE_DIR}/src/mesh/import_assimp_plugin.cpp
  LIBS hatch3d_core)
target_include_directories(test_mesh_no_plugin PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(test_mesh_no_plugin PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/no_plugin/bin)
hatch3d_test(test_node_transforms SOURCES test_node_transforms.cpp LIBS hatch3d_mesh nlohmann_json::nlohmann_json)
hatch3d_test(test_surface_mesh SOURCES test_surface_mesh.cpp LIBS hatch3d_mesh)
# White-box tests of a stage's internal/ headers: only these reach past the public headers.
target_include_directories(test_surface_mesh PRIVATE ${PROJECT_SOURCE_DIR}/src)
hatch3d_test(test_obj_parallel SOURCES test_obj_parallel.cpp LIBS hatch3d_mesh)
target_include_directories(test_obj_parallel PRIVATE ${PROJECT_SOURCE_DIR}/src)
# White-box: the parallel loading steps (mesh/internal) against sequential references.
hatch3d_test(test_mesh_parallel SOURCES test_mesh_parallel.cpp LIBS hatch3d_mesh TBB::tbb)
target_include_directories(test_mesh_parallel PRIVATE ${PROJECT_SOURCE_DIR}/src)
pkg_check_modules(CLIPPER REQUIRED IMPORTED_TARGET polyclipping)  # an independent oracle, tests only
hatch3d_test(test_polygon SOURCES test_polygon.cpp LIBS hatch3d_polygon PkgConfig::CLIPPER)
# The geometry kernel against CGAL's exact kernel, GMP rationals and Boost.Geometry.
hatch3d_test(test_geometry SOURCES test_geometry.cpp LIBS hatch3d_polygon CGAL::CGAL Boost::boost)
hatch3d_test(test_hatch SOURCES test_hatch.cpp LIBS hatch3d_hatch hatch3d_pipeline hatch3d_preview hatch3d_tone CGAL::CGAL)
hatch3d_test(test_texture SOURCES test_texture.cpp synthetic_images.h LIBS hatch3d_texture PkgConfig::OIIO PNG::PNG)
target_include_directories(test_texture PRIVATE ${PROJECT_SOURCE_DIR}/src)  # white-box: texture/internal
# TGA and BMP without OpenImageIO: not linked here, so the test sees whether the plugin was loaded.
hatch3d_test(test_texture_native SOURCES test_texture_native.cpp synthetic_images.h LIBS hatch3d_texture)
target_include_directories(test_texture_native PRIVATE ${PROJECT_SOURCE_DIR}/src)
hatch3d_test(test_tone SOURCES test_tone.cpp LIBS hatch3d_tone)
hatch3d_test(test_cli SOURCES test_cli.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli hatch3d)
hatch3d_test(test_preview SOURCES test_preview.cpp LIBS hatch3d_preview hatch3d_pipeline nlohmann_json::nlohmann_json)
hatch3d_test(test_cli_slice SOURCES test_cli_slice.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_slice hatch3d)
hatch3d_test(test_cli_simplify SOURCES test_cli_simplify.cpp gcode_moves.h LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_simplify hatch3d)
hatch3d_test(test_cli_thumbnails SOURCES test_cli_thumbnails.cpp LIBS PNG::PNG)
add_dependencies(test_cli_thumbnails hatch3d)
hatch3d_test(test_cli_hatch SOURCES test_cli_hatch.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_hatch hatch3d)
hatch3d_test(test_slice SOURCES test_slice.cpp slice_checks.h LIBS hatch3d_slice hatch3d_polygon CGAL::CGAL)
hatch3d_test(test_toolpath SOURCES test_toolpath.cpp hatched_prism.h LIBS hatch3d_toolpath)
hatch3d_test(test_simplify_path SOURCES test_simplify_path.cpp LIBS hatch3d_toolpath)
hatch3d_test(test_settings SOURCES test_settings.cpp LIBS hatch3d_pipeline nlohmann_json::nlohmann_json)
add_dependencies(test_settings hatch3d)
hatch3d_test(test_toolpath_lines SOURCES test_toolpath_lines.cpp LIBS hatch3d_toolpath hatch3d_polygon)
target_include_directories(test_toolpath_lines PRIVATE ${PROJECT_SOURCE_DIR}/src)  # white-box: toolpath/internal
hatch3d_test(test_toolpath_skin SOURCES test_toolpath_skin.cpp hatched_prism.h LIBS hatch3d_toolpath hatch3d_polygon PkgConfig::CLIPPER)
target_include_directories(test_toolpath_skin PRIVATE ${PROJECT_SOURCE_DIR}/src)  # white-box: toolpath/internal
# G-code: read back with printrun's gcoder (scripts/setup unpacks it into .deps/printrun).
set(HATCH3D_PRINTRUN_DIR "${PROJECT_SOURCE_DIR}/.deps/printrun/usr/lib/python3/dist-packages" CACHE PATH
  "Folder holding printrun's Python package (gcoder.py), for the G-code tests")
hatch3d_test(test_gcode SOURCES test_gcode.cpp gcoder.h LIBS hatch3d_gcode nlohmann_json::nlohmann_json)
target_compile_definitions(test_gcode PRIVATE HATCH3D_PRINTRUN_PATH="${HATCH3D_PRINTRUN_DIR}"
  HATCH3D_GCODE_READ="${CMAKE_CURRENT_SOURCE_DIR}/gcode_read.py")
hatch3d_test(test_cli_gcode SOURCES test_cli_gcode.cpp cli_run.h gcoder.h LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_gcode hatch3d)
target_compile_definitions(test_cli_gcode PRIVATE HATCH3D_PRINTRUN_PATH="${HATCH3D_PRINTRUN_DIR}"
  HATCH3D_GCODE_READ="${CMAKE_CURRENT_SOURCE_DIR}/gcode_read.py")
# The HTML pages in Debian's chromium, headless.
hatch3d_test(test_pages_browser SOURCES test_pages_browser.cpp cli_run.h LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_pages_browser hatch3d)
hatch3d_test(test_cli_flavours SOURCES test_cli_flavours.cpp cli_run.h gcoder.h LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_flavours hatch3d)
target_compile_definitions(test_cli_flavours PRIVATE HATCH3D_PRINTRUN_PATH="${HATCH3D_PRINTRUN_DIR}"
  HATCH3D_GCODE_READ="${CMAKE_CURRENT_SOURCE_DIR}/gcode_read.py" HATCH3D_GCODE_TOOLS="${CMAKE_CURRENT_SOURCE_DIR}/gcode_tools.py")
# The appearance preview: the render stage on known inputs, and `hatch3d preview` end to end.
hatch3d_test(test_render SOURCES test_render.cpp obj_text.h LIBS hatch3d_render PNG::PNG TBB::tbb)
hatch3d_test(test_cli_preview SOURCES test_cli_preview.cpp cli_run.h LIBS hatch3d_render PNG::PNG nlohmann_json::nlohmann_json)
add_dependencies(test_cli_preview hatch3d)
# scripts/figures --quick end to end (needs ../shared/data; runs the script twice, about 30 s).
hatch3d_test(test_figures SOURCES test_figures.cpp cli_run.h LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_figures hatch3d hatch3d_figure_offsets)
# hatch3d study: perturbations, invariants, child processes (crash, timeout), shards and merge, a small real run.
hatch3d_test(test_study SOURCES test_study.cpp cli_run.h LIBS hatch3d_study)
add_dependencies(test_study hatch3d)
target_compile_options(test_geometry PRIVATE -Wno-maybe-uninitialized)  # inside Boost.Geometry
# Rules a mutation run (scripts/mutate) found unpinned: unit level, and end to end through the CLI.
hatch3d_test(test_pinned_rules SOURCES test_pinned_rules.cpp gcode_moves.h hatched_prism.h LIBS hatch3d_hatch hatch3d_toolpath hatch3d_gcode)
# The prime tower against the part: placement, a place given by hand, no room (end to end).
hatch3d_test(test_cli_tower SOURCES test_cli_tower.cpp cli_run.h gcode_moves.h obj_text.h LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_tower hatch3d)
# Several models on one plate: arrangement, merging and the placement record, then end to end.
hatch3d_test(test_plate SOURCES test_plate.cpp obj_text.h LIBS hatch3d_pipeline hatch3d_mesh)
hatch3d_test(test_cli_plate SOURCES test_cli_plate.cpp cli_run.h gcode_moves.h obj_text.h LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_plate hatch3d)
# hatch3d_export_stl (the benchmark's STL for the peers): the STL is the mesh slice loads, per hatch3d info.
hatch3d_test(test_export_stl SOURCES test_export_stl.cpp cli_run.h obj_text.h LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_export_stl hatch3d hatch3d_export_stl)
target_compile_definitions(test_export_stl PRIVATE HATCH3D_EXPORT_STL="$<TARGET_FILE:hatch3d_export_stl>")
# Tone calibration: the fit of measured patches, the curves inverted, calibrate fit and slice --calibration.
hatch3d_test(test_calibrate SOURCES test_calibrate.cpp calibration_targets.h cli_run.h obj_text.h LIBS hatch3d_calibrate hatch3d_tone)
add_dependencies(test_calibrate hatch3d)
hatch3d_test(test_calibrate_photo SOURCES test_calibrate_photo.cpp calibration_targets.h cli_run.h LIBS hatch3d_calibrate hatch3d_render hatch3d_texture hatch3d_tone)
add_dependencies(test_calibrate_photo hatch3d hatch3d_simulate_photo)
hatch3d_test(test_pinned_cli SOURCES test_pinned_cli.cpp cli_run.h gcode_moves.h gcoder.h obj_text.h LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_pinned_cli hatch3d)
target_compile_definitions(test_pinned_cli PRIVATE HATCH3D_PRINTRUN_PATH="${HATCH3D_PRINTRUN_DIR}"
  HATCH3D_GCODE_READ="${CMAKE_CURRENT_SOURCE_DIR}/gcode_read.py")
