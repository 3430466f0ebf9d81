// SPDX-License-Identifier: GPL-3.0-or-later
// Output files appear whole or not at all: written to a temporary beside the target, then
// renamed over it (rename is atomic within a file system).
#pragma once
#include <cstddef>
#include <functional>
#include <ostream>
#include <string>

namespace hatch3d {

// Calls `write` with a stream on a temporary file next to `path`, then renames it to `path`.
// If `write` throws or the stream fails, the temporary is removed, `path` is left as it was,
// and InputError(path, reason) is thrown (or `write`'s own exception rethrown).
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);
// The same with the temporary's file descriptor, for writers that copy another file into it
// (copy_all) rather than stream every byte through the process.
void write_fd_atomically(const std::string& path, const std::function<void(int fd)>& write);
// Writes all `size` bytes to `fd` or throws InputError(path, "writing failed ...").
void write_all(const std::string& path, int fd, const char* data, std::size_t size);
// Appends the whole content of the file `from` (from its start, whatever its position) to
// `to` at its position; InputError(path, reason) on failure.
void copy_all(const std::string& path, int from, int to);

// Throws InputError(path, reason) unless `path` could be written: not a folder, and its folder
// exists and is writable. For checks before long work whose file is only written at the end.
void check_can_write(const std::string& path);

}  // namespace hatch3d
