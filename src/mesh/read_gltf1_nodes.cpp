// SPDX-License-Identifier: GPL-3.0-or-later
// glTF 1.0 node transforms as the spec composes them. assimp 5.2's glTF 1.0 importer multiplies
// a node's translation, scale and rotation as R·S·T where the spec says T·R·S, so every turned
// node lands elsewhere; import_assimp uses these matrices instead of assimp's.
//
// Input: the path of a .gltf file, or of a .glb file (glTF 1.0 binary, KHR_binary_glTF: a 20-byte
// header, then the JSON). Output: nothing when the file is not glTF 1.0, or when its JSON does
// not parse (assimp then says why); else its default scene's nodes as assimp 5.2 makes aiNodes of
// them: depth first, parent before children, the scene's nodes in order, under a synthetic
// "ROOT" when the scene has several, a node reached along two paths listed twice. Each with its
// id (the aiNode's name), its number of children and its local matrix in double, T·R·S from
// "translation", "rotation" (a quaternion x, y, z, w; normalised) and "scale", or "matrix"
// (column-major). Throws InputError for a transform that is not the right number of finite
// numbers, a zero quaternion, a missing node or scene, or a cyclic or too deep hierarchy (assimp
// 5.2 recurses on a cycle until its stack overflows).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

using nlohmann::json;

constexpr std::size_t kMaxDepth = 1024;             // as read_node's limit
constexpr std::size_t kMaxInstances = std::size_t{1} << 20;  // a shared node is one aiNode per path

