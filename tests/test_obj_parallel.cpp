// SPDX-License-Identifier: GPL-3.0-or-later
// The OBJ reader parses chunks of the file in parallel: an OBJ of several MB, with relative
// indices reaching back over chunk boundaries, materials and groups switching anywhere and
// errors placed late, must read as a tiny sequential reading of the same text says.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "mesh/internal/import.h"

namespace hatch3d {
namespace {

namespace fs = std::filesystem;
using mesh::Vec2;
using mesh::Vec3;

struct Expected {
  std::vector<Vec3> positions;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::array<Vec2, 3>> uv;
  std::vector<std::uint8_t> has_uv;
  std::vector<std::int32_t> material, part;
  std::size_t parts = 0, lines = 0, faces = 0;
};

// Deterministic and dependency-free, so the file is the same on every run.
struct Lcg {
  std::uint64_t s = 12345;
  std::uint32_t next(std::uint32_t n) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::uint32_t>((s >> 33) % n);
  }
};

// About 6 MB of triangles only (their triangulation is themselves), with coordinates in
// eighths (exact in binary), some CRLF line ends, comments, short faces, unknown materials.
std::string make_obj(Lcg& rng) {
  std::ostringstream out;
  out << "mtllib parallel.mtl\n";
  const char* names[] = {"red", "green", "blue", "nowhere"};
  std::size_t v = 0, vt = 0;
  while (v < 150000) {
    const int kind = static_cast<int>(rng.next(100));
    if (kind < 40 || v < 3 || vt < 3) {
      out << "v " << rng.next(4000) / 8.0 << ' ' << rng.next(4000) / 8.0 << ' ' << rng.next(4000) / 8.0
          << (kind % 7 == 0 ? "\r\n" : "\n");
      ++v;
      if (kind % 2 == 0) {
        out << "vt " << rng.next(8) / 8.0 << ' ' << rng.next(8) / 8.0 << "\n";
        ++vt;
      }
    } else if (kind < 90) {
      out << "f";
      const bool with_uv = kind % 3 != 0;
      for (int c = 0; c < 3; ++c) {
        // Mostly far back (more than a chunk's worth of lines), relative or absolute.
        const std::uint32_t back = 1 + rng.next(static_cast<std::uint32_t>(std::min<std::size_t>(v, 60000)));
        const bool relative = rng.next(2) == 0;
        out << ' ' << (relative ? -static_cast<long long>(back) : static_cast<long long>(v - back + 1));
        if (with_uv) {
          const std::uint32_t t = 1 + rng.next(static_cast<std::uint32_t>(vt));
          out << '/' << (relative ? -static_cast<long long>(t) : static_cast<long long>(vt - t + 1));
        }
      }
      out << (kind % 11 == 0 ? "  # a comment\n" : "\n");
    } else if (kind < 94) {
      out << "usemtl " << names[rng.next(4)] << "\n";
    } else if (kind < 97) {
      out << (kind % 2 ? "g part\n" : "o object\n");
    } else if (kind < 98) {
      out << "f 1 2\n";  // skipped
    } else {
      out << "vn 0 0 1\n";
    }
  }
  return out.str();
}

// The tiny sequential reading: one line at a time, state as it comes.
Expected read_sequentially(const std::string& text) {
  Expected e;
  std::vector<Vec2> texcoords;
  const std::map<std::string, std::int32_t> ids = {{"red", 0}, {"green", 1}, {"blue", 2}};
  std::int32_t material = -1;
  bool part_has_faces = false;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    ++e.lines;
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "v") {
      Vec3 p{};
      words >> p[0] >> p[1] >> p[2];
      e.positions.push_back(p);
    } else if (word == "vt") {
      Vec2 t{};
      words >> t[0] >> t[1];
      texcoords.push_back(t);
    } else if (word == "usemtl") {
      std::string name;
      words >> name;
      material = ids.count(name) ? ids.at(name) : -1;
    } else if (word == "g" || word == "o") {
      if (part_has_faces) ++e.parts;
      part_has_faces = false;
    } else if (word == "f") {
      std::vector<std::string> corners;
      for (std::string c; words >> c;) corners.push_back(c);
      if (corners.size() < 3) continue;
      std::array<std::uint32_t, 3> tri{};
      std::array<Vec2, 3> uv{};
      bool with_uv = true;
      for (int c = 0; c < 3; ++c) {
        const long long i = std::stoll(corners[c]);
        tri[c] = static_cast<std::uint32_t>(i < 0 ? static_cast<long long>(e.positions.size()) + i : i - 1);
        const auto slash = corners[c].find('/');
        if (slash == std::string::npos) {
          with_uv = false;
          continue;
        }
        const long long t = std::stoll(corners[c].substr(slash + 1));
        uv[c] = texcoords[static_cast<std::size_t>(t < 0 ? static_cast<long long>(texcoords.size()) + t : t - 1)];
      }
      ++e.faces;
      e.triangles.push_back(tri);
      e.uv.push_back(with_uv ? uv : std::array<Vec2, 3>{});
      e.has_uv.push_back(with_uv ? 1 : 0);
      e.material.push_back(material);
      e.part.push_back(static_cast<std::int32_t>(e.parts));
      part_has_faces = true;
    }
  }
  if (part_has_faces) ++e.parts;
  return e;
}

