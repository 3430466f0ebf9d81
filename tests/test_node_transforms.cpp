// SPDX-License-Identifier: GPL-3.0-or-later
// Node transforms: tetrahedra under nodes with a translation, a quarter turn and a non-uniform
// scale land where the format's spec puts them. glTF 1.0 and 2.0 compose T·R·S (a child inside
// its parent); COLLADA composes a node's elements in document order. Every expected corner is
// worked out by hand below; the wrong orders (assimp 5.2's R·S·T for glTF 1.0) put them elsewhere.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "mesh/mesh.h"
#include "obj_text.h"

namespace hatch3d {
namespace {

using nlohmann::json;
using Points = std::vector<mesh::Vec3>;

// The file's coordinates as they are: no unit change, no turn, no centring or placing.
mesh::LoadOptions as_in_file() {
  mesh::LoadOptions o;
  o.unit = mesh::Unit::mm;
  o.up = mesh::UpAxis::z;
  o.center = false;
  o.place_on_plate = false;
  return o;
}

// The tetrahedron (0,0,0) (1,0,0) (0,1,0) (0,0,1), outward: 4 float positions, 12 uint16 indices.
std::string tetra_bytes() {
  const float positions[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::uint16_t indices[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  std::string bytes(sizeof positions + sizeof indices, '\0');
  std::memcpy(bytes.data(), positions, sizeof positions);  // glTF is little-endian, as is this host
  std::memcpy(bytes.data() + sizeof positions, indices, sizeof indices);
  return bytes;
}

std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = std::uint32_t(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= std::uint32_t(static_cast<unsigned char>(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? digits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? digits[v & 63] : '=';
  }
  return out;
}

const double kHalfSqrt2 = std::sqrt(0.5);  // quaternion components of a quarter turn

// Node a: T (10,0,0), a quarter turn about Z, S (2,3,4). Node b: T (0,0,5), a quarter turn
// about X, S (1,2,3). Node c: b's transform, as a child of a.
json node_a() { return {{"translation", {10, 0, 0}}, {"rotation", {0, 0, kHalfSqrt2, kHalfSqrt2}}, {"scale", {2, 3, 4}}}; }
json node_b() { return {{"translation", {0, 0, 5}}, {"rotation", {kHalfSqrt2, 0, 0, kHalfSqrt2}}, {"scale", {1, 2, 3}}}; }

// By hand, S then R then T on the four corners.
// a: S (0,0,0) (2,0,0) (0,3,0) (0,0,4); Rz (x,y) -> (-y,x): (0,0,0) (0,2,0) (-3,0,0) (0,0,4); + (10,0,0).
const Points kA = {{10, 0, 0}, {10, 2, 0}, {7, 0, 0}, {10, 0, 4}};
// b: S (0,0,0) (1,0,0) (0,2,0) (0,0,3); Rx (y,z) -> (-z,y): (0,0,0) (1,0,0) (0,0,2) (0,-3,0); + (0,0,5).
const Points kB = {{0, 0, 5}, {1, 0, 5}, {0, 0, 7}, {0, -3, 5}};
// c = a's transform applied to kB: S (0,0,20) (2,0,20) (0,0,28) (0,-9,20); Rz: (0,0,20) (0,2,20)
// (0,0,28) (9,0,20); + (10,0,0).
const Points kC = {{10, 0, 20}, {10, 2, 20}, {10, 0, 28}, {19, 0, 20}};

// glTF 1.0: dictionaries keyed by id. Scene nodes a (with child c) and b.
json gltf1(const std::string& buffer_id, const json& buffer) {
  const json primitive = {{"attributes", {{"POSITION", "pos"}}}, {"indices", "idx"}, {"mode", 4}};
  json nodes = {{"a", node_a()}, {"b", node_b()}, {"c", node_b()}};
  for (auto& [id, node] : nodes.items()) node["meshes"] = {"m"};
  nodes["a"]["children"] = {"c"};
  return {{"asset", {{"version", "1.0"}}},
          {"scene", "s"},
          {"scenes", {{"s", {{"nodes", {"a", "b"}}}}}},
          {"nodes", nodes},
          {"meshes", {{"m", {{"primitives", json::array({primitive})}}}}},
          {"accessors",
           {{"pos", {{"bufferView", "v0"}, {"byteOffset", 0}, {"byteStride", 12}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}}},
            {"idx", {{"bufferView", "v1"}, {"byteOffset", 0}, {"componentType", 5123}, {"count", 12}, {"type", "SCALAR"}}}}},
          {"bufferViews",
           {{"v0", {{"buffer", buffer_id}, {"byteOffset", 0}, {"byteLength", 48}, {"target", 34962}}},
            {"v1", {{"buffer", buffer_id}, {"byteOffset", 48}, {"byteLength", 24}, {"target", 34963}}}}},
          {"buffers", {{buffer_id, buffer}}}};
}

json gltf1_embedded() {
  return gltf1("buf", {{"uri", "data:application/octet-stream;base64," + base64(tetra_bytes())}, {"byteLength", 72}, {"type", "arraybuffer"}});
}

std::string little_endian(std::uint32_t v) {
  return {static_cast<char>(v & 255), static_cast<char>((v >> 8) & 255), static_cast<char>((v >> 16) & 255),
          static_cast<char>(v >> 24)};
}

// glTF 1.0 binary (KHR_binary_glTF): a 20-byte header, the JSON, then the body "binary_glTF".
std::string glb1() {
  json g = gltf1("binary_glTF", {{"uri", "data:,"}, {"byteLength", 72}, {"type", "arraybuffer"}});
  g["extensionsUsed"] = {"KHR_binary_glTF"};
  std::string text = g.dump();
  while (text.size() % 4 != 0) text += ' ';
  const std::string body = tetra_bytes();
  return "glTF" + little_endian(1) + little_endian(static_cast<std::uint32_t>(20 + text.size() + body.size())) +
         little_endian(static_cast<std::uint32_t>(text.size())) + little_endian(0) + text + body;
}

// The distinct corners of part `part`'s triangles.
Points part_corners(const mesh::TexturedMesh& m, std::int32_t part) {
  Points points;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (m.triangle_part[t] != part) continue;
    for (std::uint32_t v : m.triangles[t]) {
      bool seen = false;
      for (const auto& p : points) seen = seen || p == m.positions[v];
      if (!seen) points.push_back(m.positions[v]);
    }
  }
  return points;
}

// Each part holds exactly the expected corners (in any order), to float precision.
void expect_parts(const mesh::TexturedMesh& m, const std::vector<Points>& expected) {
  ASSERT_EQ(m.report.parts, expected.size());
  for (std::size_t part = 0; part < expected.size(); ++part) {
    const Points got = part_corners(m, static_cast<std::int32_t>(part));
    EXPECT_EQ(got.size(), expected[part].size()) << "part " << part;
    for (const auto& e : expected[part]) {
      bool found = false;
      for (const auto& g : got) {
        found = found || (std::abs(g[0] - e[0]) < 1e-5 && std::abs(g[1] - e[1]) < 1e-5 && std::abs(g[2] - e[2]) < 1e-5);
      }
      EXPECT_TRUE(found) << "part " << part << ": no corner at " << e[0] << " " << e[1] << " " << e[2]
                         << "; it has " << [&] {
                              std::string s;
                              for (const auto& g : got) s += " (" + std::to_string(g[0]) + " " + std::to_string(g[1]) + " " + std::to_string(g[2]) + ")";
                              return s;
                            }();
    }
  }
}

// Part order: a's mesh, then its child c, then b (depth first, as the file lists them).
TEST(NodeTransforms, Gltf1ComposesTranslationRotationScale) {
  expect_parts(mesh::load_mesh(test::write_temp("two.gltf", gltf1_embedded().dump()), as_in_file()), {kA, kC, kB});
}

TEST(NodeTransforms, Gltf1BinaryComposesTranslationRotationScale) {
  expect_parts(mesh::load_mesh(test::write_temp("two.glb", glb1()), as_in_file()), {kA, kC, kB});
}

// A node's matrix is column-major: translation in elements 12..14.
TEST(NodeTransforms, Gltf1MatrixIsColumnMajor) {
  json g = gltf1_embedded();
  g["nodes"]["b"] = {{"meshes", {"m"}}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2, 0, 0, 10, 0, 1}}};
  expect_parts(mesh::load_mesh(test::write_temp("matrix.gltf", g.dump()), as_in_file()),
               {kA, kC, {{0, 10, 0}, {1, 10, 0}, {0, 11, 0}, {0, 10, 2}}});
}

// Without a rotation, or with only a translation and a turn, the node still lands per the spec.
TEST(NodeTransforms, Gltf1PartialTransforms) {
  json g = gltf1_embedded();
  g["nodes"]["a"].erase("rotation");  // T S: (10,0,0) (12,0,0) (10,3,0) (10,0,4)
  g["nodes"]["b"].erase("scale");     // T R: Rx (0,0,0) (1,0,0) (0,0,1) (0,-1,0) + (0,0,5)
  g["nodes"]["a"]["children"] = json::array();
  expect_parts(mesh::load_mesh(test::write_temp("partial.gltf", g.dump()), as_in_file()),
               {{{10, 0, 0}, {12, 0, 0}, {10, 3, 0}, {10, 0, 4}}, {{0, 0, 5}, {1, 0, 5}, {0, 0, 6}, {0, -1, 5}}});
}

// A malformed transform, node list or JSON is a one-line InputError naming the file, not a crash.
TEST(NodeTransforms, Gltf1MalformedNodesAreInputErrors) {
  const auto expect_error = [](const std::string& name, const json& g, const std::string& says) {
    const std::string path = test::write_temp(name, g.dump());
    try {
      mesh::load_mesh(path, as_in_file());
      ADD_FAILURE() << name << " loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), path);
      EXPECT_NE(e.reason().find(says), std::string::npos) << e.reason();
      EXPECT_EQ(e.reason().find('\n'), std::string::npos) << e.reason();
    }
  };
  json g = gltf1_embedded();
  g["nodes"]["a"]["translation"] = {1, 2};
  expect_error("short.gltf", g, "translation");
  g = gltf1_embedded();
  g["nodes"]["b"]["rotation"] = {0, 0, "x", 1};
  expect_error("text.gltf", g, "rotation");
  g = gltf1_embedded();
  g["nodes"]["b"]["rotation"] = {0, 0, 0, 0};
  expect_error("zero.gltf", g, "rotation");
  g = gltf1_embedded();
  g["nodes"]["b"]["matrix"] = {1, 0, 0};
  expect_error("matrix.gltf", g, "matrix");
  g = gltf1_embedded();
  g["nodes"]["c"]["children"] = {"a"};  // a -> c -> a: assimp 5.2 recurses until the stack overflows
  expect_error("cycle.gltf", g, "cyclic");
  g = gltf1_embedded();
  g["nodes"]["a"]["children"] = {"nowhere"};
  expect_error("missing.gltf", g, "nowhere");
  g = gltf1_embedded();
  g["nodes"] = json::array();
  expect_error("array.gltf", g, "nodes");

  const std::string broken = test::write_temp("broken.gltf", gltf1_embedded().dump().substr(0, 200));
  try {
    mesh::load_mesh(broken, as_in_file());
    ADD_FAILURE() << "broken.gltf loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.reason().find('\n'), std::string::npos) << e.reason();
  }
}

// glTF 2.0: arrays indexed by number; the same scene (assimp composes it right).
TEST(NodeTransforms, Gltf2ComposesTranslationRotationScale) {
  json a = node_a(), b = node_b(), c = node_b();
  for (json* n : {&a, &b, &c}) (*n)["mesh"] = 0;
  a["children"] = {2};
  const json primitive = {{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", 4}};
  const json positions = {{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 1}}};
  const json indices = {{"bufferView", 1}, {"componentType", 5123}, {"count", 12}, {"type", "SCALAR"}};
  const json buffer = {{"uri", "data:application/octet-stream;base64," + base64(tetra_bytes())}, {"byteLength", 72}};
  const json g = {{"asset", {{"version", "2.0"}}},
                  {"scene", 0},
                  {"scenes", json::array({{{"nodes", {0, 1}}}})},
                  {"nodes", {a, b, c}},
                  {"meshes", json::array({{{"primitives", json::array({primitive})}}})},
                  {"accessors", {positions, indices}},
                  {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}}, {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 24}}}},
                  {"buffers", json::array({buffer})}};
  expect_parts(mesh::load_mesh(test::write_temp("two2.gltf", g.dump()), as_in_file()), {kA, kC, kB});
}

