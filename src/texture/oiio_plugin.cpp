// SPDX-License-Identifier: GPL-3.0-or-later
// The OpenImageIO plugin: every format OIIO reads, behind the C interface of oiio_plugin_abi.h.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "internal/oiio_plugin_abi.h"

namespace {

int report(char* error, size_t error_size, const std::string& message) {
  if (error_size > 0) std::snprintf(error, error_size, "%s", message.empty() ? "unknown error" : message.c_str());
  return 2;
}

int read_image(const char* filename, const unsigned char* bytes, size_t size,
               const hatch3d_image_callbacks* callbacks, char* error, size_t error_size) {
  // Keep colours as stored: by default OIIO premultiplies colour by alpha (PNG, TGA), which
  // would darken transparent texels although the tone is meant to be the painted colour.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  // The proxy must outlive the ImageInput that reads through it. OIIO 2.4 ignores open()'s
  // ioproxy argument when a config is given, so the proxy goes into the config instead.
  std::unique_ptr<OIIO::Filesystem::IOMemReader> proxy;
  if (size > 0) {
    proxy = std::make_unique<OIIO::Filesystem::IOMemReader>(const_cast<unsigned char*>(bytes), size);
    void* pointer = proxy.get();
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &pointer);
  }
  auto input = OIIO::ImageInput::open(filename, &config);
  if (!input) return report(error, error_size, OIIO::geterror());
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0) return report(error, error_size, "image has zero size");
  if (spec.deep) return report(error, error_size, "deep images are not supported");
  if (spec.depth > 1) return report(error, error_size, "volume images are not supported");
  if (spec.nchannels <= 0) return report(error, error_size, "image has no channels");
  const int channels = std::min(spec.nchannels, 4);  // extra channels are ignored
  if (callbacks->header(callbacks->user, spec.width, spec.height, channels) != 0) return 1;

  // Read in bands of rows, so the float colours never take more than a band's memory.
  const int band = std::max(1, static_cast<int>((std::size_t(1) << 22) / (std::size_t(spec.width) * channels)));
  std::vector<float> pixels(std::size_t(std::min(band, spec.height)) * spec.width * channels);
  for (int y0 = 0; y0 < spec.height; y0 += band) {
    const int y1 = std::min(spec.height, y0 + band);
    if (!input->read_scanlines(0, 0, spec.y + y0, spec.y + y1, 0, 0, channels, OIIO::TypeFloat, pixels.data())) {
      std::string message = input->geterror();
      if (message.empty()) message = OIIO::geterror();
      return report(error, error_size, message);
    }
    for (int y = y0; y < y1; ++y) {
      const float* row = pixels.data() + std::size_t(y - y0) * spec.width * channels;
      if (callbacks->row(callbacks->user, y, row) != 0) return 1;
    }
  }
  input->close();
  OIIO::geterror();  // clear messages a successful read may have left (e.g. from probing)
  return 0;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int hatch3d_oiio_read_v1(
    const char* filename, const unsigned char* bytes, size_t size, const hatch3d_image_callbacks* callbacks,
    char* error, size_t error_size) {
  try {
    return read_image(filename, bytes, size, callbacks, error, error_size);
  } catch (const std::exception& e) {
    return report(error, error_size, e.what());
  } catch (...) {
    return report(error, error_size, "unknown error in OpenImageIO");
  }
}
