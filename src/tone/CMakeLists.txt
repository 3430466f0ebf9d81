# Stage 2b, the tone model: the white share that shows a tone with two filaments.
# SPDX-License-Identifier: GPL-3.0-or-later
add_library(hatch3d_tone STATIC settings_table.cpp tone.cpp calibration.cpp calibration_json.cpp)
hatch3d_public_headers(hatch3d_tone tone tone.h)
target_link_libraries(hatch3d_tone PUBLIC hatch3d_texture hatch3d_core PRIVATE nlohmann_json::nlohmann_json hatch3d_warnings)
