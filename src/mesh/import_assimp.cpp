// SPDX-License-Identifier: GPL-3.0-or-later
// Every format but OBJ through assimp. Polygons are read untriangulated (we triangulate them
// the same way as OBJ's); node transforms are applied in double; points and lines are skipped.
// glTF 1.0 nodes take their matrices from read_gltf1_nodes (assimp 5.2 composes them wrongly).
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/commonMetaData.h>
#include <assimp/LogStream.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <filesystem>
#include <optional>
#include <set>

#include "core/error.h"
#include "internal/huge_pages.h"
#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

using Matrix = Matrix4;

Matrix to_double(const aiMatrix4x4& m) {
  return {{{m.a1, m.a2, m.a3, m.a4}, {m.b1, m.b2, m.b3, m.b4}, {m.c1, m.c2, m.c3, m.c4}, {m.d1, m.d2, m.d3, m.d4}}};
}

Matrix multiply(const Matrix& a, const Matrix& b) {
  Matrix r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

bool is_identity(const Matrix& m) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (m[i][j] != (i == j ? 1.0 : 0.0)) return false;
  return true;
}

double determinant3(const Matrix& m) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// Uncompressed embedded texels (ARGB8888) become a binary PPM that OpenImageIO can decode.
std::vector<unsigned char> texels_to_ppm(const aiTexture& texture) {
  const std::string header = "P6\n" + std::to_string(texture.mWidth) + " " + std::to_string(texture.mHeight) + "\n255\n";
  std::vector<unsigned char> bytes(header.begin(), header.end());
  const std::size_t n = std::size_t(texture.mWidth) * texture.mHeight;
  bytes.reserve(bytes.size() + 3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    bytes.push_back(texture.pcData[i].r);
    bytes.push_back(texture.pcData[i].g);
    bytes.push_back(texture.pcData[i].b);
  }
  return bytes;
}

// Collects assimp's warnings and errors during one import. Some importers (glTF among them)
// drop faces with out-of-range indices and only say so in the log.
class CollectingStream : public Assimp::LogStream {
 public:
  explicit CollectingStream(std::vector<std::string>& lines) : lines_(lines) {}
  void write(const char* message) override {
    std::string line(message);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    const auto colon = line.find(": ");  // drop assimp's "Warn,  T0: " prefix
    if (line.rfind("Warn", 0) == 0 || line.rfind("Error", 0) == 0) line = colon == std::string::npos ? line : line.substr(colon + 2);
    if (lines_.size() < 50) lines_.push_back(line);
  }

 private:
  std::vector<std::string>& lines_;
};

// The log as a scope: created for one import, destroyed after (assimp's logger is global).
class ImportLog {
 public:
  ImportLog() {
    Assimp::DefaultLogger::create(nullptr, Assimp::Logger::NORMAL, 0);
    Assimp::DefaultLogger::get()->attachStream(new CollectingStream(lines),
                                               Assimp::Logger::Warn | Assimp::Logger::Err);
  }
  ~ImportLog() { Assimp::DefaultLogger::kill(); }
  std::vector<std::string> lines;
};

bool says_index_out_of_range(const std::string& line) {
  return line.find("out of range") != std::string::npos || line.find("out-of-range") != std::string::npos || line.find("Invalid index") != std::string::npos ||
         line.find("outside the allowed range") != std::string::npos;
}

bool about_animation_only(const std::string& line) {
  std::string lower;
  for (char c : line) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* word : {"bone", "skeleton", "animation", "[smd/vta]"}) {
    if (lower.find(word) != std::string::npos) return true;
  }
  return false;
}

// Room for `triangles` (at least doubling, so that many small meshes do not copy the arrays
// once each), on huge pages: the first touch of fresh 4 KiB pages was most of an STL's import.
void reserve(TexturedMesh& m, std::size_t triangles) {
  if (triangles <= m.triangles.capacity()) return;
  triangles = std::max(triangles, 2 * m.triangles.capacity());
  reserve_on_huge_pages(m.triangles, triangles);
  reserve_on_huge_pages(m.corner_uv, triangles);
  reserve_on_huge_pages(m.has_uv, triangles);
  reserve_on_huge_pages(m.triangle_material, triangles);
  reserve_on_huge_pages(m.triangle_part, triangles);
}

