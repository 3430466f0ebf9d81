// SPDX-License-Identifier: GPL-3.0-or-later
// An independent reading of OBJ files for the tests: counts `v`, `vt`, `f` lines, the
// triangles of each n-gon (n - 2) and the distinct positions that faces use. Plain text
// parsing, nothing shared with the loader.
#pragma once
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace hatch3d::test {

struct ObjCounts {
  std::size_t v = 0, vt = 0, f = 0, triangles = 0, uv_triangles = 0, newmtl = 0;
  std::size_t used_positions = 0;  // distinct coordinate triples referenced by faces
};

inline ObjCounts count_obj(const std::string& path, const std::string& mtl_path = "") {
  ObjCounts c;
  std::ifstream in(path);
  std::vector<std::array<double, 3>> positions;
  std::set<std::array<double, 3>> used;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      std::array<double, 3> p{};
      std::string x, y, z;
      ss >> x >> y >> z;
      p = {std::strtod(x.c_str(), nullptr), std::strtod(y.c_str(), nullptr), std::strtod(z.c_str(), nullptr)};
      positions.push_back(p);
      ++c.v;
    } else if (tag == "vt") {
      ++c.vt;
    } else if (tag == "f") {
      std::size_t n = 0;
      bool all_uv = true;
      for (std::string corner; ss >> corner; ++n) {
        const long index = std::strtol(corner.c_str(), nullptr, 10);
        const std::size_t k = index < 0 ? positions.size() + index : std::size_t(index - 1);
        if (k < positions.size()) used.insert(positions[k]);
        const auto slash = corner.find('/');
        if (slash == std::string::npos || slash + 1 >= corner.size() || corner[slash + 1] == '/') all_uv = false;
      }
      ++c.f;
      if (n >= 3) {
        c.triangles += n - 2;
        if (all_uv) c.uv_triangles += n - 2;
      }
    }
  }
  c.used_positions = used.size();
  if (!mtl_path.empty()) {
    std::ifstream mtl(mtl_path);
    for (std::string line; std::getline(mtl, line);) {
      std::istringstream ss(line);
      std::string tag;
      ss >> tag;
      if (tag == "newmtl") ++c.newmtl;
    }
  }
  return c;
}

// Writes `text` to a fresh file under the test temp dir and returns its path.
inline std::string write_temp(const std::string& name, const std::string& text) {
  const std::string dir = ::testing::TempDir() + "hatch3d_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// A 2 x 2 x 2 cube centred at `c` as OBJ lines, vertex indices starting at `first` (1-based).
inline std::string cube_obj(std::array<double, 3> c, double half, int first, bool inverted = false) {
  std::ostringstream s;
  for (int i = 0; i < 8; ++i) {
    s << "v " << c[0] + ((i & 1) ? half : -half) << " " << c[1] + ((i & 2) ? half : -half) << " "
      << c[2] + ((i & 4) ? half : -half) << "\n";
  }
  // Outward quads (counter-clockwise seen from outside) of the vertex cube indexed by bits x,y,z.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    s << "f";
    if (inverted) {
      for (int k = 3; k >= 0; --k) s << " " << first + q[k];
    } else {
      for (int k = 0; k < 4; ++k) s << " " << first + q[k];
    }
    s << "\n";
  }
  return s.str();
}

}  // namespace hatch3d::test
