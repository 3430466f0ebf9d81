// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a file's bytes. Output: a Windows BMP to the sink through stb_image, or false when the
// bytes are not a BMP ("BM") or are a variant left to OpenImageIO. Read here: 1, 4 and 8-bit
// palettes (as RGB), 16-bit (5-5-5, or the masks of BI_BITFIELDS), 24-bit, 32-bit, bottom-up or
// top-down, with the Windows 3 (40-byte), 4 (108) and 5 (124) headers and OS/2's 12-byte one.
//
// Left to OpenImageIO (false), as stb_image does not read them or reads them wrongly: RLE4, RLE8
// and other compressions, the 52, 56 and 64-byte headers (stb reads a 56-byte header's masks
// from past its end), OS/2 files of other depths than 24 (stb counts 4 palette entries too few
// and has no 32-bit masks there), pixels that do not start right after the header or palette
// (stb cannot skip a gap), and more than 256 palette entries (stb counts a gap as entries).
//
// Alpha, as stb_image gives it: the bits of the alpha mask (32-bit BI_RGB: the fourth byte),
// except that a BI_RGB image whose fourth byte is 0 everywhere is opaque: Windows 3 calls that
// byte reserved and writers leave it 0 (OpenImageIO gave such an image alpha 0).
#include <cstdint>
#include <string>

#include "internal/image_decoders.h"

namespace hatch3d::texture::detail {
namespace {

std::uint32_t le16(const unsigned char* p) { return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8; }
std::uint32_t le32(const unsigned char* p) { return le16(p) | le16(p + 2) << 16; }

// stb_image looks a colour index up without checking it against the palette's size (its table
// past the file's entries is not initialised): an index beyond the palette is refused here.
void check_indices(ImageBytes bytes, std::size_t at, std::size_t stride, std::uint32_t width,
                   std::size_t rows, unsigned bits, std::size_t entries) {
  if (entries >= (std::size_t(1) << bits)) return;  // every index a pixel can hold has an entry
  for (std::size_t y = 0; y < rows; ++y) {
    const unsigned char* row = bytes.data + at + y * stride;
    for (std::uint32_t x = 0; x < width; ++x) {
      const std::size_t bit = std::size_t(x) * bits;
      const unsigned index = (row[bit / 8] >> (8 - bits - bit % 8)) & ((1u << bits) - 1);
      if (index >= entries) throw ImageError("corrupt BMP: a colour index beyond the palette");
    }
  }
}

}  // namespace

bool decode_bmp(ImageBytes bytes, ImageSink& sink) {
  if (bytes.size < 18 || bytes.data[0] != 'B' || bytes.data[1] != 'M') return false;
  const unsigned char* d = bytes.data;
  const std::uint32_t offset = le32(d + 10), header_size = le32(d + 14);
  if (header_size != 12 && header_size != 40 && header_size != 108 && header_size != 124) return false;
  if (bytes.size < 14 + std::size_t(header_size)) throw ImageError("file is truncated (BMP header)");

  std::int64_t width, height;
  unsigned bits;
  std::uint32_t compression = 0;
  if (header_size == 12) {
    width = le16(d + 18);
    height = le16(d + 20);
    bits = le16(d + 24);
  } else {
    width = static_cast<std::int32_t>(le32(d + 18));
    height = static_cast<std::int32_t>(le32(d + 22));  // negative: rows stored top-down
    bits = le16(d + 28);
    compression = le32(d + 30);
  }
  if (compression != 0 && compression != 3) return false;  // RLE4, RLE8, JPEG, PNG, ...
  if (header_size == 12 && bits != 24) return false;
  if (compression == 3 && bits != 16 && bits != 32) throw ImageError("corrupt BMP: bit fields need 16 or 32 bits per pixel");
  if (bits != 1 && bits != 4 && bits != 8 && bits != 16 && bits != 24 && bits != 32) {
    throw ImageError("corrupt BMP: " + std::to_string(bits) + " bits per pixel");
  }
  if (width <= 0 || height == 0 || height == INT32_MIN) {
    throw ImageError("corrupt BMP: size " + std::to_string(width) + " x " + std::to_string(height));
  }
  const std::size_t rows = static_cast<std::size_t>(height < 0 ? -height : height);

  // Where stb_image expects the pixels: right after the header (and Windows 3's BI_BITFIELDS
  // masks), or after the palette, whose entries stb counts from the offset.
  const std::size_t header_end = 14 + std::size_t(header_size) + (header_size == 40 && compression == 3 ? 12 : 0);
  if (offset < header_end) throw ImageError("corrupt BMP: pixel data overlaps the header");
  std::size_t entries = 0;
  if (bits <= 8) {
    entries = (offset - header_end) / 4;
    if (entries == 0) throw ImageError("corrupt BMP: no palette");
    if (entries > 256) return false;
  } else if (offset != header_end) {
    return false;
  }

  // Every row's bytes (padded to 4) must be in the file before stb reads it (it reads zeros past
  // the end); a size that cannot be stored so is refused before anything is allocated.
  const std::size_t stride = (std::size_t(width) * bits + 31) / 32 * 4;
  if (bytes.size < offset || (bytes.size - offset) / stride < rows) throw ImageError("file is truncated (BMP pixels)");
  if (bits <= 8) check_indices(bytes, offset, stride, static_cast<std::uint32_t>(width), rows, bits, entries);

  // Channels as stb_image reads them: 4 when the file has an alpha mask (32-bit BI_RGB has one
  // by default, Windows 3's BI_BITFIELDS none), else 3 (palettes, grey ones too, are RGB).
  StbLayout layout;
  layout.width = static_cast<int>(width);
  layout.height = static_cast<int>(rows);
  decode_with_stb(bytes, layout, sink);
  return true;
}

}  // namespace hatch3d::texture::detail
