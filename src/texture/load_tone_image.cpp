// SPDX-License-Identifier: GPL-3.0-or-later
#include <fcntl.h>
#include <unistd.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdio>
#include <cctype>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "texture/texture.h"

namespace hatch3d::texture {
namespace {

// OIIO chooses its reader from the file name's extension, so embedded bytes get a synthetic
// name: from the hint ("png", ".png", "image/png"), else from the magic bytes.
std::string embedded_filename(const mesh::TextureRef& texture) {
  std::string ext = texture.format_hint;
  if (const auto slash = ext.rfind('/'); slash != std::string::npos) ext = ext.substr(slash + 1);
  if (!ext.empty() && ext[0] == '.') ext = ext.substr(1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext.empty()) {
    const auto& b = texture.bytes;
    auto starts = [&b](std::initializer_list<unsigned char> magic) {
      return b.size() >= magic.size() && std::equal(magic.begin(), magic.end(), b.begin());
    };
    if (starts({0x89, 'P', 'N', 'G'})) ext = "png";
    else if (starts({0xFF, 0xD8, 0xFF})) ext = "jpg";
    else if (starts({'G', 'I', 'F', '8'})) ext = "gif";
    else if (starts({'B', 'M'})) ext = "bmp";
    else if (b.size() >= 12 && starts({'R', 'I', 'F', 'F'}) && b[8] == 'W' && b[9] == 'E' &&
             b[10] == 'B' && b[11] == 'P')
      ext = "webp";
    else ext = "png";  // glTF allows PNG and JPEG only; PNG's reader gives a clear error
  }
  return "embedded." + ext;
}

// OIIO error texts may span several lines; InputError reasons are one line.
std::string one_line(std::string message) {
  for (char& c : message)
    if (c == '\n' || c == '\r') c = ' ';
  message.erase(message.begin(),
                std::find_if(message.begin(), message.end(), [](char c) { return c != ' '; }));
  while (!message.empty() && message.back() == ' ') message.pop_back();
  return message.empty() ? "unknown error" : message;
}

// libpng prints its errors to stderr itself before OIIO reports them (with the same words):
// while an image is decoded, stderr goes to /dev/null so a bad texture gives one warning line.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = ::dup(STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, STDERR_FILENO);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace

ToneImage load_tone_image(const mesh::TextureRef& texture, ToneSource source,
                          const mesh::Rgba& tint) {
  const bool embedded = !texture.bytes.empty();
  const std::string what =
      embedded || texture.path.empty() ? (texture.name.empty() ? "embedded image" : texture.name)
                                       : texture.path;
  auto fail = [&what](const std::string& reason) {
    throw InputError(what, "cannot read image: " + one_line(reason));
  };
  if (!embedded && texture.path.empty()) fail("no file and no embedded data");
  if (!embedded) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(texture.path, ec)) fail("file not found");
  }

  // Keep colours as stored: by default OIIO premultiplies colour by alpha (PNG, TGA), which
  // would darken transparent texels although the tone is meant to be the painted colour.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  // The proxy must outlive the ImageInput that reads through it. OIIO 2.4 ignores open()'s
  // ioproxy argument when a config is given, so the proxy goes into the config instead.
  std::unique_ptr<OIIO::Filesystem::IOMemReader> proxy;
  std::string filename = texture.path;
  if (embedded) {
    proxy = std::make_unique<OIIO::Filesystem::IOMemReader>(texture.bytes.data(),
                                                            texture.bytes.size());
    void* pointer = proxy.get();
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &pointer);
    filename = embedded_filename(texture);
  }
  QuietStderr quiet;
  auto input = OIIO::ImageInput::open(filename, &config);
  if (!input) fail(OIIO::geterror());

  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0) fail("image has zero size");
  if (spec.deep) fail("deep images are not supported");
  if (spec.depth > 1) fail("volume images are not supported");
  if (spec.nchannels <= 0) fail("image has no channels");

  const int channels = std::min(spec.nchannels, 4);
  const std::size_t count = static_cast<std::size_t>(spec.width) * spec.height;
  // A header can claim any size: refuse what cannot be meant for a texture (512 MB of tones).
  constexpr std::size_t kMaxPixels = std::size_t(1) << 27;
  if (count > kMaxPixels) {
    fail("image of " + std::to_string(spec.width) + " x " + std::to_string(spec.height) +
         " pixels is larger than the 134 megapixels a texture may have");
  }
  ToneImage image;
  image.width = spec.width;
  image.height = spec.height;
  image.tone.resize(count);
  // Read in bands of rows, so the float colours never take more than a band's memory.
  const int band = std::max(1, static_cast<int>((std::size_t(1) << 22) / (std::size_t(spec.width) * channels)));
  std::vector<float> pixels(std::size_t(std::min(band, spec.height)) * spec.width * channels);
  for (int y0 = 0; y0 < spec.height; y0 += band) {
    const int y1 = std::min(spec.height, y0 + band);
    if (!input->read_scanlines(0, 0, spec.y + y0, spec.y + y1, 0, 0, channels, OIIO::TypeFloat, pixels.data())) {
      std::string message = input->geterror();
      if (message.empty()) message = OIIO::geterror();
      fail(message);
    }
    // Layouts: 1 = grey, 2 = grey + alpha, 3 = RGB, 4 (or more, extra ones ignored) = RGBA.
    const float* p = pixels.data();
    float* out = image.tone.data() + std::size_t(y0) * spec.width;
    const std::size_t n = std::size_t(y1 - y0) * spec.width;
    for (std::size_t k = 0; k < n; ++k, p += channels) {
      mesh::Rgba c;
      if (channels <= 2) {
        c = {p[0], p[0], p[0], channels == 2 ? p[1] : 1.0};
      } else {
        c = {p[0], p[1], p[2], channels == 4 ? p[3] : 1.0};
      }
      for (int i = 0; i < 4; ++i) c[i] *= tint[i];
      out[k] = static_cast<float>(tone_of_color(c, source));
    }
  }
  input->close();
  OIIO::geterror();  // clear messages a successful read may have left (e.g. from probing)
  return image;
}

}  // namespace hatch3d::texture
