// SPDX-License-Identifier: GPL-3.0-or-later
// The assimp plugin's entry points (hatch3d_assimp.so, internal/assimp_plugin_abi.h): the
// importer of import_assimp.cpp, and assimp's own list of the extensions it reads.
//
// Input: a mesh file's path, or an extension. Output: the imported soup and the file's
// conventions, or what went wrong as a hatch3d_assimp_result; 1 or 0 for an extension. No
// exception leaves these functions: the plugin's type information is hidden (its own copy of
// InputError's), so the host's handlers could not be relied on to recognise one.
#include <assimp/Importer.hpp>

#include <exception>
#include <new>

#include "core/error.h"
#include "internal/assimp_plugin_abi.h"
#include "internal/import.h"

namespace {

// Copying the text can itself run out of memory, which must not escape either.
void fail(hatch3d_assimp_result& result, int status, const std::string& path, const std::string& reason) noexcept {
  try {
    result.path = path;
    result.reason = reason;
    result.status = status;
  } catch (...) {
    result.status = HATCH3D_ASSIMP_OUT_OF_MEMORY;
  }
}

}  // namespace

extern "C" __attribute__((visibility("default"))) void hatch3d_assimp_import_v1(
    const std::string& path, hatch3d::mesh::TexturedMesh& out, hatch3d::mesh::detail::FileConventions& conventions,
    hatch3d_assimp_result& result) {
  result.status = HATCH3D_ASSIMP_OK;
  try {
    conventions = hatch3d::mesh::detail::import_assimp(path, out);
  } catch (const hatch3d::InputError& e) {
    fail(result, HATCH3D_ASSIMP_INPUT_ERROR, e.path(), e.reason());
  } catch (const std::bad_alloc&) {
    result.status = HATCH3D_ASSIMP_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    fail(result, HATCH3D_ASSIMP_FAILURE, std::string(), e.what());
  } catch (...) {
    fail(result, HATCH3D_ASSIMP_FAILURE, std::string(), "unknown exception in the assimp plugin");
  }
}

extern "C" __attribute__((visibility("default"))) int hatch3d_assimp_reads_extension_v1(const char* extension) {
  try {
    // One importer for the process: making one registers every format's reader.
    static const Assimp::Importer importer;
    return importer.IsExtensionSupported(extension) ? 1 : 0;
  } catch (...) {
    return 0;
  }
}
