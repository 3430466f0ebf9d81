// SPDX-License-Identifier: GPL-3.0-or-later
// The interface between the mesh stage and its assimp plugin (hatch3d_assimp.so), which keeps
// assimp, and draco that it links, out of the binary's start-up: a run that reads OBJ or OFF
// never maps them.
//
// Unlike the image plugins' plain C interfaces, C++ types cross this one (std::string,
// TexturedMesh, FileConventions): the plugin and its host are always built together, by this one
// CMake project, with one compiler and standard library, so both see the same layouts and share
// one heap. What never crosses it is an exception: the plugin catches every one into a
// hatch3d_assimp_result, and the host throws it again (import_assimp_plugin.cpp).
#pragma once
#include <string>

#include "import.h"

extern "C" {

enum hatch3d_assimp_status {
  HATCH3D_ASSIMP_OK = 0,
  HATCH3D_ASSIMP_INPUT_ERROR = 1,    // an InputError: `path` and `reason` are its own
  HATCH3D_ASSIMP_OUT_OF_MEMORY = 2,  // a std::bad_alloc
  HATCH3D_ASSIMP_FAILURE = 3,        // any other exception: `reason` is its what()
};

struct hatch3d_assimp_result {
  int status = HATCH3D_ASSIMP_OK;
  std::string path;
  std::string reason;
};

// Input: the path of a mesh file and an empty TexturedMesh. Output: the file's soup in `out`
// and its unit and up axis in `conventions`, as detail::import_assimp (internal/import.h) gives
// them; or, with `out` left half filled, the failure in `result`.
typedef void (*hatch3d_assimp_import_fn)(const std::string& path, hatch3d::mesh::TexturedMesh& out,
                                         hatch3d::mesh::detail::FileConventions& conventions,
                                         hatch3d_assimp_result& result);

// Input: an extension with its dot, in lower case (".stl"). Output: 1 when one of assimp's
// importers claims it, 0 when none does (or the question failed).
typedef int (*hatch3d_assimp_reads_extension_fn)(const char* extension);
}

#define HATCH3D_ASSIMP_IMPORT_SYMBOL "hatch3d_assimp_import_v1"
#define HATCH3D_ASSIMP_READS_EXTENSION_SYMBOL "hatch3d_assimp_reads_extension_v1"