class ObjParallel : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hatch3d_obj_parallel_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    std::ofstream(dir_ / "parallel.mtl") << "newmtl red\nKd 1 0 0\nnewmtl green\nKd 0 1 0\nnewmtl blue\nKd 0 0 1\n";
    Lcg rng;
    text_ = make_obj(rng);
    ASSERT_GT(text_.size(), 5u << 20);  // several chunks of the reader
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  fs::path dir_;
  std::string text_;
};

TEST_F(ObjParallel, ChunksStitchAsOneSequentialPass) {
  const Expected e = read_sequentially(text_);
  mesh::TexturedMesh m;
  mesh::detail::import_obj(write("big.obj", text_), m);
  EXPECT_EQ(m.report.file_vertices, e.positions.size());
  EXPECT_EQ(m.report.file_faces, e.faces);
  EXPECT_EQ(m.report.parts, e.parts);
  ASSERT_EQ(m.materials.size(), 3u);
  EXPECT_TRUE(m.positions == e.positions);
  ASSERT_EQ(m.triangles.size(), e.triangles.size());
  std::size_t wrong = 0;
  for (std::size_t t = 0; t < e.triangles.size(); ++t) {
    if (m.triangles[t] != e.triangles[t] || m.has_uv[t] != e.has_uv[t] || m.corner_uv[t] != e.uv[t] ||
        m.triangle_material[t] != e.material[t] || m.triangle_part[t] != e.part[t]) {
      if (++wrong <= 5) ADD_FAILURE() << "triangle " << t << " differs";
    }
  }
  EXPECT_EQ(wrong, 0u);
  // The text really switches materials and groups and reaches back in every way.
  EXPECT_GT(e.parts, 100u);
  EXPECT_GT(std::count(e.material.begin(), e.material.end(), -1), 1000);
  EXPECT_GT(std::count(e.material.begin(), e.material.end(), 2), 1000);
}

std::string error_of(const std::string& path) {
  try {
    mesh::TexturedMesh m;
    mesh::detail::import_obj(path, m);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST_F(ObjParallel, TheFirstErrorInFileOrderIsReportedWithItsLineAndFace) {
  const Expected e = read_sequentially(text_);
  // A relative index one beyond the vertices so far, on the last line.
  const std::string late = text_ + "f -1 -2 -" + std::to_string(e.positions.size() + 1) + "\n";
  EXPECT_NE(error_of(write("late.obj", late))
                .find("face " + std::to_string(e.faces + 1) + " refers to vertex -" + std::to_string(e.positions.size() + 1) +
                      " but only " + std::to_string(e.positions.size()) + " precede it (line " + std::to_string(e.lines + 1) + ")"),
            std::string::npos)
      << error_of(write("late.obj", late));

  // Two errors far apart: the first one wins, whichever chunk finishes first.
  const std::size_t cut = text_.find('\n', text_.size() * 3 / 5) + 1;
  const Expected before = read_sequentially(text_.substr(0, cut));
  const std::string two = text_.substr(0, cut) + "f 1 2 x\n" + text_.substr(cut) + "v 1 2\n";
  EXPECT_NE(error_of(write("two.obj", two))
                .find("face " + std::to_string(before.faces + 1) + " has a corner that is not an index (line " +
                      std::to_string(before.lines + 1) + ")"),
            std::string::npos)
      << error_of(write("two.obj", two));

  // A forward reference is checked after the pass, with the line of its face.
  const std::string forward = text_.substr(0, cut) + "f 1 2 " + std::to_string(e.positions.size() + 1) + "\n" + text_.substr(cut);
  EXPECT_NE(error_of(write("forward.obj", forward))
                .find("face " + std::to_string(before.faces + 1) + " (line " + std::to_string(before.lines + 1) +
                      ") refers to vertex " + std::to_string(e.positions.size() + 1) + " but the file has " +
                      std::to_string(e.positions.size()) + " vertices"),
            std::string::npos)
      << error_of(write("forward.obj", forward));
}

}  // namespace
}  // namespace hatch3d
