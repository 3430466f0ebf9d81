// SPDX-License-Identifier: GPL-3.0-or-later
// A JSON file of one of hatch3d's formats (a calibration, a layout): read, parsed and its
// "format" checked in one place, so every such file fails the same way.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace hatch3d {

// The file's top-level object, whose "format" must be `format`. Throws InputError(path, reason):
// it cannot be read, is not JSON, or is not `what` (`how`: where one comes from).
nlohmann::json read_json_file(const std::string& path, const std::string& format, const std::string& what,
                              const std::string& how);

}  // namespace hatch3d
