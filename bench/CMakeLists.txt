# SPDX-License-Identifier: GPL-3.0-or-later
# Google Benchmark targets (not run by ctest; scripts/bench-slice runs them against CuraEngine).
find_package(benchmark REQUIRED)

add_executable(bench_slice bench_slice.cpp)
target_link_libraries(bench_slice PRIVATE hatch3d_slice hatch3d_mesh benchmark::benchmark TBB::tbb hatch3d_warnings)
target_compile_definitions(bench_slice PRIVATE HATCH3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
