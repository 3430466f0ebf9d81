# SPDX-License-Identifier: GPL-3.0-or-later
# Google Benchmark targets (not run by ctest; scripts/bench-slice runs bench_slice against CuraEngine,
# scripts/bench runs bench_stages).
find_package(benchmark REQUIRED)

add_executable(bench_slice bench_slice.cpp)
target_link_libraries(bench_slice PRIVATE hatch3d_slice hatch3d_mesh benchmark::benchmark TBB::tbb hatch3d_warnings)
target_compile_definitions(bench_slice PRIVATE HATCH3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The exact positive-winding resolution against Clipper 1's positive fill (same input).
if(NOT TARGET PkgConfig::CLIPPER)
  pkg_check_modules(CLIPPER REQUIRED IMPORTED_TARGET polyclipping)
endif()
add_executable(bench_polygon bench_polygon.cpp)
target_link_libraries(bench_polygon PRIVATE hatch3d_polygon PkgConfig::CLIPPER benchmark::benchmark hatch3d_warnings)

# Every stage of the print pipeline on one mesh (scripts/bench runs it on spheres and real models).
add_executable(bench_stages bench_stages.cpp)
target_include_directories(bench_stages PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_stages PRIVATE hatch3d_large_blocks hatch3d_mesh hatch3d_texture hatch3d_tone hatch3d_slice hatch3d_hatch hatch3d_polygon
  hatch3d_preview hatch3d_toolpath hatch3d_gcode hatch3d_settings hatch3d_pipeline benchmark::benchmark TBB::tbb CLI11::CLI11
  nlohmann_json::nlohmann_json hatch3d_warnings)
target_compile_definitions(bench_stages PRIVATE HATCH3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HATCH3D_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
