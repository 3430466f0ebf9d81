// SPDX-License-Identifier: GPL-3.0-or-later
// JPEG with libjpeg(-turbo): grey stays grey, colour comes as RGB, CMYK (Adobe's inverted
// convention when its marker says so) is converted to RGB. A truncated stream is an error,
// not the grey fill libjpeg would otherwise substitute.
#include <cstdio>  // jpeglib.h needs FILE

#include <jpeglib.h>
#include <jerror.h>

#include <csetjmp>
#include <vector>

#include "internal/image_decoders.h"

namespace hatch3d::texture::detail {
namespace {

struct ErrorManager {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = "";
};

void on_error(j_common_ptr info) {
  auto* errors = reinterpret_cast<ErrorManager*>(info->err);
  info->err->format_message(info, errors->message);
  std::longjmp(errors->jump, 1);
}

// Warnings are quiet, except a premature end of data, which means a truncated file.
void on_message(j_common_ptr info, int level) {
  if (level < 0 && info->err->msg_code == JWRN_JPEG_EOF) on_error(info);
}

struct JpegGuard {
  jpeg_decompress_struct info{};
  bool created = false;
  ~JpegGuard() {
    if (created) jpeg_destroy_decompress(&info);
  }
};

}  // namespace

bool decode_jpeg(ImageBytes bytes, ImageSink& sink) {
  if (bytes.size < 3 || bytes.data[0] != 0xFF || bytes.data[1] != 0xD8 || bytes.data[2] != 0xFF) return false;
  ErrorManager errors;
  JpegGuard guard;
  guard.info.err = jpeg_std_error(&errors.base);
  errors.base.error_exit = on_error;
  errors.base.emit_message = on_message;
  // Buffers live outside the setjmp frame, so a longjmp skips no destructor.
  std::vector<JSAMPLE> samples;
  std::vector<float> values;
  if (setjmp(errors.jump)) throw ImageError(errors.message);

  jpeg_decompress_struct& info = guard.info;
  jpeg_create_decompress(&info);
  guard.created = true;
  jpeg_mem_src(&info, bytes.data, static_cast<unsigned long>(bytes.size));
  jpeg_read_header(&info, TRUE);
  const bool cmyk = info.jpeg_color_space == JCS_CMYK || info.jpeg_color_space == JCS_YCCK;
  const bool inverted = cmyk && info.saw_Adobe_marker;
  info.out_color_space = cmyk ? JCS_CMYK : info.num_components == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_start_decompress(&info);

  ImageHeader h;
  h.width = static_cast<int>(info.output_width);
  h.height = static_cast<int>(info.output_height);
  h.channels = cmyk ? 3 : info.output_components;
  sink.header(h);
  samples.resize(std::size_t(info.output_width) * info.output_components);
  values.resize(std::size_t(h.width) * h.channels);
  while (info.output_scanline < info.output_height) {
    const int y = static_cast<int>(info.output_scanline);
    JSAMPROW row = samples.data();
    jpeg_read_scanlines(&info, &row, 1);
    if (cmyk) {
      for (int x = 0; x < h.width; ++x) {
        const JSAMPLE* p = samples.data() + 4 * std::size_t(x);
        const float k = (inverted ? p[3] : 255 - p[3]) / 255.0f;
        for (int c = 0; c < 3; ++c) values[3 * std::size_t(x) + c] = (inverted ? p[c] : 255 - p[c]) / 255.0f * k;
      }
    } else {
      for (std::size_t k = 0; k < values.size(); ++k) values[k] = samples[k] / 255.0f;
    }
    sink.row(y, values.data());
  }
  jpeg_finish_decompress(&info);
  return true;
}

}  // namespace hatch3d::texture::detail
