# Previews of the pipeline's data: layer outline and hatched layer pictures (SVG, HTML) and
# their JSON summaries.
# SPDX-License-Identifier: GPL-3.0-or-later
add_library(hatch3d_preview STATIC
  page.cpp
  picture_frame.cpp
  layer_svg.cpp
  outlines_html.cpp
  outlines_json.cpp
  write_outlines.cpp
  hatched_svg.cpp
  hatched_json.cpp
  internal/page.h)
hatch3d_public_headers(hatch3d_preview preview outlines.h hatched.h)
target_link_libraries(hatch3d_preview
  PUBLIC hatch3d_hatch hatch3d_slice hatch3d_core
  PRIVATE nlohmann_json::nlohmann_json hatch3d_warnings)
