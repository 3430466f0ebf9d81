# Stage 9, calibration: measured patches of a calibration print into tone curves.
# SPDX-License-Identifier: GPL-3.0-or-later
add_library(hatch3d_calibrate STATIC layout.cpp measurements.cpp fit_calibration.cpp calibration_object.cpp measure_patches.cpp calibration_sweep.cpp)
hatch3d_public_headers(hatch3d_calibrate calibrate calibrate.h)
target_link_libraries(hatch3d_calibrate PUBLIC hatch3d_render hatch3d_hatch hatch3d_tone hatch3d_core PRIVATE nlohmann_json::nlohmann_json hatch3d_warnings)
