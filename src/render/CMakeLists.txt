# Appearance previews: beads from G-code or toolpaths, a z-buffer renderer of our own, the
# textured target as the filaments can show it, the eye model's blur of light and the tone
# comparison, PNG output.
# SPDX-License-Identifier: GPL-3.0-or-later
add_library(hatch3d_render STATIC
  bead_width.cpp
  parse_gcode.cpp
  read_gcode.cpp
  tool_colours.cpp
  append_plan_beads.cpp
  parse_view.cpp
  bead_box.cpp
  mesh_box.cpp
  unite.cpp
  grow.cpp
  make_camera.cpp
  parse_rgb.cpp
  filament_style.cpp
  render_beads.cpp
  render_mesh.cpp
  grey_of_tone.cpp
  surface_class.cpp
  eye_kernel.cpp
  blur.cpp
  blur_several.cpp
  compare_renders.cpp
  comparison_json.cpp
  shaded_image.cpp
  lightness_image.cpp
  seen_image.cpp
  comparison_image.cpp
  draw_text.cpp
  write_png.cpp
  thumbnail_image.cpp
  internal/raster.h
  internal/fft.h
  internal/blur_several.h)
hatch3d_public_headers(hatch3d_render render render.h)
target_link_libraries(hatch3d_render
  PUBLIC hatch3d_toolpath hatch3d_tone hatch3d_texture hatch3d_mesh hatch3d_core
  PRIVATE hatch3d_gcode
  PRIVATE PNG::PNG TBB::tbb nlohmann_json::nlohmann_json hatch3d_warnings)
