// SPDX-License-Identifier: GPL-3.0-or-later
// One image for a mesh whose UVs name none (a scan exported as OBJ without its MTL, a PLY with
// UVs): every face with UVs whose material has no texture reads it.
#include <filesystem>
#include <string>

#include "core/error.h"
#include "mesh/mesh.h"

namespace hatch3d::mesh {

std::size_t use_texture(TexturedMesh& mesh, const std::string& image_path, const std::string& origin) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(image_path, ec)) {
    throw InputError(origin, image_path + ": " + (std::filesystem::exists(image_path, ec) ? "not a file" : "no such file"));
  }
  const std::size_t n = mesh.triangles.size();
  std::size_t with_uv = 0;
  for (std::size_t t = 0; t < n; ++t) with_uv += t < mesh.has_uv.size() && mesh.has_uv[t];
  if (with_uv == 0) throw InputError(origin, "the mesh has no UVs to place " + image_path + " by");

  TextureRef texture;
  texture.name = image_path;
  texture.path = image_path;
  texture.exists = true;
  mesh.textures.push_back(std::move(texture));
  Material material;
  material.name = "--texture " + image_path;
  material.texture = static_cast<int>(mesh.textures.size() - 1);
  mesh.materials.push_back(std::move(material));
  const auto index = static_cast<std::int32_t>(mesh.materials.size() - 1);
  if (mesh.triangle_material.size() < n) mesh.triangle_material.resize(n, -1);
  std::size_t given = 0;
  for (std::size_t t = 0; t < n; ++t) {
    if (!mesh.has_uv[t]) continue;
    const std::int32_t m = mesh.triangle_material[t];
    const bool textured = m >= 0 && static_cast<std::size_t>(m) < mesh.materials.size() - 1 &&
                          mesh.materials[static_cast<std::size_t>(m)].texture >= 0;
    if (textured) continue;
    mesh.triangle_material[t] = index;
    ++given;
  }
  return given;
}

}  // namespace hatch3d::mesh
