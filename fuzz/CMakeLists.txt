# libFuzzer targets (clang only): configure a build of their own, e.g. scripts/fuzz does
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DHATCH3D_FUZZ=ON \
#     -DHATCH3D_BUILD_TESTS=OFF -DHATCH3D_BUILD_BENCHMARKS=OFF
# HATCH3D_FUZZ instruments the whole library for coverage (-fsanitize=fuzzer-no-link) with
# AddressSanitizer and UndefinedBehaviorSanitizer; each target links libFuzzer's main.
# SPDX-License-Identifier: GPL-3.0-or-later
foreach(target fuzz_mesh_load fuzz_settings fuzz_resolve fuzz_gcode_read)
  add_executable(${target} ${target}.cpp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE hatch3d_warnings)
endforeach()
target_link_libraries(fuzz_mesh_load PRIVATE hatch3d_mesh)
target_link_libraries(fuzz_settings PRIVATE hatch3d_settings)
target_link_libraries(fuzz_resolve PRIVATE hatch3d_polygon)
target_link_libraries(fuzz_gcode_read PRIVATE hatch3d_render)
