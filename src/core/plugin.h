// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d's plugins: shared libraries that keep a heavy dependency (OpenImageIO, OpenCV) out of
// the binary's start-up, loaded with dlopen on first use and kept for the process's life.
#pragma once
#include <string>

namespace hatch3d::core {

// The address of `symbol` in the plugin `file_name` (e.g. "hatch3d_oiio.so"), looked for, in
// order, at $`env_variable` (when set), beside the executable, in the installed layout (bin/ and
// lib/hatch3d/) and at `build_path` (where this build put it; may be empty). nullptr when none
// loads or has the symbol: `problem` then says why, in one line.
void* plugin_symbol(const std::string& file_name, const char* env_variable, const std::string& build_path,
                    const char* symbol, std::string& problem);

}  // namespace hatch3d::core
