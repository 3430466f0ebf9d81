// SPDX-License-Identifier: GPL-3.0-or-later
// The C interface between the calibrate stage and its OpenCV plugin (hatch3d_aruco.so), which
// finds and draws the calibration print's ArUco markers. Plain C types only: the plugin is
// loaded with dlopen when a photo is measured or a print is made, so nothing of OpenCV is in the
// hatch3d binary's start-up or in the stages that do not need it.
#pragma once
#include <stddef.h>

extern "C" {

struct hatch3d_marker {
  int id;
  // The four corners in the image (x, y in pixels, from the top left), in OpenCV's order: the
  // marker's top left, top right, bottom right, bottom left as drawn.
  float corners[8];
};

// Finds the markers of the plugin's dictionary in an 8-bit grey image (width x height bytes,
// row-major from the top). Returns how many it found (at most `capacity` go to `markers`), or -1
// on an error described in `error` (one line, NUL-terminated).
typedef int (*hatch3d_aruco_detect_fn)(const unsigned char* grey, int width, int height, struct hatch3d_marker* markers,
                                       int capacity, char* error, size_t error_size);

// Marker `id` as cells with its black border: side x side bytes (1 white, 0 black), row-major
// from the top. Returns the side (6 for the 4 x 4 dictionary), or -1 (id out of range, capacity
// too small: `error`).
typedef int (*hatch3d_aruco_cells_fn)(int id, unsigned char* cells, int capacity, char* error, size_t error_size);
}

#define HATCH3D_ARUCO_DETECT_SYMBOL "hatch3d_aruco_detect_v1"
#define HATCH3D_ARUCO_CELLS_SYMBOL "hatch3d_aruco_cells_v1"
