// SPDX-License-Identifier: GPL-3.0-or-later
// The C interface between the texture stage and its OpenImageIO plugin (hatch3d_oiio.so).
// Plain C types only: the plugin is loaded with dlopen, and nothing of OIIO crosses it.
#pragma once
#include <stddef.h>

extern "C" {

struct hatch3d_image_callbacks {
  void* user;
  // Each returns 0 to go on; anything else stops the read (the host keeps its own reason).
  int (*header)(void* user, int width, int height, int channels);
  int (*row)(void* user, int y, const float* values);  // `channels` values per pixel, as stored
};

// Reads the file `filename`, or `size` bytes at `bytes` when size > 0 (then `filename` only
// names the format by its extension). Returns 0 when every row went to the callbacks, 1 when a
// callback stopped the read, 2 on an error described in `error` (one line, NUL-terminated).
typedef int (*hatch3d_oiio_read_fn)(const char* filename, const unsigned char* bytes, size_t size,
                                    const hatch3d_image_callbacks* callbacks, char* error,
                                    size_t error_size);
}

#define HATCH3D_OIIO_READ_SYMBOL "hatch3d_oiio_read_v1"
