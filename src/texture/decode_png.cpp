// SPDX-License-Identifier: GPL-3.0-or-later
// PNG with libpng: palette, low bit depths and tRNS expanded; 16-bit kept; no gamma applied
// (values as stored, as OpenImageIO reads them).
#include <cmath>
#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

#include "internal/image_decoders.h"

namespace hatch3d::texture::detail {
namespace {

struct Reader {
  ImageBytes bytes;
  std::size_t at = 0;
  char message[256] = "";
};

void on_error(png_structp png, png_const_charp message) {
  auto* reader = static_cast<Reader*>(png_get_error_ptr(png));
  std::snprintf(reader->message, sizeof reader->message, "%s", message ? message : "corrupt PNG");
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}  // stay quiet: the result is what counts

void on_read(png_structp png, png_bytep out, png_size_t n) {
  auto* reader = static_cast<Reader*>(png_get_io_ptr(png));
  if (reader->bytes.size - reader->at < n) png_error(png, "file is truncated");
  std::memcpy(out, reader->bytes.data + reader->at, n);
  reader->at += n;
}

// Owns libpng's structures on every way out: return, longjmp back to setjmp, or a C++ exception.
struct PngGuard {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngGuard() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

}  // namespace

bool decode_png(ImageBytes bytes, ImageSink& sink) {
  if (bytes.size < 8 || png_sig_cmp(bytes.data, 0, 8) != 0) return false;
  Reader reader{bytes};
  PngGuard guard;
  guard.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &reader, on_error, on_warning);
  if (!guard.png) throw ImageError("out of memory");
  guard.info = png_create_info_struct(guard.png);
  if (!guard.info) throw ImageError("out of memory");
  // Buffers live outside the setjmp frame, so a longjmp skips no destructor.
  std::vector<unsigned char> rows;
  std::vector<float> values;
  std::vector<png_bytep> pointers;
  if (setjmp(png_jmpbuf(guard.png))) throw ImageError(reader.message);

  png_structp png = guard.png;
  png_set_read_fn(png, &reader, on_read);
  png_set_user_limits(png, 1u << 20, 1u << 20);  // the sink refuses large images with a clear reason
  png_read_info(png, guard.info);
  png_set_expand(png);  // palette -> RGB, grey < 8 bits -> 8 bits, tRNS -> alpha
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, guard.info);

  ImageHeader h;
  h.width = static_cast<int>(png_get_image_width(png, guard.info));
  h.height = static_cast<int>(png_get_image_height(png, guard.info));
  h.channels = png_get_channels(png, guard.info);
  const int depth = png_get_bit_depth(png, guard.info);
  if (h.channels < 1 || h.channels > 4 || (depth != 8 && depth != 16)) throw ImageError("unsupported PNG layout");
  double file_gamma = 0;
  h.linear = !png_get_valid(png, guard.info, PNG_INFO_sRGB) && !png_get_valid(png, guard.info, PNG_INFO_iCCP) &&
             png_get_gAMA(png, guard.info, &file_gamma) && std::abs(file_gamma - 1.0) < 0.01;
  sink.header(h);

  const std::size_t row_bytes = png_get_rowbytes(png, guard.info);
  const std::size_t values_per_row = std::size_t(h.width) * h.channels;
  // Interlaced images arrive in passes over the whole image; the others row by row.
  rows.resize(row_bytes * (passes > 1 ? std::size_t(h.height) : 1));
  values.resize(values_per_row);
  auto send = [&](int y, const unsigned char* row) {
    if (depth == 8) {
      for (std::size_t k = 0; k < values_per_row; ++k) values[k] = row[k] / 255.0f;
    } else {
      for (std::size_t k = 0; k < values_per_row; ++k) values[k] = (row[2 * k] << 8 | row[2 * k + 1]) / 65535.0f;
    }
    sink.row(y, values.data());
  };
  if (passes > 1) {
    pointers.resize(static_cast<std::size_t>(h.height));
    for (int y = 0; y < h.height; ++y) pointers[y] = rows.data() + std::size_t(y) * row_bytes;
    png_read_image(png, pointers.data());
    for (int y = 0; y < h.height; ++y) send(y, pointers[y]);
  } else {
    for (int y = 0; y < h.height; ++y) {
      png_read_row(png, rows.data(), nullptr);
      send(y, rows.data());
    }
  }
  return true;
}

}  // namespace hatch3d::texture::detail