// COLLADA: node a lists translate, rotate, scale (T·R·S, as kA); node b lists them the other way
// round, scale, rotate, translate (S·R·T: T first). By hand for b: + (0,0,5): (0,0,5) (1,0,5)
// (0,1,5) (0,0,6); Rx: (0,-5,0) (1,-5,0) (0,-5,1) (0,-6,0); S (1,2,3): (0,-10,0) (1,-10,0)
// (0,-10,3) (0,-12,0). Node c, child of a, lists b's elements as T R S (kC).
TEST(NodeTransforms, ColladaComposesElementsInDocumentOrder) {
  const std::string dae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Y_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tetra" name="tetra"><mesh>
      <source id="tetra-pos">
        <float_array id="tetra-pos-array" count="12">0 0 0 1 0 0 0 1 0 0 0 1</float_array>
        <technique_common><accessor source="#tetra-pos-array" count="4" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="tetra-vtx"><input semantic="POSITION" source="#tetra-pos"/></vertices>
      <triangles count="4"><input semantic="VERTEX" source="#tetra-vtx" offset="0"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="a" name="a">
        <translate>10 0 0</translate><rotate>0 0 1 90</rotate><scale>2 3 4</scale>
        <instance_geometry url="#tetra"/>
        <node id="c" name="c">
          <translate>0 0 5</translate><rotate>1 0 0 90</rotate><scale>1 2 3</scale>
          <instance_geometry url="#tetra"/>
        </node>
      </node>
      <node id="b" name="b">
        <scale>1 2 3</scale><rotate>1 0 0 90</rotate><translate>0 0 5</translate>
        <instance_geometry url="#tetra"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
  expect_parts(mesh::load_mesh(test::write_temp("two.dae", dae), as_in_file()),
               {kA, kC, {{0, -10, 0}, {1, -10, 0}, {0, -10, 3}, {0, -12, 0}}});
}

}  // namespace
}  // namespace hatch3d