// glTF gives colours linear; images and the rest of the mesh stage are sRGB-encoded.
double linear_to_srgb(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

Rgba encoded(const aiColor4D& c, bool linear) {
  if (!linear) return {c.r, c.g, c.b, c.a};
  return {linear_to_srgb(c.r), linear_to_srgb(c.g), linear_to_srgb(c.b), c.a};
}

struct SceneReader {
  const std::string& path;
  const aiScene& scene;
  TexturedMesh& out;
  std::string base_dir;
  bool linear_colors = false;     // glTF: colour factors and COLOR_0 are linear
  std::vector<int> material_map;  // assimp material -> our material (-1: the importer's default)
  std::size_t skipped_primitives = 0;
  std::vector<Vec3> corners;
  std::vector<std::array<std::uint32_t, 3>> local;
  const std::vector<Gltf1Node>* gltf1_nodes = nullptr;  // glTF 1.0: the nodes in read_node's order
  std::size_t next_gltf1_node = 0;

  // The node's local matrix: assimp's, or for glTF 1.0 the spec's, after checking that the two
  // walks meet the same node (ids longer than an aiString holds are not compared).
  Matrix local_matrix(const aiNode& node) {
    if (gltf1_nodes == nullptr) return to_double(node.mTransformation);
    const Gltf1Node* n = next_gltf1_node < gltf1_nodes->size() ? &(*gltf1_nodes)[next_gltf1_node++] : nullptr;
    if (n == nullptr || n->children != node.mNumChildren ||
        (n->id.size() < sizeof(node.mName.data) && n->id != node.mName.C_Str())) {
      throw InputError(path, "glTF 1.0: assimp's node tree differs from the file's at node \"" +
                                 std::string(node.mName.C_Str()) + "\"");
    }
    return n->local;
  }

  void read_materials() {
    for (unsigned i = 0; i < scene.mNumMaterials; ++i) {
      const aiMaterial& m = *scene.mMaterials[i];
      Material material;
      material.name = m.GetName().C_Str();
      aiColor4D color(1, 1, 1, 1);
      if (m.Get(AI_MATKEY_BASE_COLOR, color) != AI_SUCCESS) m.Get(AI_MATKEY_COLOR_DIFFUSE, color);
      float opacity = 1.0f;
      if (m.Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS) color.a = std::min(color.a, opacity);
      material.base_color = encoded(color, linear_colors);
      aiString texture_name;
      if (m.GetTexture(aiTextureType_BASE_COLOR, 0, &texture_name) == AI_SUCCESS ||
          m.GetTexture(aiTextureType_DIFFUSE, 0, &texture_name) == AI_SUCCESS) {
        material.texture = add_texture(texture_name.C_Str());
        if (linear_colors) material.texture_tint = material.base_color;  // glTF: texture x factor
      }
      const bool importer_default = material.name == AI_DEFAULT_MATERIAL_NAME && material.texture < 0;
      material_map.push_back(importer_default ? -1 : static_cast<int>(out.materials.size()));
      if (!importer_default) out.materials.push_back(std::move(material));
    }
  }

  int add_texture(const std::string& name) {
    TextureRef texture;
    texture.name = name;
    if (const aiTexture* embedded = scene.GetEmbeddedTexture(name.c_str())) {
      if (embedded->mHeight == 0) {  // compressed file data, mWidth bytes
        const auto* data = reinterpret_cast<const unsigned char*>(embedded->pcData);
        texture.bytes.assign(data, data + embedded->mWidth);
        texture.format_hint = embedded->achFormatHint;
      } else {
        texture.bytes = texels_to_ppm(*embedded);
        texture.format_hint = "ppm";
      }
      texture.exists = !texture.bytes.empty();
    } else {
      texture.path = resolve_texture_path(base_dir, name);
      texture.exists = !texture.path.empty();
      if (!texture.exists) texture.path = (std::filesystem::path(base_dir) / name).string();
    }
    for (std::size_t t = 0; t < out.textures.size(); ++t) {
      if (out.textures[t].name == texture.name && out.textures[t].path == texture.path) return static_cast<int>(t);
    }
    out.textures.push_back(std::move(texture));
    return static_cast<int>(out.textures.size() - 1);
  }

  void read_node(const aiNode& node, const Matrix& parent, std::set<const aiNode*>& ancestors) {
    if (!ancestors.insert(&node).second || ancestors.size() > 1024) {
      throw InputError(path, "the node hierarchy is cyclic or deeper than 1024 levels");
    }
    const Matrix transform = multiply(parent, local_matrix(node));
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
      if (node.mMeshes[i] >= scene.mNumMeshes) throw InputError(path, "a node refers to a missing mesh");
      read_mesh(*scene.mMeshes[node.mMeshes[i]], transform);
    }
    for (unsigned i = 0; i < node.mNumChildren; ++i) read_node(*node.mChildren[i], transform, ancestors);
    ancestors.erase(&node);
  }

  void read_mesh(const aiMesh& mesh, const Matrix& transform) {
    const std::size_t first = out.positions.size();
    const bool identity = is_identity(transform);
    const bool mirrored = determinant3(transform) < 0;
    out.report.file_vertices += mesh.mNumVertices;
    if (first + mesh.mNumVertices > out.positions.capacity()) {
      reserve_on_huge_pages(out.positions, std::max<std::size_t>(first + mesh.mNumVertices, 2 * out.positions.capacity()));
    }
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D& p = mesh.mVertices[i];
      Vec3 q{p.x, p.y, p.z};
      if (!identity) {
        Vec3 r{};
        for (int k = 0; k < 3; ++k) r[k] = transform[k][0] * q[0] + transform[k][1] * q[1] + transform[k][2] * q[2] + transform[k][3];
        q = r;
      }
      out.positions.push_back(q);
    }
    // Parts without colours get NaN: "no colour", so their faces fall back to their material.
    constexpr double none = std::numeric_limits<double>::quiet_NaN();
    if (mesh.HasVertexColors(0)) {
      out.vertex_colors.resize(first, Rgba{none, none, none, none});
      for (unsigned i = 0; i < mesh.mNumVertices; ++i) out.vertex_colors.push_back(encoded(mesh.mColors[0][i], linear_colors));
    } else if (!out.vertex_colors.empty()) {
      out.vertex_colors.resize(out.positions.size(), Rgba{none, none, none, none});
    }
    const bool has_uv = mesh.HasTextureCoords(0);
    const std::int32_t material =
        mesh.mMaterialIndex < material_map.size() ? material_map[mesh.mMaterialIndex] : -1;
    const auto part = static_cast<std::int32_t>(out.report.parts++);
    reserve(out, out.triangles.size() + mesh.mNumFaces);
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3) {
        ++skipped_primitives;
        continue;
      }
      ++out.report.file_faces;
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices) {
          throw InputError(path, "a face refers to vertex " + std::to_string(face.mIndices[k]) + " of a mesh with " +
                                     std::to_string(mesh.mNumVertices) + " vertices");
        }
      }
      local.clear();
      if (face.mNumIndices == 3) {
        local.push_back({0, 1, 2});
      } else {
        corners.clear();
        for (unsigned k = 0; k < face.mNumIndices; ++k) corners.push_back(out.positions[first + face.mIndices[k]]);
        triangulate_polygon(corners, local);
      }
      out.report.file_triangles += local.size();
      for (auto tri : local) {
        if (mirrored) std::swap(tri[1], tri[2]);
        std::array<std::uint32_t, 3> triangle{};
        std::array<Vec2, 3> uv{};
        for (int c = 0; c < 3; ++c) {
          const unsigned index = face.mIndices[tri[c]];
          triangle[c] = static_cast<std::uint32_t>(first + index);
          if (has_uv) uv[c] = {mesh.mTextureCoords[0][index].x, mesh.mTextureCoords[0][index].y};
        }
        out.triangles.push_back(triangle);
        out.corner_uv.push_back(uv);
        out.has_uv.push_back(has_uv ? 1 : 0);
        out.triangle_material.push_back(material);
        out.triangle_part.push_back(part);
      }
    }
  }
};

}  // namespace

