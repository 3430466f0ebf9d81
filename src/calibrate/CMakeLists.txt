# Stage 9, calibration: measured patches of a calibration print into tone curves.
# SPDX-License-Identifier: GPL-3.0-or-later

# OpenCV's ArUco markers in a plugin of its own (as OpenImageIO is kept in src/texture): loaded
# only by calibrate print and calibrate fit --photo. Debian's libopencv-contrib-dev has no CMake
# config or pkg-config file of its own, so its libraries are found by name.
find_path(OPENCV_INCLUDE_DIR opencv2/aruco.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_ARUCO_LIBRARY opencv_aruco REQUIRED)
find_library(OPENCV_IMGPROC_LIBRARY opencv_imgproc REQUIRED)
find_library(OPENCV_CORE_LIBRARY opencv_core REQUIRED)
add_library(hatch3d_aruco MODULE aruco_plugin.cpp internal/aruco_plugin_abi.h)
set_target_properties(hatch3d_aruco PROPERTIES PREFIX "" OUTPUT_NAME hatch3d_aruco
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/hatch3d CXX_VISIBILITY_PRESET hidden)
target_include_directories(hatch3d_aruco SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
target_link_libraries(hatch3d_aruco PRIVATE ${OPENCV_ARUCO_LIBRARY} ${OPENCV_IMGPROC_LIBRARY} ${OPENCV_CORE_LIBRARY} hatch3d_warnings)

add_library(hatch3d_calibrate STATIC layout.cpp measurements.cpp fit_calibration.cpp calibration_object.cpp measure_patches.cpp
  calibration_sweep.cpp markers.cpp measure_photo.cpp measured_photo_picture.cpp internal/aruco_plugin_abi.h)
hatch3d_public_headers(hatch3d_calibrate calibrate calibrate.h)
target_link_libraries(hatch3d_calibrate PUBLIC hatch3d_render hatch3d_texture hatch3d_hatch hatch3d_tone hatch3d_core
  PRIVATE nlohmann_json::nlohmann_json Eigen3::Eigen hatch3d_warnings)
target_compile_definitions(hatch3d_calibrate PRIVATE HATCH3D_ARUCO_PLUGIN_PATH="$<TARGET_FILE:hatch3d_aruco>")
add_dependencies(hatch3d_calibrate hatch3d_aruco)