// The member `key` of `object`, or null when `object` is not an object or has no such member.
const json* member(const json& object, const std::string& key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

std::uint32_t little_endian(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

// The JSON text, or nothing when the file is not one assimp's glTF 1.0 importer reads: a .glb
// whose header is not version 1 with JSON content (glTF 2.0, or broken: assimp decides).
std::optional<std::string> json_text(const std::string& path, bool binary) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;  // assimp says it cannot open the file
  if (!binary) return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  unsigned char header[20];
  if (!in.read(reinterpret_cast<char*>(header), sizeof header)) return std::nullopt;
  // Magic, version 1, content format 0 (JSON), and a JSON length that fits in the file.
  if (std::string_view(reinterpret_cast<const char*>(header), 4) != "glTF" || little_endian(header + 4) != 1 ||
      little_endian(header + 16) != 0 || sizeof header + std::uint64_t{little_endian(header + 12)} > size) {
    return std::nullopt;
  }
  std::string text(little_endian(header + 12), '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(text.size()))) return std::nullopt;
  while (!text.empty() && text.back() == '\0') text.pop_back();  // padding some writers use; assimp stops at it
  return text;
}

// assimp's rule: asset.version, a string or a number, starts with "1"; a .glb's header says 1
// unless the JSON says otherwise.
bool is_version_1(const json& doc, bool binary) {
  const json* asset = member(doc, "asset");
  const json* version = asset != nullptr ? member(*asset, "version") : nullptr;
  if (version != nullptr && version->is_string()) return version->get<std::string>().rfind('1', 0) == 0;
  if (version != nullptr && version->is_number()) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.1f", version->get<double>());
    return buffer[0] == '1';
  }
  return binary;
}

struct Reader {
  const std::string& path;
  const json& nodes;  // the "nodes" object, or null
  std::vector<Gltf1Node>& out;
  std::set<std::string_view> ancestors;

  [[noreturn]] void fail(const std::string& reason) const { throw InputError(path, "glTF 1.0: " + reason); }

  const json& node(const std::string& id) const {
    const json* n = member(nodes, id);
    if (n == nullptr) fail("node \"" + id + "\" is missing");
    if (!n->is_object()) fail("node \"" + id + "\" is not an object");
    return *n;
  }

  // The string entries of an array member (assimp skips the others).
  static std::vector<std::string> ids(const json& object, const char* key) {
    std::vector<std::string> result;
    const json* array = member(object, key);
    if (array == nullptr || !array->is_array()) return result;
    for (const json& e : *array) {
      if (e.is_string()) result.push_back(e.get<std::string>());
    }
    return result;
  }

  // The member `key` of node `n` (present) as `count` finite numbers.
  std::vector<double> numbers(const std::string& id, const json& n, const char* key, std::size_t count) const {
    const json& value = *member(n, key);
    std::vector<double> v;
    if (value.is_array() && value.size() == count) {
      for (const json& e : value) {
        if (!e.is_number() || !std::isfinite(e.get<double>())) break;
        v.push_back(e.get<double>());
      }
    }
    if (v.size() != count) fail("node \"" + id + "\": " + key + " must be " + std::to_string(count) + " finite numbers");
    return v;
  }

  Matrix4 local_matrix(const std::string& id, const json& n) const {
    Matrix4 m{};
    if (n.contains("matrix")) {
      const std::vector<double> v = numbers(id, n, "matrix", 16);
      for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) m[row][col] = v[4 * col + row];
      return m;
    }
    const std::vector<double> t = n.contains("translation") ? numbers(id, n, "translation", 3) : std::vector<double>{0, 0, 0};
    const std::vector<double> q = n.contains("rotation") ? numbers(id, n, "rotation", 4) : std::vector<double>{0, 0, 0, 1};
    const std::vector<double> s = n.contains("scale") ? numbers(id, n, "scale", 3) : std::vector<double>{1, 1, 1};
    const double norm2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (!(norm2 > 0) || !std::isfinite(norm2)) fail("node \"" + id + "\": rotation is not a quaternion (its length is 0)");
    // The rotation of q / |q| (k = 2 / |q|^2): files round their quaternions to float; no
    // rotation, and half turns about an axis (one component 1), come out exact.
    const double k = 2 / norm2, x = q[0], y = q[1], z = q[2], w = q[3];
    const double r[3][3] = {{1 - k * (y * y + z * z), k * (x * y - z * w), k * (x * z + y * w)},
                            {k * (x * y + z * w), 1 - k * (x * x + z * z), k * (y * z - x * w)},
                            {k * (x * z - y * w), k * (y * z + x * w), 1 - k * (x * x + y * y)}};
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) m[row][col] = r[row][col] * s[col];  // R·S
      m[row][3] = t[row];                                                   // then T
    }
    m[3][3] = 1;
    return m;
  }

  void walk(const std::string& id) {
    if (ancestors.count(id) != 0) fail("the node hierarchy is cyclic (node \"" + id + "\" is its own ancestor)");
    if (ancestors.size() >= kMaxDepth) fail("the node hierarchy is deeper than " + std::to_string(kMaxDepth) + " levels");
    if (out.size() >= kMaxInstances) fail("more than " + std::to_string(kMaxInstances) + " node instances");
    const json& n = node(id);
    const std::vector<std::string> children = ids(n, "children");
    out.push_back({id, children.size(), local_matrix(id, n)});
    const auto self = ancestors.insert(id).first;
    for (const std::string& child : children) walk(child);
    ancestors.erase(self);
  }
};

}  // namespace

std::optional<std::vector<Gltf1Node>> read_gltf1_nodes(const std::string& path, bool binary) {
  const std::optional<std::string> text = json_text(path, binary);
  if (!text) return std::nullopt;
  const json doc = json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object() || !is_version_1(doc, binary)) return std::nullopt;

  std::vector<Gltf1Node> out;
  const json* scene_id = member(doc, "scene");
  if (scene_id == nullptr || !scene_id->is_string()) return out;  // no scene: assimp makes no nodes
  const std::string name = scene_id->get<std::string>();
  const json* scenes = member(doc, "scenes");
  const json* scene = scenes != nullptr ? member(*scenes, name) : nullptr;
  if (scene == nullptr || !scene->is_object()) throw InputError(path, "glTF 1.0: scene \"" + name + "\" is missing");
  const json* nodes = member(doc, "nodes");
  if (nodes != nullptr && !nodes->is_object()) throw InputError(path, "glTF 1.0: \"nodes\" is not an object");
  static const json none;
  Reader reader{path, nodes != nullptr ? *nodes : none, out, {}};

  const std::vector<std::string> roots = Reader::ids(*scene, "nodes");
  Matrix4 identity{};
  for (int i = 0; i < 4; ++i) identity[i][i] = 1;
  if (roots.size() > 1) out.push_back({"ROOT", roots.size(), identity});
  for (const std::string& root : roots) reader.walk(root);
  return out;
}

}  // namespace hatch3d::mesh::detail
