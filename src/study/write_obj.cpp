// SPDX-License-Identifier: GPL-3.0-or-later
// A mesh as OBJ + MTL with round-trip exact numbers, to send a perturbed mesh back through
// load_mesh (whose public entry reads files only).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "study/study.h"

namespace hatch3d::study {
namespace {

std::string number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

void write_obj(const mesh::TexturedMesh& m, const std::string& path) {
  const std::filesystem::path p(path);
  const std::string mtl_name = p.stem().string() + ".mtl";
  const std::string mtl_path = (p.parent_path() / mtl_name).string();
  write_file_atomically(mtl_path, [&](std::ostream& out) {
    for (std::size_t i = 0; i < m.materials.size(); ++i) {
      const auto& c = m.materials[i].base_color;
      out << "newmtl m" << i << "\nKd " << number(c[0]) << " " << number(c[1]) << " " << number(c[2]) << "\n";
    }
  });
  write_file_atomically(path, [&](std::ostream& out) {
    if (!m.materials.empty()) out << "mtllib " << mtl_name << "\n";
    for (const auto& v : m.positions) out << "v " << number(v[0]) << " " << number(v[1]) << " " << number(v[2]) << "\n";
    const std::size_t n = m.triangles.size();
    const bool uvs = m.has_uv.size() == n && m.corner_uv.size() == n;
    if (uvs)
      for (std::size_t t = 0; t < n; ++t)
        for (int c = 0; c < 3; ++c) out << "vt " << number(m.corner_uv[t][c][0]) << " " << number(m.corner_uv[t][c][1]) << "\n";
    std::int64_t material = -2;
    for (std::size_t t = 0; t < n; ++t) {
      const std::int64_t mt = t < m.triangle_material.size() ? m.triangle_material[t] : -1;
      const bool known = mt >= 0 && static_cast<std::size_t>(mt) < m.materials.size();
      if (mt != material && known) out << "usemtl m" << mt << "\n";
      else if (mt != material && material != -2) out << "usemtl none\n";  // no such material: none
      material = mt;
      out << "f";
      for (int c = 0; c < 3; ++c) {
        out << " " << (m.triangles[t][c] + 1);
        if (uvs && m.has_uv[t]) out << "/" << (3 * t + c + 1);
      }
      out << "\n";
    }
  });
}

}  // namespace hatch3d::study
