// SPDX-License-Identifier: GPL-3.0-or-later
// Input: an image file. Output: its pixels' L*/100 and where a channel is clipped.
#include <algorithm>
#include <filesystem>
#include <new>
#include <string>

#include "core/colour.h"
#include "core/error.h"
#include "internal/image_decoders.h"
#include "texture/texture.h"

namespace hatch3d::texture {
namespace {

class PhotoSink : public detail::ImageSink {
 public:
  explicit PhotoSink(Photo& photo) : photo_(photo) {}

  void header(const detail::ImageHeader& h) override {
    detail::check_header(h, "a photo");
    channels_ = h.channels;
    photo_.width = h.width;
    photo_.height = h.height;
    photo_.linear = h.linear;
    photo_.lightness.assign(std::size_t(h.width) * std::size_t(h.height), 0.0f);
    photo_.clipped.assign(photo_.lightness.size(), 0);
  }

  void row(int y, const float* p) override {
    const std::size_t at = std::size_t(y) * std::size_t(photo_.width);
    // 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA; alpha is not light and is ignored.
    const int colour_channels = channels_ <= 2 ? 1 : 3;
    for (int x = 0; x < photo_.width; ++x, p += channels_) {
      bool clipped = false;
      for (int c = 0; c < colour_channels; ++c) clipped = clipped || p[c] >= 254.5f / 255.0f;
      double y_lum;
      if (colour_channels == 1) {
        y_lum = photo_.linear ? p[0] : colour::srgb_to_linear(p[0]);
      } else if (photo_.linear) {
        y_lum = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
      } else {
        y_lum = colour::relative_luminance({p[0], p[1], p[2]});
      }
      photo_.lightness[at + std::size_t(x)] = static_cast<float>(colour::lightness_of_luminance(std::clamp(y_lum, 0.0, 1.0)));
      photo_.clipped[at + std::size_t(x)] = clipped ? 1 : 0;
    }
  }

 private:
  Photo& photo_;
  int channels_ = 0;
};

}  // namespace

Photo load_photo(const std::string& path) {
  auto fail = [&path](const std::string& reason) { throw InputError(path, "cannot read the photo: " + detail::one_line(reason)); };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail("file not found");
  Photo photo;
  try {
    mesh::TextureRef file;
    file.path = path;
    PhotoSink sink(photo);
    detail::decode_image(file, sink);
  } catch (const detail::ImageError& e) {
    fail(e.what());
  } catch (const std::bad_alloc&) {
    fail("out of memory");
  }
  return photo;
}

}  // namespace hatch3d::texture
