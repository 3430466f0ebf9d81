// SPDX-License-Identifier: GPL-3.0-or-later
// Where the tests find their inputs.
#pragma once
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace hatch3d::test {

// A file of ../shared/data (real models from public sources).
inline std::string shared_data(const std::string& relative) {
  return std::string(HATCH3D_SHARED_DATA_DIR) + "/" + relative;
}
// A file of the project's own data/ folder.
inline std::string project_data(const std::string& relative) {
  return std::string(HATCH3D_DATA_DIR) + "/" + relative;
}

}  // namespace hatch3d::test

// Skips the test when ../shared/data is not laid beside the project.
#define HATCH3D_REQUIRE_SHARED(path)                                          \
  do {                                                                        \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "not found: " << path; \
  } while (0)