FileConventions import_assimp(const std::string& path, TexturedMesh& out) {
  const std::string ext = lower_extension(path);
  const bool gltf = ext == "gltf" || ext == "glb";
  // Before assimp, which overflows its stack on a cyclic glTF 1.0 node tree.
  std::optional<std::vector<Gltf1Node>> gltf1_nodes;
  if (gltf) gltf1_nodes = read_gltf1_nodes(path, ext == "glb");
  Assimp::Importer importer;
  // Points and lines cannot be printed as surfaces; keep them out of the scene.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  ImportLog log;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(path, aiProcess_ValidateDataStructure | aiProcess_SortByPType);
  } catch (const std::bad_alloc&) {
    throw InputError(path, "the file declares more data than fits in memory");
  } catch (const std::exception& e) {
    throw InputError(path, std::string("cannot read: ") + e.what());
  }
  if (scene == nullptr) {
    std::string reason = importer.GetErrorString();
    if (reason.empty()) reason = "unknown error";
    reason = reason.substr(0, reason.find('\n'));
    throw InputError(path, "cannot read: " + reason);
  }
  std::set<std::string> said;
  for (const std::string& line : log.lines) {
    if (says_index_out_of_range(line)) throw InputError(path, "indices out of range: " + line);
    // Skeletons and animations are not printed: what assimp says of them does not concern the mesh.
    if (about_animation_only(line)) continue;
    if (said.insert(line).second) out.report.warnings.push_back(line);  // each line once
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mRootNode == nullptr) {
    throw InputError(path, "no faces (the file holds no complete mesh)");
  }

  // Which importer read the file: assimp's glTF 1.0 one records a version starting with "1".
  aiString version;
  const bool read_as_gltf1 = gltf && scene->mMetaData != nullptr &&
                             scene->mMetaData->Get(AI_METADATA_SOURCE_FORMAT_VERSION, version) && version.C_Str()[0] == '1';
  if (read_as_gltf1 && !gltf1_nodes) throw InputError(path, "glTF 1.0: cannot read the nodes' transforms from the JSON");

  SceneReader reader{path, *scene, out, std::filesystem::path(path).parent_path().string(), gltf,
                     {}, 0, {}, {}, read_as_gltf1 ? &*gltf1_nodes : nullptr, 0};
  reader.read_materials();
  std::set<const aiNode*> ancestors;
  Matrix identity{};
  for (int i = 0; i < 4; ++i) identity[i][i] = 1.0;
  reader.read_node(*scene->mRootNode, identity, ancestors);
  if (read_as_gltf1 && reader.next_gltf1_node != gltf1_nodes->size()) {
    throw InputError(path, "glTF 1.0: assimp's node tree has fewer nodes than the file's scene");
  }
  if (reader.skipped_primitives > 0) {
    out.report.warnings.push_back("skipped " + std::to_string(reader.skipped_primitives) + " points and lines");
  }
  if (out.triangles.empty()) throw InputError(path, "no faces");

  out.report.format = ext;
  // glTF fixes metres and Y up. assimp converts COLLADA to metres and Y up, FBX to Y up.
  if (ext == "gltf" || ext == "glb") return FileConventions{Unit::m, UpAxis::y};
  if (ext == "dae") return FileConventions{Unit::m, UpAxis::y};  // assimp applies <unit> to metres
  if (ext == "fbx") return FileConventions{Unit::mm, UpAxis::y};
  if (ext == "ac" || ext == "ac3d" || ext == "acc") return FileConventions{Unit::mm, UpAxis::y};  // AC3D: Y up by its spec
  return FileConventions{Unit::mm, UpAxis::z};
}

}  // namespace hatch3d::mesh::detail
