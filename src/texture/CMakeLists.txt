# Stage 2, texture sampling: tone (lightness) of any point of a textured mesh.
# SPDX-License-Identifier: GPL-3.0-or-later
add_library(hatch3d_texture STATIC
  tone_source.cpp
  tone_of_color.cpp
  load_tone_image.cpp
  sample_bilinear.cpp
  prepare_tones.cpp
  tone_at.cpp
  texture.h)
target_link_libraries(hatch3d_texture
  PUBLIC hatch3d_mesh hatch3d_core
  PRIVATE PkgConfig::OIIO hatch3d_warnings)
