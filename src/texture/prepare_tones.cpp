// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <optional>

#include "core/error.h"
#include "texture/texture.h"

namespace hatch3d::texture {
namespace {

std::string texture_label(const mesh::TextureRef& texture, std::size_t index) {
  if (!texture.name.empty()) return texture.name;
  if (!texture.path.empty()) return texture.path;
  return "#" + std::to_string(index);
}

std::string material_label(const mesh::Material& material, std::size_t index) {
  return material.name.empty() ? "#" + std::to_string(index) : material.name;
}

// One decoding of one texture with one tint (white for textures no material tints).
struct Decoded {
  std::size_t texture;
  mesh::Rgba tint;
  std::optional<ToneImage> image;  // empty when the image could not be read
  std::string reason;
};

}  // namespace

MeshTones prepare_tones(const mesh::TexturedMesh& mesh, const ToneOptions& options) {
  MeshTones tones;
  tones.options = options;
  const std::size_t n_textures = mesh.textures.size();
  const std::size_t n_materials = mesh.materials.size();

  tones.textures.resize(n_textures);
  for (std::size_t k = 0; k < n_textures; ++k) {
    tones.textures[k].name = mesh.textures[k].name;
    tones.textures[k].path = mesh.textures[k].bytes.empty() ? mesh.textures[k].path : "";
  }

  // Each (texture, tint) pair is decoded once; a texture that fails once is not retried.
  std::vector<Decoded> decoded;
  std::vector<std::optional<std::string>> failure(n_textures);
  std::vector<bool> tried(n_textures, false);
  auto decode = [&](std::size_t k, const mesh::Rgba& tint) -> const Decoded& {
    for (const Decoded& d : decoded)
      if (d.texture == k && d.tint == tint) return d;
    Decoded d{k, tint, std::nullopt, {}};
    tried[k] = true;
    const mesh::TextureRef& ref = mesh.textures[k];
    if (failure[k]) {
      d.reason = *failure[k];
    } else if (!ref.exists) {
      d.reason = ref.path.empty() ? "no image data" : "file not found: " + ref.path;
    } else {
      try {
        d.image = load_tone_image(ref, options.source, tint);
      } catch (const std::bad_alloc&) {
        d.reason = "not enough memory to decode it";
      } catch (const InputError& e) {
        d.reason = e.reason();
      }
    }
    TextureInfo& info = tones.textures[k];
    if (d.image) {
      info.width = d.image->width;
      info.height = d.image->height;
      info.loaded = true;
    } else {
      failure[k] = d.reason;
    }
    decoded.push_back(std::move(d));
    return decoded.back();
  };

  tones.material_images.resize(n_materials);
  tones.material_tone.resize(n_materials);
  for (std::size_t m = 0; m < n_materials; ++m) {
    const mesh::Material& material = mesh.materials[m];
    tones.material_tone[m] = tone_of_color(material.base_color, options.source);
    if (material.texture < 0) continue;
    const auto k = static_cast<std::size_t>(material.texture);
    if (k >= n_textures) {
      tones.warnings.push_back("material " + material_label(material, m) + " refers to texture " +
                               std::to_string(k) + " which does not exist; it uses its base colour");
      continue;
    }
    const Decoded& d = decode(k, material.texture_tint);
    if (d.image) {
      tones.material_images[m] = *d.image;
    } else {
      tones.warnings.push_back("texture " + texture_label(mesh.textures[k], k) + ": " + d.reason +
                               "; material " + material_label(material, m) +
                               " uses its base colour");
    }
  }
  // Textures no material uses are read too, so that reports can give their sizes.
  for (std::size_t k = 0; k < n_textures; ++k) {
    if (tried[k]) continue;
    const Decoded& d = decode(k, {1.0, 1.0, 1.0, 1.0});
    if (!d.image)
      tones.warnings.push_back("texture " + texture_label(mesh.textures[k], k) + ": " + d.reason +
                               " (no material uses it)");
  }
  decoded.clear();

  const bool has_vertex_colors =
      !mesh.vertex_colors.empty() && mesh.vertex_colors.size() == mesh.positions.size();
  if (has_vertex_colors) {
    tones.vertex_tone.reserve(mesh.vertex_colors.size());
    // NaN marks a vertex without colour (a part of the file that had none): kept as NaN.
    for (const mesh::Rgba& c : mesh.vertex_colors)
      tones.vertex_tone.push_back(std::isnan(c[0]) ? std::nan("") : tone_of_color(c, options.source));
  } else if (!mesh.vertex_colors.empty()) {
    tones.warnings.push_back("vertex colours ignored: " + std::to_string(mesh.vertex_colors.size()) +
                             " colours for " + std::to_string(mesh.positions.size()) + " vertices");
  }

  const std::size_t n_triangles = mesh.triangles.size();
  tones.origin.resize(n_triangles);
  for (std::size_t t = 0; t < n_triangles; ++t) {
    const std::int32_t m = t < mesh.triangle_material.size() ? mesh.triangle_material[t] : -1;
    const bool has_material = m >= 0 && static_cast<std::size_t>(m) < n_materials;
    const bool has_uv = t < mesh.has_uv.size() && mesh.has_uv[t] && t < mesh.corner_uv.size();
    ToneOrigin origin;
    if (has_uv && has_material && has_pixels(tones.material_images[m])) {
      origin = ToneOrigin::texture;
      ++tones.stats.from_texture;
    } else if (has_vertex_colors && !std::isnan(tones.vertex_tone[mesh.triangles[t][0]]) &&
               !std::isnan(tones.vertex_tone[mesh.triangles[t][1]]) &&
               !std::isnan(tones.vertex_tone[mesh.triangles[t][2]])) {
      origin = ToneOrigin::vertex_color;
      ++tones.stats.from_vertex_color;
    } else if (has_material) {
      origin = ToneOrigin::base_color;
      ++tones.stats.from_base_color;
    } else {
      origin = ToneOrigin::default_grey;
      ++tones.stats.from_default_grey;
    }
    tones.origin[t] = origin;
  }
  // UVs with nothing to read them from and no colour either (an OBJ without its MTL): the whole
  // part would print in default_grey without a word. A texture named but unreadable has its own
  // warning above; faces with a material colour are taken as meant.
  bool texture_named = false;
  for (const mesh::Material& material : mesh.materials) texture_named = texture_named || material.texture >= 0;
  std::size_t grey_with_uv = 0;
  for (std::size_t t = 0; t < n_triangles; ++t) {
    grey_with_uv += t < mesh.has_uv.size() && mesh.has_uv[t] && tones.origin[t] == ToneOrigin::default_grey;
  }
  if (!texture_named && grey_with_uv > 0) {
    tones.warnings.push_back(std::to_string(grey_with_uv) + " of " + std::to_string(n_triangles) +
                             " faces have UVs but no material or image to read: they print in default_grey; give the "
                             "image with --texture IMG");
  }
  return tones;
}

}  // namespace hatch3d::texture
