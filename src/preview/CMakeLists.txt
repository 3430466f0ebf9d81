# Previews of the pipeline's data: layer outline pictures (SVG, HTML) and their JSON summary.
# SPDX-License-Identifier: GPL-3.0-or-later
add_library(hatch3d_preview STATIC
  mesh_segment_tone.cpp
  picture_frame.cpp
  layer_svg.cpp
  outlines_html.cpp
  outlines_json.cpp
  write_outlines.cpp
  outlines.h)
target_link_libraries(hatch3d_preview
  PUBLIC hatch3d_slice hatch3d_texture hatch3d_core
  PRIVATE nlohmann_json::nlohmann_json hatch3d_warnings)
