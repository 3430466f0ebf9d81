// SPDX-License-Identifier: GPL-3.0-or-later
// Where the tests find their inputs.
#pragma once
#include <algorithm>
#include <filesystem>
#include <set>
#include <vector>
#include <string>

#include <gtest/gtest.h>

namespace hatch3d::test {

// A file of ../shared/data (real models from public sources).
inline std::string shared_data(const std::string& relative) {
  return std::string(HATCH3D_SHARED_DATA_DIR) + "/" + relative;
}
// A file of the project's own data/ folder.
inline std::string project_data(const std::string& relative) {
  return std::string(HATCH3D_DATA_DIR) + "/" + relative;
}

// Every mesh file of ../shared/data (by extension), sorted; empty when it is not there.
inline std::vector<std::string> shared_mesh_files() {
  static const std::set<std::string> meshes = {".obj", ".off", ".stl", ".STL", ".gltf", ".glb", ".dae",
                                               ".smd", ".iqm", ".ac",  ".lwo", ".ply", ".amf", ".3mf"};
  std::vector<std::string> files;
  const std::string root = shared_data("");
  if (!std::filesystem::exists(root)) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.is_regular_file() && meshes.count(entry.path().extension().string())) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace hatch3d::test

// Skips the test when ../shared/data is not laid beside the project.
#define HATCH3D_REQUIRE_SHARED(path)                                          \
  do {                                                                        \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "not found: " << path; \
  } while (0)
