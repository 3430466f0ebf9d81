// SPDX-License-Identifier: GPL-3.0-or-later
// Input: the bytes of a TGA or BMP that decode_tga or decode_bmp has checked (header consistent,
// every pixel's bytes present), and the layout the check expects. Output: the header, then every
// row from the top as 8-bit values / 255 (exactly as OpenImageIO scales them), to the sink.
// Decoded by Debian's libstb (stb_image).
#include <stb_image.h>

#include <climits>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "internal/image_decoders.h"

namespace hatch3d::texture::detail {
namespace {

struct StbFree {
  void operator()(stbi_uc* pixels) const { stbi_image_free(pixels); }
};

ImageError stb_error() {
  const char* reason = stbi_failure_reason();
  return ImageError(reason && *reason ? reason : "stb_image could not decode the image");
}

}  // namespace

void decode_with_stb(ImageBytes bytes, const StbLayout& layout, ImageSink& sink) {
  if (bytes.size > std::size_t(INT_MAX)) throw ImageError("file is larger than 2 GB");
  const int size = static_cast<int>(bytes.size);
  int width = 0, height = 0, channels = 0;
  // stb_image reads the header first, so the sink (check_header) refuses a lying size before
  // stb allocates anything for it.
  if (!stbi_info_from_memory(bytes.data, size, &width, &height, &channels)) throw stb_error();
  height = std::abs(height);  // stb's BMP header reader gives a top-down BMP's height as stored
  if (width != layout.width || height != layout.height || channels < 1 || channels > 4) {
    throw ImageError("stb_image reads the header otherwise (" + std::to_string(width) + " x " +
                     std::to_string(height) + ", " + std::to_string(channels) + " channels)");
  }
  const int stored = channels;
  const ImageHeader header{width, height, stored, false};
  sink.header(header);
  check_header(header, "an image");  // the limit, also for a sink that does not check

  // TGA and BMP hold at most 8 bits a channel (stb refuses BMP masks wider than 8 bits; 15/16-bit
  // TGA colour is 5 bits a channel and goes to OpenImageIO, see decode_tga.cpp): stb's 8-bit
  // loader keeps every stored value, its 16-bit one would only scale them by 257.
  // Channels as stored (no conversion asked), alpha as stored: stb premultiplies nothing here.
  std::unique_ptr<stbi_uc, StbFree> pixels(stbi_load_from_memory(bytes.data, size, &width, &height, &channels, 0));
  if (!pixels) throw stb_error();
  if (width != layout.width || height != layout.height || channels != stored) {
    throw ImageError("stb_image decoded another layout than its header says");
  }

  // stb puts the file's first row where the origin says (TGA bottom-left or top-left, BMP
  // bottom-up or top-down): rows come out from the top. It ignores TGA's right-to-left flag,
  // which `mirror` undoes here.
  //
  // Each value times the float nearest 1/255, as OpenImageIO converts 8-bit values (not / 255,
  // as decode_png does, which differs by one ulp for 126 of the 256 values): TGA and BMP
  // textures keep the very floats, and so the tones and G-code, they had when OpenImageIO read
  // them (the duck's G-code changes in 9 layers on one-ulp tone differences otherwise).
  constexpr float kScale = 1.0f / 255.0f;
  std::vector<float> values(std::size_t(width) * stored);
  const std::size_t stride = std::size_t(width) * stored;
  for (int y = 0; y < height; ++y) {
    const stbi_uc* row = pixels.get() + std::size_t(y) * stride;
    float* out = values.data();
    for (int x = 0; x < width; ++x) {
      const stbi_uc* p = row + std::size_t(layout.mirror ? width - 1 - x : x) * stored;
      for (int c = 0; c < stored; ++c) *out++ = p[c] * kScale;
    }
    sink.row(y, values.data());
  }
}

}  // namespace hatch3d::texture::detail
