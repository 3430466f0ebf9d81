// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh files of a corpus: every extension the loader reads (mesh::reads_extension: OBJ and
// OFF by our own readers, everything else through assimp, so whatever assimp's importers claim).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include "core/error.h"
#include "mesh/mesh.h"
#include "study/study.h"

namespace hatch3d::study {

bool is_mesh_extension(const std::string& extension) {
  std::string ext = extension;
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  // Files that only accompany meshes, though some importer claims them.
  if (ext == "mtl" || ext == "bin" || ext == "txt" || ext == "png" || ext == "jpg" || ext == "jpeg" || ext == "tga")
    return false;
  return mesh::reads_extension("." + ext);  // false for an empty one
}

std::vector<std::string> corpus_meshes(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "is not a folder");
  std::vector<std::string> out;
  fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end;
  if (ec) throw InputError(dir, "cannot be read: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) throw InputError(dir, "cannot be read: " + ec.message());
    if (!it->is_regular_file(ec)) continue;
    if (!is_mesh_extension(it->path().extension().string())) continue;
    out.push_back(fs::relative(it->path(), dir, ec).generic_string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace hatch3d::study
