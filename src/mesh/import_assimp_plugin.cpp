// SPDX-License-Identifier: GPL-3.0-or-later
// import_assimp and reads_extension through the assimp plugin (hatch3d_assimp.so), loaded on the
// first file neither of our readers takes: mapped at start-up, assimp and the draco and minizip
// it links made every run's resident set 10.4 MB instead of 6.8, OBJ runs included.
//
// Input: a mesh file's path (an extension). Output: what the plugin's importer gives (whether
// assimp claims the extension); its failures thrown again as they were thrown there, so every
// message stays the one the importer wrote. A plugin that cannot be loaded makes an InputError.
#include <algorithm>
#include <cctype>
#include <new>
#include <stdexcept>

#include "core/error.h"
#include "core/plugin.h"
#include "internal/assimp_plugin_abi.h"
#include "internal/import.h"

namespace hatch3d::mesh {
namespace {

struct Plugin {
  hatch3d_assimp_import_fn import = nullptr;
  hatch3d_assimp_reads_extension_fn reads_extension = nullptr;
  std::string problem;  // why it could not be loaded
};

// Looked for once per process (a function-local static: thread-safe), then kept.
const Plugin& plugin() {
  static const Plugin loaded = [] {
    Plugin p;
#ifdef HATCH3D_ASSIMP_PLUGIN_PATH
    const std::string build_path = HATCH3D_ASSIMP_PLUGIN_PATH;
#else
    const std::string build_path;
#endif
    p.import = reinterpret_cast<hatch3d_assimp_import_fn>(core::plugin_symbol(
        "hatch3d_assimp.so", "HATCH3D_ASSIMP_PLUGIN", build_path, HATCH3D_ASSIMP_IMPORT_SYMBOL, p.problem));
    if (p.import) {
      p.reads_extension = reinterpret_cast<hatch3d_assimp_reads_extension_fn>(core::plugin_symbol(
          "hatch3d_assimp.so", "HATCH3D_ASSIMP_PLUGIN", build_path, HATCH3D_ASSIMP_READS_EXTENSION_SYMBOL, p.problem));
    }
    if (!p.reads_extension) p.import = nullptr;  // half a plugin is none
    return p;
  }();
  return loaded;
}

}  // namespace

namespace detail {

FileConventions import_assimp(const std::string& path, TexturedMesh& out) {
  const Plugin& p = plugin();
  if (!p.import) throw InputError(path, "cannot read: " + p.problem);
  FileConventions conventions;
  hatch3d_assimp_result result;
  p.import(path, out, conventions, result);
  switch (result.status) {
    case HATCH3D_ASSIMP_OK: return conventions;
    case HATCH3D_ASSIMP_INPUT_ERROR: throw InputError(result.path, result.reason);
    case HATCH3D_ASSIMP_OUT_OF_MEMORY: throw std::bad_alloc();  // load_mesh says what it means
    default: throw std::runtime_error(result.reason);
  }
}

}  // namespace detail

bool reads_extension(const std::string& extension) {
  std::string ext = extension;
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext.empty()) return false;
  if (ext == "obj" || ext == "off") return true;  // our own readers (load_mesh)
  const Plugin& p = plugin();
  return p.reads_extension && p.reads_extension(("." + ext).c_str()) != 0;
}

}  // namespace hatch3d::mesh
