// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/json_file.h"

#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace hatch3d {

nlohmann::json read_json_file(const std::string& path, const std::string& format, const std::string& what,
                              const std::string& how) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "a folder, not the " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot read the " + what + " (no such file?)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != format) {
    throw InputError(path, "not a " + what + " (\"format\": \"" + format + "\" missing; " + how + ")");
  }
  return j;
}

}  // namespace hatch3d
