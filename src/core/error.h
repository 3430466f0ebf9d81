// SPDX-License-Identifier: GPL-3.0-or-later
// Errors that the CLI reports as "error: PATH: reason" with exit code 2.
#pragma once
#include <stdexcept>
#include <string>

namespace hatch3d {

// An input (file, setting) that cannot be used. `path` names what was wrong (a file path or a
// setting name); `reason` says why, in one line.
class InputError : public std::runtime_error {
 public:
  InputError(std::string path, std::string reason)
      : std::runtime_error(path + ": " + reason), path_(std::move(path)), reason_(std::move(reason)) {}
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_;
  std::string reason_;
};

}  // namespace hatch3d
