// SPDX-License-Identifier: GPL-3.0-or-later
// Loads the OpenImageIO plugin on first use and reads an image through it.
#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "internal/image_decoders.h"
#include "internal/oiio_plugin_abi.h"

namespace hatch3d::texture::detail {
namespace {

constexpr const char* kPluginName = "hatch3d_oiio.so";

// Where the plugin may be, in order: $HATCH3D_OIIO_PLUGIN, beside the executable, the installed
// layout (bin/ and lib/hatch3d/), and where this build put it.
std::vector<std::string> plugin_candidates() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("HATCH3D_OIIO_PLUGIN"); env && *env) paths.emplace_back(env);
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back((exe.parent_path() / kPluginName).string());
    paths.push_back((exe.parent_path().parent_path() / "lib" / "hatch3d" / kPluginName).string());
  }
#ifdef HATCH3D_OIIO_PLUGIN_PATH
  paths.emplace_back(HATCH3D_OIIO_PLUGIN_PATH);
#endif
  return paths;
}

struct Plugin {
  hatch3d_oiio_read_fn read = nullptr;
  std::string problem;  // why it could not be loaded
};

const Plugin& plugin() {
  static const Plugin loaded = [] {
    Plugin p;
    for (const std::string& path : plugin_candidates()) {
      std::error_code ec;
      if (!std::filesystem::exists(path, ec)) continue;
      void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept for the process's life
      if (!handle) {
        const char* why = ::dlerror();
        p.problem = path + " does not load (" + (why ? why : "unknown reason") + ")";
        continue;
      }
      p.read = reinterpret_cast<hatch3d_oiio_read_fn>(::dlsym(handle, HATCH3D_OIIO_READ_SYMBOL));
      if (p.read) return p;
      p.problem = path + " is not a hatch3d OpenImageIO plugin";
    }
    if (p.problem.empty()) p.problem = std::string(kPluginName) + " is not installed";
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
};

int on_header(void* user, int width, int height, int channels) {
  auto* host = static_cast<Host*>(user);
  try {
    host->sink->header(ImageHeader{width, height, channels});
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
  Host host{&sink, nullptr};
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
