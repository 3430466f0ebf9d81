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

}  // namespace hatch3d
