# SPDX-License-Identifier: GPL-3.0-or-later
# Google Benchmark targets (not run by ctest; scripts/bench-slice runs them against CuraEngine).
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
