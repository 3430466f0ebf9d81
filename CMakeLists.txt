# hatch3d: linear halftoning ("3D hatching") for dual-extrusion FDM.
# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.20)
project(hatch3d VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
# -O3 compiles CGAL's templates markedly slower than -O2 for no measurable gain here.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(CGAL REQUIRED)
find_package(Boost REQUIRED)
find_package(Eigen3 REQUIRED CONFIG)
find_package(assimp REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json REQUIRED CONFIG)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(PkgConfig REQUIRED)
# OpenImageIO (only in a plugin, see src/texture): its own CMake config lists an absent OpenCV
# include dir on Debian; pkg-config works.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# stb_image (TGA and BMP textures): Debian's libstb-dev, a compiled libstb with its headers in
# include/stb, found through its stb.pc.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# Warnings for our code only (third-party headers come in as system includes).
add_library(hatch3d_warnings INTERFACE)
target_compile_options(hatch3d_warnings INTERFACE -Wall -Wextra -Wpedantic)

# libFuzzer targets (fuzz/, scripts/fuzz): clang only; everything is instrumented for coverage
# and built with AddressSanitizer and UndefinedBehaviorSanitizer.
option(HATCH3D_FUZZ "Build the libFuzzer targets (clang; instruments everything with ASan and UBSan)" OFF)
if(HATCH3D_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HATCH3D_FUZZ needs clang (CXX=clang++)")
  endif()
  # UB reports stay recoverable so that ubsan.supp can silence third-party headers; scripts/fuzz
  # makes every other one fatal (halt_on_error).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)
add_subdirectory(apps)
if(HATCH3D_FUZZ)
  add_subdirectory(fuzz)
endif()
option(HATCH3D_BUILD_BENCHMARKS "Build the benchmark targets" ON)
if(HATCH3D_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

option(HATCH3D_BUILD_TESTS "Build the GoogleTest suite" ON)
if(HATCH3D_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
