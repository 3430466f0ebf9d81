// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include "core/error.h"

namespace hatch3d {
namespace {

namespace fs = std::filesystem;

// Runs fill(temporary) on a temporary beside `path`, then renames it over `path`; on any
// failure the temporary is removed and the exception goes on.
template <class Fill>
void replace_atomically(const std::string& path, Fill&& fill) {
  const fs::path target(path);
  const fs::path temporary = target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  try {
    fill(temporary);
    std::error_code ec;
    fs::rename(temporary, target, ec);
    if (ec) throw InputError(path, "cannot rename the finished file into place: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
}

[[noreturn]] void cannot_write_here(const std::string& path) {
  throw InputError(path, "cannot write here (does the folder exist and is it writable?)");
}
[[noreturn]] void writing_failed(const std::string& path) { throw InputError(path, "writing failed (disk full?)"); }

}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  replace_atomically(path, [&](const fs::path& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) cannot_write_here(path);
    write(out);
    out.flush();
    if (!out) writing_failed(path);
  });
}

void write_fd_atomically(const std::string& path, const std::function<void(int fd)>& write) {
  replace_atomically(path, [&](const fs::path& temporary) {
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) cannot_write_here(path);
    try {
      write(fd);
    } catch (...) {
      ::close(fd);
      throw;
    }
    if (::close(fd) != 0) writing_failed(path);
  });
}

void write_all(const std::string& path, int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) writing_failed(path);
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void copy_all(const std::string& path, int from, int to) {
  // In the kernel, no copy through this process (a 9 MB G-code body: ~2 ms against ~7 ms read
  // and written back); byte by byte the same. Where the file systems cannot, read and write.
  off_t at = 0;
  for (;;) {
    const ssize_t n = ::copy_file_range(from, &at, to, nullptr, std::size_t{1} << 30, 0);
    if (n > 0) continue;
    if (n == 0) return;
    if (errno == EINTR) continue;
    if (errno == EXDEV || errno == EINVAL || errno == ENOSYS || errno == EOPNOTSUPP || errno == EPERM) break;
    writing_failed(path);
  }
  std::vector<char> buffer(std::size_t{1} << 20);
  for (;;) {
    const ssize_t n = ::pread(from, buffer.data(), buffer.size(), at);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, "cannot read back a temporary file");
    if (n == 0) return;
    write_all(path, to, buffer.data(), static_cast<std::size_t>(n));
    at += n;
  }
}

void check_can_write(const std::string& path) {
  std::error_code ec;
  const fs::path target(path);
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (fs::is_directory(target, ec)) throw InputError(path, "is a folder, not a file");
  if (!fs::is_directory(folder, ec) || ::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw InputError(path, "cannot write here (does the folder exist and is it writable?)");
  }
}

}  // namespace hatch3d
