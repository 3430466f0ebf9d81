// SPDX-License-Identifier: GPL-3.0-or-later
// encode_png. Input: an 8-bit image. Output: its PNG file's bytes.
// write_png. Input: an 8-bit image and a path. Output: the PNG file, whole or not at all.
//
// Encoded into memory first (libpng reports errors by longjmp, which must not cross C++
// frames with destructors), then written through a temporary renamed over the path. No time
// chunk and fixed compression settings: the same image gives the same bytes.
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "render/render.h"

namespace hatch3d::render {
namespace {

struct Writer {
  std::string bytes;
  char message[256] = "";
};

void on_error(png_structp png, png_const_charp message) {
  auto* w = static_cast<Writer*>(png_get_error_ptr(png));
  std::snprintf(w->message, sizeof w->message, "%s", message ? message : "PNG encoding failed");
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

void on_write(png_structp png, png_bytep data, png_size_t n) {
  static_cast<Writer*>(png_get_io_ptr(png))->bytes.append(reinterpret_cast<const char*>(data), n);
}

void on_flush(png_structp) {}

// Returns false (with w.message) on failure; no C++ object with a destructor lives in this frame
// across setjmp besides what the caller owns.
bool encode(const Image& image, const std::vector<png_bytep>& rows, Writer& w) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &w, on_error, on_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &w, on_write, on_flush);
  const int type = image.channels == 1   ? PNG_COLOR_TYPE_GRAY
                   : image.channels == 2 ? PNG_COLOR_TYPE_GRAY_ALPHA
                   : image.channels == 3 ? PNG_COLOR_TYPE_RGB
                                         : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8, type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_set_compression_level(png, 6);
  png_write_info(png, info);
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::string encode_png(const Image& image, const std::string& where) {
  if (image.width <= 0 || image.height <= 0 || image.channels < 1 || image.channels > 4 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                                 static_cast<std::size_t>(image.channels)) {
    throw InputError(where, "internal error: an image of inconsistent size");
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  const std::size_t stride = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.channels);
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = const_cast<png_bytep>(image.pixels.data() + y * stride);
  Writer w;
  if (!encode(image, rows, w)) throw InputError(where, std::string("cannot encode the PNG: ") + (w.message[0] ? w.message : "out of memory"));
  return std::move(w.bytes);
}

void write_png(const std::string& path, const Image& image) {
  const std::string bytes = encode_png(image, path);
  write_file_atomically(path, [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

}  // namespace hatch3d::render
