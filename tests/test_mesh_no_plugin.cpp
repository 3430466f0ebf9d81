// SPDX-License-Identifier: GPL-3.0-or-later
// What a user sees when the assimp plugin cannot be loaded: an STL is refused in one line that
// names the file and says why the plugin did not load, and reads_extension keeps only our own
// readers' OBJ and OFF. This executable holds the mesh stage's side of the plugin alone
// (import_assimp_plugin.cpp, compiled without the build's plugin path) and lies where no
// hatch3d_assimp.so is beside it (tests/CMakeLists.txt), so HATCH3D_ASSIMP_PLUGIN is the only
// place left to look, and it points at a text file.
//
// Input: a small STL and a text file written here. Output: pass or fail.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "mesh/internal/import.h"

namespace hatch3d {
namespace {

namespace fs = std::filesystem;

// One test only: the plugin is looked for once per process, so the environment is set before.
TEST(MeshNoPlugin, AnStlIsRefusedNamingTheFileAndWhyThePluginDidNotLoad) {
  const fs::path dir = fs::temp_directory_path() / ("hatch3d_mesh_no_plugin_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string stl = (dir / "triangle.stl").string();
  std::ofstream(stl) << "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
                        "   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";
  const std::string text = (dir / "hatch3d_assimp.so").string();
  std::ofstream(text) << "not a shared library\n";
  ::setenv("HATCH3D_ASSIMP_PLUGIN", text.c_str(), 1);

  try {
    mesh::TexturedMesh m;
    mesh::detail::import_assimp(stl, m);
    ADD_FAILURE() << "imported without the plugin";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), stl);
    EXPECT_EQ(e.reason().rfind("cannot read: " + text + " does not load (", 0), 0u) << e.reason();
    EXPECT_EQ(e.reason().find('\n'), std::string::npos) << e.reason();
  }
  EXPECT_FALSE(mesh::reads_extension("stl"));
  EXPECT_FALSE(mesh::reads_extension("glb"));
  EXPECT_TRUE(mesh::reads_extension("obj"));
  EXPECT_TRUE(mesh::reads_extension("OFF"));
  ::unsetenv("HATCH3D_ASSIMP_PLUGIN");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hatch3d
