# Stage 2, texture sampling: tone (lightness) of any point of a textured mesh.
# SPDX-License-Identifier: GPL-3.0-or-later

# OpenImageIO in a plugin of its own, loaded only for formats other than PNG, JPEG, PNM, BMP and
# TGA: loading it costs a process about 130 MB of memory (see image_decoders.h).
add_library(hatch3d_oiio MODULE oiio_plugin.cpp internal/oiio_plugin_abi.h)
set_target_properties(hatch3d_oiio PROPERTIES PREFIX "" OUTPUT_NAME hatch3d_oiio
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/hatch3d CXX_VISIBILITY_PRESET hidden)
target_link_libraries(hatch3d_oiio PRIVATE PkgConfig::OIIO hatch3d_warnings)

add_library(hatch3d_texture STATIC settings_table.cpp
  tone_source.cpp
  tone_of_color.cpp
  load_tone_image.cpp
  load_photo.cpp
  decode_png.cpp
  decode_jpeg.cpp
  decode_pnm.cpp
  decode_bmp.cpp
  decode_tga.cpp
  decode_with_stb.cpp
  decode_with_openimageio.cpp
  sample_bilinear.cpp
  prepare_tones.cpp
  tone_at.cpp
  vertical_probe.cpp
  internal/image_decoders.h
  internal/oiio_plugin_abi.h)
hatch3d_public_headers(hatch3d_texture texture texture.h)
target_link_libraries(hatch3d_texture
  PUBLIC hatch3d_mesh hatch3d_core
  PRIVATE hatch3d_polygon PNG::PNG JPEG::JPEG PkgConfig::STB ${CMAKE_DL_LIBS} hatch3d_warnings)
target_compile_definitions(hatch3d_texture PRIVATE HATCH3D_OIIO_PLUGIN_PATH="$<TARGET_FILE:hatch3d_oiio>")
add_dependencies(hatch3d_texture hatch3d_oiio)
