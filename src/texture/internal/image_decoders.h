// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to the texture stage: image decoders that hand over rows of stored values.
//
// PNG, JPEG and binary PNM are decoded here with libpng and libjpeg(-turbo), TGA and BMP with
// stb_image (Debian's libstb); every other format goes to OpenImageIO, which lives in a plugin
// (hatch3d_oiio.so) loaded only when such an image is met: loading OpenImageIO costs a process
// about 130 MB and 0.4 s (its format libraries' static initialisation), more than a whole slice
// of a 200k-triangle sphere (or of the TGA-textured duck without it).
#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>

#include "mesh/mesh.h"

namespace hatch3d::texture::detail {

// A corrupt or unsupported image; what() is one line, for "cannot read image: ...".
struct ImageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ImageHeader {
  int width = 0;
  int height = 0;
  int channels = 0;  // 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  // The file says its values are linear light (a PNG whose gAMA is 1 without an sRGB or ICC
  // chunk; OpenEXR, Radiance HDR, PFM); else they are taken as sRGB-encoded.
  bool linear = false;
};

// Receives the header once, then every row from the top, `channels` values per pixel as stored
// (no colour conversion, alpha not premultiplied), scaled to [0, 1].
class ImageSink {
 public:
  virtual ~ImageSink() = default;
  virtual void header(const ImageHeader& header) = 0;  // may throw ImageError (e.g. too large)
  virtual void row(int y, const float* values) = 0;
};

struct ImageBytes {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
};

// Each returns false when the bytes are not of its format (nothing sent to the sink), true when
// the whole image went to the sink, and throws ImageError when the image is corrupt.
bool decode_png(ImageBytes bytes, ImageSink& sink);
bool decode_jpeg(ImageBytes bytes, ImageSink& sink);
bool decode_pnm(ImageBytes bytes, ImageSink& sink);  // binary P5 (grey) and P6 (RGB)
// BMP ("BM"); false also for the variants left to OpenImageIO (RLE, see decode_bmp.cpp).
bool decode_bmp(ImageBytes bytes, ImageSink& sink);
// TGA, which has no magic number: only when `filename` (a path, or embedded bytes' synthetic
// "embedded.EXT") ends in .tga or .tpic and the header passes a strict check; false also for the
// variants left to OpenImageIO (15/16-bit colour, see decode_tga.cpp).
bool decode_tga(ImageBytes bytes, const std::string& filename, ImageSink& sink);

// What decode_tga and decode_bmp found in a header they checked, for decode_with_stb.
struct StbLayout {
  int width = 0;
  int height = 0;
  bool mirror = false;  // rows stored right to left (TGA), which stb_image does not undo
};

// Bytes whose header and length a decoder above has checked, through stb_image: the header
// (which the sink checks before stb allocates the pixels), then every row from the top, values
// as stored times (1.0f / 255), OpenImageIO's float for each 8-bit value. Throws ImageError with
// stb's reason when it cannot decode them.
void decode_with_stb(ImageBytes bytes, const StbLayout& layout, ImageSink& sink);

// Any format OpenImageIO reads, through the plugin: the file `filename` when `bytes` is empty,
// else `bytes` (embedded data), with `filename` a synthetic name whose extension picks OIIO's
// reader. Throws ImageError, also when the plugin cannot be found.
void decode_with_openimageio(const std::string& filename, ImageBytes bytes, ImageSink& sink);

// A header a sink can take: a size, 1 to 4 channels, at most 134 megapixels (a header can claim
// any size: what cannot be meant is refused before 512 MB of floats are asked for). `what` names
// the image for the message ("a texture", "a photo"). Throws ImageError.
void check_header(const ImageHeader& header, const char* what);

// Error texts of the decoders may span several lines; InputError reasons are one line.
std::string one_line(std::string message);

// A texture's image (its file, or its embedded bytes) through the first decoder that knows it.
// Throws ImageError.
void decode_image(const mesh::TextureRef& texture, ImageSink& sink);

}  // namespace hatch3d::texture::detail
