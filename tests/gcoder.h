// SPDX-License-Identifier: GPL-3.0-or-later
// Reads a G-code file with printrun's gcoder (tests/gcode_read.py), an independent parser: what
// it measures is what a host program sees, not what our writer believes it wrote.
// printrun is unpacked by scripts/setup into .deps/printrun (HATCH3D_PRINTRUN_DIR in CMake).
#pragma once
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace hatch3d::test {

inline bool printrun_available() {
  return std::filesystem::exists(std::filesystem::path(HATCH3D_PRINTRUN_PATH) / "printrun" / "gcoder.py");
}

inline bool printrun_may_be_missing() {
  const char* allow = std::getenv("HATCH3D_ALLOW_NO_PRINTRUN");
  return allow != nullptr && std::string(allow) == "1";
}

// gcode_read.py's JSON for `path`; an empty object (and a test failure) if it could not run.
inline nlohmann::json read_gcode(const std::string& path) {
  const std::string out = path + ".json", err = path + ".err";
  const std::string command = "python3 '" + std::string(HATCH3D_GCODE_READ) + "' '" + path + "' '" +
                              std::string(HATCH3D_PRINTRUN_PATH) + "' >'" + out + "' 2>'" + err + "'";
  const int status = std::system(command.c_str());
  std::ifstream in(out), errors(err);
  std::stringstream text, message;
  text << in.rdbuf();
  message << errors.rdbuf();
  if (status != 0) {
    ADD_FAILURE() << "gcode_read.py failed on " << path << ": " << message.str();
    return nlohmann::json::object();
  }
  return nlohmann::json::parse(text.str());
}

}  // namespace hatch3d::test

// At the start of a test that reads G-code with gcoder: fails (or skips, with
// HATCH3D_ALLOW_NO_PRINTRUN=1) when printrun is not unpacked.
#define HATCH3D_REQUIRE_PRINTRUN()                                                                     \
  do {                                                                                                 \
    if (!hatch3d::test::printrun_available()) {                                                        \
      if (hatch3d::test::printrun_may_be_missing()) GTEST_SKIP() << "printrun not found (allowed)";    \
      FAIL() << "printrun's gcoder.py not found under " HATCH3D_PRINTRUN_PATH                          \
             << ": run scripts/setup (it unpacks printrun-common into .deps/printrun), pass "          \
                "-DHATCH3D_PRINTRUN_DIR=..., or set HATCH3D_ALLOW_NO_PRINTRUN=1 to skip these tests";   \
    }                                                                                                  \
  } while (0)
