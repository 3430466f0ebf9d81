// SPDX-License-Identifier: GPL-3.0-or-later
// Loads the OpenImageIO plugin on first use and reads an image through it.
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cctype>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "core/plugin.h"
#include "internal/image_decoders.h"
#include "internal/oiio_plugin_abi.h"

namespace hatch3d::texture::detail {
namespace {

struct Plugin {
  hatch3d_oiio_read_fn read = nullptr;
  std::string problem;  // why it could not be loaded
};

const Plugin& plugin() {
  static const Plugin loaded = [] {
    Plugin p;
#ifdef HATCH3D_OIIO_PLUGIN_PATH
    const std::string build_path = HATCH3D_OIIO_PLUGIN_PATH;
#else
    const std::string build_path;
#endif
    p.read = reinterpret_cast<hatch3d_oiio_read_fn>(
        core::plugin_symbol("hatch3d_oiio.so", "HATCH3D_OIIO_PLUGIN", build_path, HATCH3D_OIIO_READ_SYMBOL, p.problem));
    return p;
  }();
  return loaded;
}

// Some of OIIO's format libraries (libpng, libtiff) print their errors on stderr themselves
// before OIIO reports them with the same words: while the plugin reads, stderr goes to
// /dev/null, so a bad texture gives one warning line.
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

// Carries the sink across the C interface; an exception thrown by the sink waits here.
struct Host {
  ImageSink* sink;
  std::exception_ptr failure;
  bool linear;  // the format stores linear light
};

int on_header(void* user, int width, int height, int channels) {
  auto* host = static_cast<Host*>(user);
  try {
    host->sink->header(ImageHeader{width, height, channels, host->linear});
    return 0;
  } catch (...) {
    host->failure = std::current_exception();
    return 1;
  }
}

int on_row(void* user, int y, const float* values) {
  auto* host = static_cast<Host*>(user);
  try {
    host->sink->row(y, values);
    return 0;
  } catch (...) {
    host->failure = std::current_exception();
    return 1;
  }
}

}  // namespace

void decode_with_openimageio(const std::string& filename, ImageBytes bytes, ImageSink& sink) {
  const Plugin& p = plugin();
  if (!p.read) throw ImageError("this format needs OpenImageIO, but " + p.problem);
  // The formats whose values are linear light by definition (OIIO's readers hand them over as
  // stored); every other is taken as sRGB-encoded.
  std::string ext = std::filesystem::path(filename).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  Host host{&sink, nullptr, ext == ".exr" || ext == ".hdr" || ext == ".pfm"};
  const hatch3d_image_callbacks callbacks{&host, on_header, on_row};
  char error[512] = "";
  int status;
  {
    QuietStderr quiet;
    status = p.read(filename.c_str(), bytes.data, bytes.size, &callbacks, error, sizeof error);
  }
  if (host.failure) std::rethrow_exception(host.failure);
  if (status != 0) throw ImageError(status == 2 ? error : "the read was stopped");
}

}  // namespace hatch3d::texture::detail
