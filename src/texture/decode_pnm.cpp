// SPDX-License-Identifier: GPL-3.0-or-later
// Binary PGM (P5) and PPM (P6), 8 or 16 bits: what assimp's uncompressed embedded texels
// become, and a format simple tools write.
#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "internal/image_decoders.h"

namespace hatch3d::texture::detail {
namespace {

// The next header number, skipping white space and # comments; -1 when there is none.
long next_number(ImageBytes bytes, std::size_t& at) {
  while (at < bytes.size) {
    if (bytes.data[at] == '#') {
      while (at < bytes.size && bytes.data[at] != '\n') ++at;
    } else if (std::isspace(bytes.data[at])) {
      ++at;
    } else {
      break;
    }
  }
  long value = 0;
  std::size_t digits = 0;
  while (at < bytes.size && std::isdigit(bytes.data[at]) && digits < 9) {
    value = value * 10 + (bytes.data[at++] - '0');
    ++digits;
  }
  return digits == 0 || (at < bytes.size && std::isdigit(bytes.data[at])) ? -1 : value;
}

}  // namespace

bool decode_pnm(ImageBytes bytes, ImageSink& sink) {
  if (bytes.size < 2 || bytes.data[0] != 'P' || (bytes.data[1] != '5' && bytes.data[1] != '6')) return false;
  std::size_t at = 2;
  const long width = next_number(bytes, at);
  const long height = next_number(bytes, at);
  const long maxval = next_number(bytes, at);
  if (width <= 0 || height <= 0 || maxval <= 0 || maxval > 65535) throw ImageError("corrupt PNM header");
  if (at >= bytes.size || !std::isspace(bytes.data[at])) throw ImageError("corrupt PNM header");
  ++at;  // exactly one white space character before the samples

  ImageHeader h;
  h.width = static_cast<int>(width);
  h.height = static_cast<int>(height);
  h.channels = bytes.data[1] == '5' ? 1 : 3;
  const std::size_t sample_bytes = maxval > 255 ? 2 : 1;
  const std::size_t values_per_row = std::size_t(h.width) * h.channels;
  // Checked before the header reaches the sink, so a lying header allocates nothing.
  if ((bytes.size - at) / (values_per_row * sample_bytes) < std::size_t(h.height)) throw ImageError("file is truncated");
  sink.header(h);
  std::vector<float> values(values_per_row);
  const unsigned char* p = bytes.data + at;
  for (int y = 0; y < h.height; ++y) {
    for (std::size_t k = 0; k < values_per_row; ++k, p += sample_bytes) {
      const unsigned sample = sample_bytes == 2 ? unsigned(p[0]) << 8 | p[1] : p[0];
      values[k] = std::min(1.0f, static_cast<float>(sample) / static_cast<float>(maxval));
    }
    sink.row(y, values.data());
  }
  return true;
}

}  // namespace hatch3d::texture::detail
