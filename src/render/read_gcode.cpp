// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a G-code file's path. Output: parse_gcode of its text (see render.h).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "core/error.h"
#include "render/render.h"

namespace hatch3d::render {

GcodeRead read_gcode(const std::string& path, const GcodeOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "is a folder, not a G-code file");
  if (!fs::exists(path, ec)) throw InputError(path, "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the file");
  // The whole text at once: a print of a million moves is some 30 MB, and one buffer lets the
  // settings at its end be read before its first move.
  std::string text;
  const auto size = fs::file_size(path, ec);
  if (!ec) text.reserve(static_cast<std::size_t>(size));
  text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path, "cannot read the file");
  return parse_gcode(text, path, options);
}

}  // namespace hatch3d::render
