// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a file's bytes and its name (a path, or "embedded.EXT" for embedded bytes). Output: a
// TGA (Truevision Targa) to the sink through stb_image, or false when it is not one this decoder
// reads. Read here: true colour 24/32-bit, grey 8-bit (16 with alpha), colour-mapped with 8 or
// 16-bit indices into 24/32-bit entries, each uncompressed or run-length encoded, any origin.
//
// TGA has no magic number. A file is taken for TGA when (1) its name ends in .tga or .tpic
// (the extensions OpenImageIO picks its TGA reader by, so exactly the files that reached that
// reader before) and (2) its 18-byte header passes the strict check below: known image type,
// colour-map type consistent with it, a pixel size the type allows, a non-zero size. PNG, JPEG,
// PNM and BMP are recognised by their magic bytes before this decoder is asked, so a misnamed
// one still reads as what it is. A header that fails the check returns false, and OpenImageIO
// gives its verdict as before (a misnamed TIFF, say, or its error for a broken TGA header).
//
// Also left to OpenImageIO (false), because stb_image reads them otherwise than OpenImageIO:
// 15/16-bit colour (stb scales 5 bits to 8 by truncating, 30 -> 246 where OpenImageIO's bit
// replication gives the nearer 247, and drops the attribute bit), colour maps whose first entry
// index is not 0 (stb skips that many bytes, OpenImageIO offsets every index) and true colour
// with a colour map (stb refuses it). A header that passes but whose pixels run past the end of
// the file is an error here: stb_image would read zeros for them.
//
// Channels as stored: 32-bit colour and colour-map entries keep their fourth byte and 16-bit grey
// its second as alpha, whatever the descriptor's attribute bits say (writers leave them 0 beside
// real alpha: the shared holy grail's 32-bit texture does). OpenImageIO did so for true colour
// only, and dropped the alpha of colour maps, and of grey without attribute bits.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

#include "internal/image_decoders.h"

namespace hatch3d::texture::detail {
namespace {

unsigned le16(const unsigned char* p) { return unsigned(p[0]) | unsigned(p[1]) << 8; }

bool named_tga(const std::string& filename) {
  std::string ext = std::filesystem::path(filename).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".tga" || ext == ".tpic";
}

// Whether the run-length encoded pixels from `at` cover all `pixels` within the file: each
// packet is a count byte and then one pixel (a run) or `count` pixels (raw).
bool rle_covers(ImageBytes bytes, std::size_t at, std::size_t pixels, std::size_t pixel_bytes) {
  std::size_t done = 0;
  while (done < pixels) {
    if (at >= bytes.size) return false;
    const unsigned char packet = bytes.data[at++];
    const std::size_t count = std::size_t(packet & 0x7F) + 1;
    const std::size_t stored = packet & 0x80 ? pixel_bytes : count * pixel_bytes;
    if (bytes.size - at < stored) return false;
    at += stored;
    done += count;
  }
  return true;
}

}  // namespace

bool decode_tga(ImageBytes bytes, const std::string& filename, ImageSink& sink) {
  if (!named_tga(filename) || bytes.size < 18) return false;
  const unsigned char* h = bytes.data;
  const unsigned id_length = h[0], map_type = h[1], type = h[2];
  const unsigned map_first = le16(h + 3), map_length = le16(h + 5), map_bits = h[7];
  const unsigned width = le16(h + 12), height = le16(h + 14), bits = h[16], descriptor = h[17];
  if (width == 0 || height == 0 || map_type > 1) return false;
  const unsigned kind = type & ~8u;  // 1 colour-mapped, 2 true colour, 3 grey; +8 run-length encoded

  StbLayout layout;
  layout.width = static_cast<int>(width);
  layout.height = static_cast<int>(height);
  layout.mirror = (descriptor & 0x10) != 0;  // right-to-left; bit 5 (top-left) stb honours itself
  std::size_t map_bytes = 0;
  if (kind == 1) {
    if (map_type != 1 || map_first != 0 || map_length == 0 || (map_bits != 24 && map_bits != 32)) return false;
    if (bits != 8 && bits != 16) return false;
    map_bytes = std::size_t(map_length) * (map_bits / 8);
  } else if (kind == 2) {
    if (map_type != 0 || (bits != 24 && bits != 32)) return false;
  } else if (kind == 3) {
    if (map_type != 0 || (bits != 8 && bits != 16)) return false;
  } else {
    return false;  // 0: no image data; others are not TGA types
  }

  // Every pixel's bytes must be in the file before stb reads it (it reads zeros past the end).
  const std::size_t data = 18 + std::size_t(id_length) + map_bytes;
  const std::size_t pixels = std::size_t(width) * height, pixel_bytes = bits / 8;
  if (bytes.size < data) throw ImageError("file is truncated (TGA colour map)");
  const bool complete = type & 8 ? rle_covers(bytes, data, pixels, pixel_bytes)
                                 : (bytes.size - data) / pixel_bytes >= pixels;
  if (!complete) throw ImageError("file is truncated (TGA pixels)");
  decode_with_stb(bytes, layout, sink);
  return true;
}

}  // namespace hatch3d::texture::detail
