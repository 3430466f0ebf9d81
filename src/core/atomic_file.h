// SPDX-License-Identifier: GPL-3.0-or-later
// Output files appear whole or not at all: written to a temporary beside the target, then
// renamed over it (rename is atomic within a file system).
#pragma once
#include <functional>
#include <ostream>
#include <string>

namespace hatch3d {

// Calls `write` with a stream on a temporary file next to `path`, then renames it to `path`.
// If `write` throws or the stream fails, the temporary is removed, `path` is left as it was,
// and InputError(path, reason) is thrown (or `write`'s own exception rethrown).
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Throws InputError(path, reason) unless `path` could be written: not a folder, and its folder
// exists and is writable. For checks before long work whose file is only written at the end.
void check_can_write(const std::string& path);

}  // namespace hatch3d
