// SPDX-License-Identifier: GPL-3.0-or-later
// assimp in its plugin (hatch3d_assimp.so): OBJ and OFF load without it, STL, PLY and the rest
// through it with the triangles the files hold, mesh::reads_extension answers as load_mesh
// reads, the importer's errors come back as it wrote them, and a plugin that does not load says
// why. This executable links no assimp of its own, so its maps show what the mesh stage loads.
//
// Input: small meshes written here. Output: pass or fail.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/plugin.h"
#include "mesh/mesh.h"

namespace hatch3d {
namespace {

namespace fs = std::filesystem;

// A folder of this process's own (ctest runs the tests of this file side by side), removed at exit.
const fs::path& temp_dir() {
  struct Folder {
    fs::path path = fs::temp_directory_path() / ("hatch3d_mesh_plugin_" + std::to_string(::getpid()));
    Folder() {
      fs::remove_all(path);
      fs::create_directories(path);
    }
    ~Folder() {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return folder.path;
}

std::string write_file(const std::string& name, const std::string& bytes) {
  const fs::path path = temp_dir() / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path.string();
}

bool mapped(const std::string& library) {
  std::ifstream maps("/proc/self/maps");
  const std::string text((std::istreambuf_iterator<char>(maps)), std::istreambuf_iterator<char>());
  EXPECT_FALSE(text.empty());
  return text.find(library) != std::string::npos;
}

// A 10 mm cube's corners and its 12 outward triangles (counter-clockwise seen from outside).
const int kCorner[8][3] = {{0, 0, 0},   {10, 0, 0},   {10, 10, 0},   {0, 10, 0},
                           {0, 0, 10},  {10, 0, 10},  {10, 10, 10},  {0, 10, 10}};
const int kTriangle[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                              {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};

// "a b c ..." of n numbers, each plus `add`, and a newline.
std::string line(const int* values, int n, int add = 0) {
  std::string text;
  for (int i = 0; i < n; ++i) text += (i ? " " : "") + std::to_string(values[i] + add);
  return text + "\n";
}

std::string cube_obj() {
  std::string text;
  for (const auto& p : kCorner) text += "v " + line(p, 3);
  for (const auto& t : kTriangle) text += "f " + line(t, 3, 1);
  return text;
}

std::string cube_ascii_stl() {
  std::string text = "solid cube\n";
  for (const auto& t : kTriangle) {
    text += " facet normal 0 0 0\n  outer loop\n";
    for (int c : t) text += "   vertex " + line(kCorner[c], 3);
    text += "  endloop\n endfacet\n";
  }
  return text + "endsolid cube\n";
}

// Binary STL: an 80-byte header, the count, then per facet a normal, three corners and 2 bytes.
std::string cube_binary_stl() {
  std::string bytes(80, ' ');
  const auto put = [&bytes](const void* data, std::size_t size) { bytes.append(static_cast<const char*>(data), size); };
  const std::uint32_t count = 12;
  put(&count, 4);
  for (const auto& t : kTriangle) {
    const float normal[3] = {0, 0, 0};
    put(normal, sizeof normal);
    for (int c : t) {
      const float p[3] = {float(kCorner[c][0]), float(kCorner[c][1]), float(kCorner[c][2])};
      put(p, sizeof p);
    }
    const std::uint16_t attributes = 0;
    put(&attributes, 2);
  }
  return bytes;
}

// ASCII PLY with the cube's six faces as quads: load_mesh triangulates each into two.
std::string cube_quads_ply() {
  // Each face: its number of corners, then the corners.
  const int quads[6][5] = {{4, 0, 3, 2, 1}, {4, 4, 5, 6, 7}, {4, 0, 1, 5, 4},
                           {4, 1, 2, 6, 5}, {4, 2, 3, 7, 6}, {4, 3, 0, 4, 7}};
  std::string text = "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : kCorner) text += line(p, 3);
  for (const auto& q : quads) text += line(q, 5);
  return text;
}

// The reason load_mesh refuses `path` with, after checking that the error names the file.
std::string refusal(const std::string& path) {
  try {
    mesh::load_mesh(path);
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.reason().find('\n'), std::string::npos) << e.reason();
    return e.reason();
  }
  ADD_FAILURE() << path << " loaded";
  return {};
}

// ctest runs each test in a process of its own: there, nothing has loaded the plugin before.
TEST(MeshPlugin, ObjLoadsWithoutAssimpAndStlLoadsIt) {
  if (mapped("hatch3d_assimp.so")) GTEST_SKIP() << "an earlier test of this process loaded the plugin";
  EXPECT_FALSE(mapped("libassimp"));
  EXPECT_EQ(mesh::load_mesh(write_file("cube.obj", cube_obj())).triangle_count(), 12u);
  EXPECT_FALSE(mapped("hatch3d_assimp.so"));
  EXPECT_FALSE(mapped("libassimp"));
  EXPECT_FALSE(mapped("libdraco"));
  EXPECT_EQ(mesh::load_mesh(write_file("cube.stl", cube_ascii_stl())).triangle_count(), 12u);
  EXPECT_TRUE(mapped("hatch3d_assimp.so"));
  EXPECT_TRUE(mapped("libassimp"));
}

TEST(MeshPlugin, StlAndPlyLoadWithTheirTriangles) {
  struct Case {
    const char* name;
    std::string bytes;
    std::size_t file_faces;
  };
  for (const Case& c : {Case{"ascii.stl", cube_ascii_stl(), 12}, Case{"binary.stl", cube_binary_stl(), 12},
                        Case{"quads.ply", cube_quads_ply(), 6}}) {
    SCOPED_TRACE(c.name);
    const mesh::TexturedMesh m = mesh::load_mesh(write_file(c.name, c.bytes));
    EXPECT_EQ(m.report.file_faces, c.file_faces);
    EXPECT_EQ(m.report.file_triangles, 12u);
    EXPECT_EQ(m.triangle_count(), 12u);
    EXPECT_EQ(m.vertex_count(), 8u);
    EXPECT_EQ(m.report.format, fs::path(c.name).extension().string().substr(1));
    EXPECT_TRUE(m.report.closed);
    EXPECT_TRUE(m.report.outward);
    ASSERT_TRUE(m.report.volume_mm3.has_value());
    EXPECT_NEAR(*m.report.volume_mm3, 1000.0, 1e-9);
  }
}

TEST(MeshPlugin, ReadsExtensionAnswersAsLoadMeshReads) {
  for (const char* ext : {"stl", "ply", "glb", "gltf", "dae", "3mf", "obj", "off", ".stl", ".STL", "Obj", ".OFF"}) {
    EXPECT_TRUE(mesh::reads_extension(ext)) << ext;
  }
  for (const char* ext : {"png", "mtl", "xyz123", ".jpg", "", "."}) EXPECT_FALSE(mesh::reads_extension(ext)) << ext;
}

// The importer's own words, with the file's path, as the CLI prints them after "error: PATH: ":
// assimp's, and those of our code in the plugin (glTF 1.0 nodes).
TEST(MeshPlugin, TheImportersErrorsComeBackAsItWroteThem) {
  const std::string garbage = write_file("garbage.glb", std::string(3000, '\x7f'));
  EXPECT_EQ(refusal(garbage), "cannot read: No suitable reader found for the file format of file \"" + garbage + "\".");
  const std::string header_only = write_file("header_only.stl", cube_binary_stl().substr(0, 84));
  EXPECT_EQ(refusal(header_only),
            "cannot read: Failed to determine STL storage representation for " + header_only + ".");
  const std::string gltf1 = write_file("no_scene.gltf", R"({"asset": {"version": "1.0"}, "scene": "s", "scenes": {}})");
  EXPECT_EQ(refusal(gltf1), "glTF 1.0: scene \"s\" is missing");
  EXPECT_EQ(refusal((temp_dir() / "missing.stl").string()), "no such file");
}

// What the plugin's loader says when the file is not there, not a shared library, or another one.
TEST(MeshPlugin, PluginSymbolSaysWhyAPluginDoesNotLoad) {
  // A name that lies nowhere beside the binary, so that only the paths given here are tried.
  const std::string name = "hatch3d_no_such_plugin.so";
  const char* env = "HATCH3D_TEST_NO_SUCH_PLUGIN";
  std::string problem;
  ::unsetenv(env);
  EXPECT_EQ(core::plugin_symbol(name, env, "", "hatch3d_nothing_v1", problem), nullptr);
  EXPECT_EQ(problem, name + " is not installed");

  const std::string text = write_file("not_a_plugin.so", "this is text, not a shared library\n");
  ::setenv(env, text.c_str(), 1);
  EXPECT_EQ(core::plugin_symbol(name, env, "", "hatch3d_nothing_v1", problem), nullptr);
  EXPECT_EQ(problem.rfind(text + " does not load (", 0), 0u) << problem;

  ::setenv(env, HATCH3D_ASSIMP_PLUGIN_FILE, 1);  // a real plugin, asked for a symbol it lacks
  EXPECT_EQ(core::plugin_symbol(name, env, "", "hatch3d_nothing_v1", problem), nullptr);
  EXPECT_EQ(problem, std::string(HATCH3D_ASSIMP_PLUGIN_FILE) +
                         " is not the hatch3d plugin it is named after (no hatch3d_nothing_v1)");
  EXPECT_NE(core::plugin_symbol(name, env, "", "hatch3d_assimp_import_v1", problem), nullptr) << problem;
  ::unsetenv(env);
}

}  // namespace
}  // namespace hatch3d
